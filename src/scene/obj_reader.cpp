#include "scene/obj_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/text_lines.h"

namespace ct {
namespace {

struct Corner {
  uint32_t position;
  std::optional<uint32_t> uv;
  std::optional<uint32_t> normal;
};

class LineParser {
 public:
  LineParser(std::string_view line, size_t lineNo) : m_line(line), m_no(lineNo) {}

  /// The next whitespace-separated word, or "" at the end of the line.
  std::string_view word() {
    while (m_pos < m_line.size() && (m_line[m_pos] == ' ' || m_line[m_pos] == '\t')) ++m_pos;
    const size_t start = m_pos;
    while (m_pos < m_line.size() && m_line[m_pos] != ' ' && m_line[m_pos] != '\t') ++m_pos;
    return m_line.substr(start, m_pos - start);
  }
  /// Three numbers (a fourth, `w`, is ignored).
  Vec3 vector() { return {number(3), number(3), number(3)}; }
  /// A texture coordinate `u [v [w]]` (v defaults to 0, w is ignored) as (s, t) = (u, 1 - v).
  Vec2 textureCoordinate() {
    const float u = number(1);
    const std::string_view rest = m_line.substr(m_pos);
    const bool hasV = rest.find_first_not_of(" \t") != std::string_view::npos;
    return {u, 1 - (hasV ? number(1) : 0.0f)};
  }
  /// A 1-based (or negative, relative) index into a list of `count` items, as a 0-based index.
  uint32_t index(std::string_view text, size_t count, const char* what) const {
    long long i = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), i);
    if (text.empty() || ec != std::errc() || end != text.data() + text.size())
      fail(fmt::format("bad {} index '{}'", what, text.substr(0, 40)));
    const long long resolved = i < 0 ? static_cast<long long>(count) + i : i - 1;
    if (i == 0 || resolved < 0 || resolved >= static_cast<long long>(count))
      fail(fmt::format("{} index {} out of range ({} defined before this line)", what, i, count));
    return static_cast<uint32_t>(resolved);
  }
  /// The next word as a number (one of `expected` the statement needs, for the message).
  float number(int expected) {
    const std::string_view w = word();
    double d = 0;
    const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), d);
    if (w.empty() || ec != std::errc() || end != w.data() + w.size())
      fail(fmt::format("expected {} number{}, got '{}'", expected, expected > 1 ? "s" : "", w.substr(0, 40)));
    return static_cast<float>(std::fmax(-1e300, std::fmin(1e300, d)));  // NaN stays NaN: refused by importMesh
  }
  /// The rest of the line, blanks trimmed (a name may hold spaces).
  std::string_view rest() {
    std::string_view r = m_line.substr(std::min(m_pos, m_line.size()));
    const size_t first = r.find_first_not_of(" \t"), last = r.find_last_not_of(" \t");
    m_pos = m_line.size();
    return first == std::string_view::npos ? std::string_view() : r.substr(first, last - first + 1);
  }
  size_t lineNo() const { return m_no; }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(fmt::format("line {}: {}", m_no, what));
  }

 private:
  std::string_view m_line;
  size_t m_no;
  size_t m_pos = 0;
};

/// "v", "v/vt", "v//vn" or "v/vt/vn".
Corner parseCorner(const LineParser& p, std::string_view word, size_t positions, size_t uvs, size_t normals) {
  const size_t slash = word.find('/');
  Corner c{p.index(word.substr(0, slash), positions, "vertex"), std::nullopt, std::nullopt};
  if (slash == std::string_view::npos) return c;
  const size_t second = word.find('/', slash + 1);
  const std::string_view uv = word.substr(slash + 1, second == std::string_view::npos ? std::string_view::npos
                                                                                      : second - slash - 1);
  if (!uv.empty()) c.uv = p.index(uv, uvs, "texture coordinate");
  if (second != std::string_view::npos && second + 1 < word.size())
    c.normal = p.index(word.substr(second + 1), normals, "normal");
  return c;
}

/// `usemtl <name>`: the index of the name in use.names (added on first use).
uint32_t materialIndex(LineParser& p, ObjMaterialUse& use) {
  const std::string name(p.rest());
  if (name.empty()) p.fail("usemtl: missing material name");
  for (size_t i = 0; i < use.names.size(); ++i)
    if (use.names[i] == name) return static_cast<uint32_t>(i);
  use.names.push_back(name);
  use.firstUseLine.push_back(p.lineNo());
  return static_cast<uint32_t>(use.names.size() - 1);
}

/// The phrase for a statement the reader does not render (ObjMaterialUse::ignored), or "" for one that loses nothing.
std::string ignoredStatement(std::string_view keyword, LineParser& p) {
  static const std::set<std::string_view> kFreeForm = {"vp", "cstype", "deg", "bmat", "step", "curv", "curv2", "surf",
                                                       "parm", "trim", "hole", "scrv", "sp", "end", "con"};
  if (keyword.front() == '#' || keyword == "o" || keyword == "g") return {};
  if (keyword == "l") return "lines (OBJ l)";
  if (keyword == "p") return "points (OBJ p)";
  if (keyword == "s") {
    const std::string_view group = p.word();
    return group == "off" || group == "0" ? std::string() : "smoothing groups (OBJ s; see smooth_normals)";
  }
  if (kFreeForm.count(keyword)) return "free-form curves and surfaces";
  return fmt::format("OBJ statement '{}'", keyword.substr(0, 40));
}

RawMesh parse(std::string_view data, ObjMaterialUse* use) {
  std::vector<Vec3> positions, normals;
  std::vector<Vec2> uvs;
  std::vector<Corner> corners;  // three per triangle
  std::vector<Corner> polygon;
  std::vector<uint32_t> cornerMaterial;  // one per triangle, when `use` is given
  uint32_t material = ObjMaterialUse::kNone;
  forEachLine(data, [&](std::string_view line, size_t lineNo) {
    LineParser p(line, lineNo);
    const std::string_view keyword = p.word();
    if (keyword == "v") {
      positions.push_back(p.vector());
    } else if (keyword == "vn") {
      normals.push_back(p.vector());
    } else if (keyword == "vt") {
      uvs.push_back(p.textureCoordinate());
    } else if (keyword == "f") {
      polygon.clear();
      for (std::string_view w = p.word(); !w.empty(); w = p.word())
        polygon.push_back(parseCorner(p, w, positions.size(), uvs.size(), normals.size()));
      for (size_t k = 2; k < polygon.size(); ++k) corners.insert(corners.end(), {polygon[0], polygon[k - 1], polygon[k]});
      if (use && polygon.size() > 2) cornerMaterial.insert(cornerMaterial.end(), polygon.size() - 2, material);
    } else if (use && keyword == "usemtl") {
      material = materialIndex(p, *use);
    } else if (use && keyword == "mtllib") {
      for (std::string_view w = p.word(); !w.empty(); w = p.word()) use->libraries.emplace_back(w);
    } else if (use && !keyword.empty()) {
      if (std::string phrase = ignoredStatement(keyword, p); !phrase.empty()) use->ignored.insert(std::move(phrase));
    }
  });
  RawMesh mesh;
  bool withNormals = !corners.empty(), withUvs = !corners.empty();
  bool someNormals = false, someUvs = false;
  for (const Corner& c : corners) {
    withNormals = withNormals && c.normal.has_value();
    withUvs = withUvs && c.uv.has_value();
    someNormals = someNormals || c.normal.has_value();
    someUvs = someUvs || c.uv.has_value();
  }
  if (use && someNormals && !withNormals) use->ignored.insert("normals (only some face corners name one)");
  if (use && someUvs && !withUvs) use->ignored.insert("texture coordinates (only some face corners name one)");
  mesh.positions.reserve(corners.size());
  for (size_t i = 0; i < corners.size(); ++i) {
    mesh.positions.push_back(positions[corners[i].position]);
    if (withNormals) mesh.normals.push_back(normals[*corners[i].normal]);
    if (withUvs) mesh.uvs.push_back(uvs[*corners[i].uv]);
    if (i % 3 == 2) mesh.triangles.push_back({uint32_t(i - 2), uint32_t(i - 1), uint32_t(i)});
  }
  mesh.triangleMaterials = std::move(cornerMaterial);
  return mesh;
}

}  // namespace

RawMesh parseObj(std::string_view data) { return parse(data, nullptr); }

RawMesh parseObj(std::string_view data, ObjMaterialUse& use) { return parse(data, &use); }

}  // namespace ct
