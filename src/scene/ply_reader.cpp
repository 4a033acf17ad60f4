#include "scene/ply_reader.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace ct {
namespace {

enum class Scalar { I8, U8, I16, U16, I32, U32, F32, F64 };

std::optional<Scalar> scalarType(std::string_view name) {
  static constexpr std::pair<std::string_view, Scalar> kNames[] = {
      {"char", Scalar::I8},    {"int8", Scalar::I8},     {"uchar", Scalar::U8},   {"uint8", Scalar::U8},
      {"short", Scalar::I16},  {"int16", Scalar::I16},   {"ushort", Scalar::U16}, {"uint16", Scalar::U16},
      {"int", Scalar::I32},    {"int32", Scalar::I32},   {"uint", Scalar::U32},   {"uint32", Scalar::U32},
      {"float", Scalar::F32},  {"float32", Scalar::F32}, {"double", Scalar::F64}, {"float64", Scalar::F64}};
  for (const auto& [n, t] : kNames)
    if (n == name) return t;
  return std::nullopt;
}

size_t scalarBytes(Scalar t) {
  switch (t) {
    case Scalar::I8: case Scalar::U8: return 1;
    case Scalar::I16: case Scalar::U16: return 2;
    case Scalar::I32: case Scalar::U32: case Scalar::F32: return 4;
    case Scalar::F64: return 8;
  }
  return 8;
}

bool isIntegerType(Scalar t) { return t != Scalar::F32 && t != Scalar::F64; }

struct Property {
  std::string name;
  Scalar type = Scalar::F32;  ///< the value type; for a list, the item type
  std::optional<Scalar> countType;  ///< set for list properties
};

struct Element {
  std::string name;
  uint64_t count = 0;
  std::vector<Property> properties;
  std::optional<size_t> find(std::string_view name, bool list) const {
    for (size_t i = 0; i < properties.size(); ++i)
      if (properties[i].name == name && properties[i].countType.has_value() == list) return i;
    return std::nullopt;
  }
};

enum class Format { Ascii, BinaryLittle, BinaryBig };

struct Header {
  Format format = Format::Ascii;
  std::vector<Element> elements;
  size_t dataStart = 0;
};

[[noreturn]] void fail(const std::string& message) { throw std::runtime_error(message); }

std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

/// One header line ("element", "property", "format", ...) applied to `h`; false at "end_header".
bool headerLine(const std::vector<std::string_view>& w, size_t lineNo, Header& h, bool& sawFormat) {
  auto bad = [&](const std::string& what) { fail(fmt::format("line {}: {}", lineNo, what)); };
  if (w.empty() || w[0] == "comment" || w[0] == "obj_info") return true;
  if (w[0] == "end_header") return false;
  if (w[0] == "format") {
    if (w.size() != 3) bad("expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
    if (w[1] == "ascii") h.format = Format::Ascii;
    else if (w[1] == "binary_little_endian") h.format = Format::BinaryLittle;
    else if (w[1] == "binary_big_endian") h.format = Format::BinaryBig;
    else bad(fmt::format("unknown format '{}'", w[1]));
    sawFormat = true;
  } else if (w[0] == "element") {
    uint64_t count = 0;
    if (w.size() != 3) bad("expected 'element <name> <count>'");
    const auto [end, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), count);
    if (ec != std::errc() || end != w[2].data() + w[2].size())
      bad(fmt::format("element count '{}' is not a non-negative integer", w[2]));
    h.elements.push_back({std::string(w[1]), count, {}});
  } else if (w[0] == "property") {
    if (h.elements.empty()) bad("property before any element");
    Property p;
    const bool list = w.size() >= 2 && w[1] == "list";
    if (w.size() != (list ? 5u : 3u)) bad("expected 'property <type> <name>' or 'property list <type> <type> <name>'");
    const auto type = scalarType(w[list ? 3 : 1]);
    if (!type) bad(fmt::format("unknown property type '{}'", w[list ? 3 : 1]));
    p.type = *type;
    if (list) {
      p.countType = scalarType(w[2]);
      if (!p.countType || !isIntegerType(*p.countType)) bad(fmt::format("list count type '{}' is not an integer type", w[2]));
    }
    p.name = std::string(w.back());
    h.elements.back().properties.push_back(std::move(p));
  } else {
    bad(fmt::format("unknown header keyword '{}'", w[0]));
  }
  return true;
}

/// Bytes one element needs at least: binary, every scalar (a list: its count); ascii, a digit and a separator each.
uint64_t minimumBytes(const Element& e, Format f) {
  uint64_t n = 0;
  for (const Property& p : e.properties) n += f == Format::Ascii ? 2 : scalarBytes(p.countType.value_or(p.type));
  return n;
}

Header parseHeader(std::string_view data) {
  Header h;
  bool sawFormat = false;
  size_t pos = 0;
  for (size_t lineNo = 1;; ++lineNo) {
    const size_t eol = data.find('\n', pos);
    if (eol == std::string_view::npos) fail("the header has no 'end_header' line");
    std::string_view line = data.substr(pos, eol - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = eol + 1;
    if (lineNo == 1) {
      if (line != "ply") fail("line 1: not a PLY file (expected 'ply')");
      continue;
    }
    if (!headerLine(words(line), lineNo, h, sawFormat)) break;
  }
  if (!sawFormat) fail("the header has no 'format' line");
  h.dataStart = pos;
  const uint64_t available = data.size() - pos + 1;  // + 1: the last value needs no separator after it
  for (const Element& e : h.elements) {
    const uint64_t each = minimumBytes(e, h.format);
    if (e.count > 0 && each == 0) fail(fmt::format("element '{}' has {} entries but no properties", e.name, e.count));
    if (each > 0 && e.count > available / each)
      fail(fmt::format("the header declares {} '{}' elements but the file holds only {} bytes", e.count, e.name,
                       data.size()));
  }
  return h;
}

/// Reads scalars from binary data, bounds-checked, in the file's byte order.
class BinaryReader {
 public:
  BinaryReader(std::string_view d, size_t pos, bool bigEndian) : m_d(d), m_pos(pos), m_big(bigEndian) {}
  double scalar(Scalar t) {
    const size_t n = scalarBytes(t);
    if (m_d.size() - m_pos < n) fail(fmt::format("byte {}: the file ends inside the data", m_pos));
    unsigned char b[8];
    std::memcpy(b, m_d.data() + m_pos, n);
    m_pos += n;
    if (m_big != (std::endian::native == std::endian::big)) std::reverse(b, b + n);
    return decode(t, b);
  }
  size_t remaining() const { return m_d.size() - m_pos; }
  size_t minimumBytes(Scalar t) const { return scalarBytes(t); }
  std::string where() const { return fmt::format("byte {}", m_pos); }

 private:
  template <class T>
  static double as(const unsigned char* b) {
    T v;
    std::memcpy(&v, b, sizeof v);
    return static_cast<double>(v);
  }
  static double decode(Scalar t, const unsigned char* b) {
    switch (t) {
      case Scalar::I8: return as<int8_t>(b);
      case Scalar::U8: return as<uint8_t>(b);
      case Scalar::I16: return as<int16_t>(b);
      case Scalar::U16: return as<uint16_t>(b);
      case Scalar::I32: return as<int32_t>(b);
      case Scalar::U32: return as<uint32_t>(b);
      case Scalar::F32: return as<float>(b);
      case Scalar::F64: return as<double>(b);
    }
    return 0;
  }
  std::string_view m_d;
  size_t m_pos;
  bool m_big;
};

/// Reads whitespace-separated numbers, counting lines for messages.
class AsciiReader {
 public:
  AsciiReader(std::string_view d, size_t pos, size_t line) : m_d(d), m_pos(pos), m_line(line) {}
  double scalar(Scalar) {
    while (m_pos < m_d.size() && isSpace(m_d[m_pos])) m_line += m_d[m_pos++] == '\n';
    if (m_pos == m_d.size()) fail(fmt::format("line {}: the file ends inside the data", m_line));
    const size_t start = m_pos;
    while (m_pos < m_d.size() && !isSpace(m_d[m_pos])) ++m_pos;
    const std::string_view token = m_d.substr(start, m_pos - start);
    double v = 0;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
    if (ec != std::errc() || end != token.data() + token.size())
      fail(fmt::format("line {}: '{}' is not a number", m_line, token.substr(0, 40)));
    return v;
  }
  size_t remaining() const { return m_d.size() - m_pos; }
  size_t minimumBytes(Scalar) const { return 2; }
  std::string where() const { return fmt::format("line {}", m_line); }

 private:
  static bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }
  std::string_view m_d;
  size_t m_pos;
  size_t m_line;
};

/// A list count or a vertex index: an integer in [0, 2^32).
template <class Reader>
uint32_t readIndex(Reader& in, Scalar t, const char* what) {
  const double v = in.scalar(t);
  if (!(v >= 0 && v < 4294967296.0) || v != std::floor(v))
    fail(fmt::format("{}: {} {} is not an integer in [0, 2^32)", in.where(), what, v));
  return static_cast<uint32_t>(v);
}

/// Reads (or skips) one list property; the items go to `items` unless it is null.
template <class Reader>
void readList(Reader& in, const Property& p, std::vector<uint32_t>* items) {
  const uint32_t n = readIndex(in, *p.countType, "list length");
  if (n > (in.remaining() + 1) / in.minimumBytes(p.type))
    fail(fmt::format("{}: a list of {} values does not fit in the rest of the file", in.where(), n));
  if (items) items->clear();
  for (uint32_t i = 0; i < n; ++i) {
    if (items) items->push_back(readIndex(in, p.type, "vertex index"));
    else in.scalar(p.type);
  }
}

/// Reads past one property whose values are not used.
template <class Reader>
void skipProperty(Reader& in, const Property& p) {
  if (p.countType) readList(in, p, nullptr);
  else in.scalar(p.type);
}

template <class Reader>
void readVertices(const Element& e, Reader& in, RawMesh& mesh) {
  std::optional<size_t> at[8];
  const char* names[8] = {"x", "y", "z", "nx", "ny", "nz", "u", "v"};
  for (int k = 0; k < 8; ++k) at[k] = e.find(names[k], false);
  if (!at[6] || !at[7]) at[6] = e.find("s", false), at[7] = e.find("t", false);
  for (int k = 0; k < 3; ++k)
    if (!at[k]) fail(fmt::format("element 'vertex' has no property '{}'", names[k]));
  const bool normals = at[3] && at[4] && at[5] && mesh.positions.empty();  // a second vertex element: none
  const bool uvs = at[6] && at[7] && mesh.positions.empty();
  mesh.positions.reserve(mesh.positions.size() + e.count);
  double value[8] = {};
  for (uint64_t v = 0; v < e.count; ++v) {
    for (size_t p = 0; p < e.properties.size(); ++p) {
      if (e.properties[p].countType) {
        skipProperty(in, e.properties[p]);  // no vertex list is used
        continue;
      }
      const double x = in.scalar(e.properties[p].type);
      for (int k = 0; k < 8; ++k)
        if (at[k] == p) value[k] = x;
    }
    auto f = [](double d) { return static_cast<float>(std::clamp(d, -1e300, 1e300)); };  // NaN stays NaN
    mesh.positions.push_back({f(value[0]), f(value[1]), f(value[2])});
    if (normals) mesh.normals.push_back({f(value[3]), f(value[4]), f(value[5])});
    if (uvs) mesh.uvs.push_back({f(value[6]), 1 - f(value[7])});
  }
}

template <class Reader>
void readFaces(const Element& e, Reader& in, RawMesh& mesh) {
  std::optional<size_t> list = e.find("vertex_indices", true);
  if (!list) list = e.find("vertex_index", true);
  if (!list) fail("element 'face' has no list property 'vertex_indices'");
  std::vector<uint32_t> polygon;
  for (uint64_t f = 0; f < e.count; ++f) {
    for (size_t p = 0; p < e.properties.size(); ++p) {
      if (p == *list) readList(in, e.properties[p], &polygon);
      else skipProperty(in, e.properties[p]);
    }
    for (size_t k = 2; k < polygon.size(); ++k) mesh.triangles.push_back({polygon[0], polygon[k - 1], polygon[k]});
    polygon.clear();
  }
}

template <class Reader>
RawMesh readBody(const Header& h, Reader& in) {
  RawMesh mesh;
  for (const Element& e : h.elements) {
    if (e.name == "vertex") {
      readVertices(e, in, mesh);
    } else if (e.name == "face") {
      readFaces(e, in, mesh);
    } else {
      for (uint64_t i = 0; i < e.count; ++i)
        for (const Property& p : e.properties) skipProperty(in, p);
    }
  }
  return mesh;
}

}  // namespace

RawMesh parsePly(std::string_view data) {
  const Header h = parseHeader(data);
  if (h.format == Format::Ascii) {
    const size_t headerLines = static_cast<size_t>(std::count(data.begin(), data.begin() + h.dataStart, '\n'));
    AsciiReader in(data, h.dataStart, headerLines + 1);
    return readBody(h, in);
  }
  BinaryReader in(data, h.dataStart, h.format == Format::BinaryBig);
  return readBody(h, in);
}

}  // namespace ct
