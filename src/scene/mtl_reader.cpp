#include "scene/mtl_reader.h"

#include <charconv>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "core/text_lines.h"

namespace ct {
namespace {

/// The words of one line, with its location for messages.
class MtlLine {
 public:
  MtlLine(std::string_view line, std::string_view where, size_t no) : m_line(line), m_where(where), m_no(no) {}

  /// The next whitespace-separated word, or "" at the end of the line.
  std::string_view word() {
    skipBlanks();
    const size_t start = m_pos;
    while (m_pos < m_line.size() && m_line[m_pos] != ' ' && m_line[m_pos] != '\t') ++m_pos;
    return m_line.substr(start, m_pos - start);
  }
  /// The rest of the line, blanks trimmed at both ends (a file name may hold spaces).
  std::string_view rest() {
    skipBlanks();
    std::string_view r = m_line.substr(m_pos);
    while (!r.empty() && (r.back() == ' ' || r.back() == '\t')) r.remove_suffix(1);
    m_pos = m_line.size();
    return r;
  }
  bool atEnd() {
    skipBlanks();
    return m_pos == m_line.size();
  }
  /// One finite number in [lo, hi] for `what`.
  float number(std::string_view what, double lo, double hi) {
    const std::string_view w = word();
    double d = 0;
    const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), d);
    if (w.empty() || ec != std::errc() || end != w.data() + w.size())
      fail(fmt::format("{}: expected a number, got '{}'", what, w.substr(0, 40)));
    if (!std::isfinite(d) || d < lo || d > hi)
      fail(hi == HUGE_VAL ? fmt::format("{}: {} must be finite and >= {}", what, w.substr(0, 40), lo)
                          : fmt::format("{}: {} must lie in [{}, {}]", what, w.substr(0, 40), lo, hi));
    return static_cast<float>(d);
  }
  /// `r [g b]` (g and b default to r), each in [lo, hi].
  Color color(std::string_view what, double lo, double hi) {
    const float r = number(what, lo, hi);
    if (atEnd()) return {r, r, r};
    const float g = number(what, lo, hi);
    return {r, g, number(what, lo, hi)};
  }
  void expectEnd(std::string_view what) {
    if (!atEnd()) fail(fmt::format("{}: unexpected '{}' at the end of the line", what, word().substr(0, 40)));
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw std::runtime_error(fmt::format("{}:{}: {}", m_where, m_no, why));
  }

 private:
  void skipBlanks() {
    while (m_pos < m_line.size() && (m_line[m_pos] == ' ' || m_line[m_pos] == '\t')) ++m_pos;
  }
  std::string_view m_line, m_where;
  size_t m_no;
  size_t m_pos = 0;
};

/// `newmtl <name>`: starts a material (names are unique within the file).
void startMaterial(MtlLine& line, MtlLibrary& lib) {
  const std::string name(line.rest());
  if (name.empty()) line.fail("newmtl: missing material name");
  for (const MtlMaterial& m : lib.materials)
    if (m.name == name) line.fail(fmt::format("newmtl: material '{}' is defined twice", name.substr(0, 80)));
  lib.materials.push_back({});
  lib.materials.back().name = name;
}

/// `map_Kd <file>`: the file name only (options such as -s or -o are not read).
std::string diffuseMap(MtlLine& line) {
  const std::string_view file = line.rest();
  if (file.empty()) line.fail("map_Kd: missing file name");
  if (file.front() == '-') line.fail(fmt::format("map_Kd: options ('{}') are not supported", file.substr(0, 40)));
  return std::string(file);
}

/// Reads one statement of a material into `m`; false for a keyword this reader does not know.
bool readStatement(std::string_view keyword, MtlLine& line, MtlMaterial& m, MtlLibrary& lib) {
  if (keyword == "Kd") {
    m.kd = line.color("Kd", 0, 1);
  } else if (keyword == "Ks") {
    m.ks = line.color("Ks", 0, 1);
  } else if (keyword == "Ke") {
    m.ke = line.color("Ke", 0, HUGE_VAL);
  } else if (keyword == "Ns") {
    m.ns = line.number("Ns", 0, HUGE_VAL);
  } else if (keyword == "d" || keyword == "Tr") {
    const float v = line.number(keyword, 0, 1);
    if ((keyword == "d" && v < 1) || (keyword == "Tr" && v > 0)) lib.ignored.insert("transparency (MTL d/Tr)");
  } else if (keyword == "map_Kd") {
    m.mapKd = diffuseMap(line);
    return true;
  } else {
    return false;
  }
  line.expectEnd(keyword);
  return true;
}

}  // namespace

MtlLibrary parseMtl(std::string_view data, const std::string& where) {
  MtlLibrary lib;
  forEachLine(data, [&](std::string_view text, size_t lineNo) {
    MtlLine line(text, where, lineNo);
    const std::string_view keyword = line.word();
    if (keyword.empty() || keyword.front() == '#') return;
    if (keyword == "newmtl") return startMaterial(line, lib);
    if (lib.materials.empty()) line.fail(fmt::format("'{}' before the first newmtl", keyword.substr(0, 40)));
    if (!readStatement(keyword, line, lib.materials.back(), lib))
      lib.ignored.insert(fmt::format("MTL statement '{}'", keyword.substr(0, 40)));
  });
  return lib;
}

}  // namespace ct
