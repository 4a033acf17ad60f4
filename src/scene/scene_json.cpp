#include "scene/scene_json.h"

#include <algorithm>
#include <cctype>
#include <cfloat>
#include <climits>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "materials/texture.h"
#include "scene/file_materials.h"
#include "scene/gltf_scene.h"
#include "io/input_file.h"
#include "scene/mesh_import.h"
#include "scene/smooth_normals.h"

namespace ct {
namespace {

using Json = nlohmann::ordered_json;  // file order: materials keep their order, first error is the earliest

// Limits (docs/scene-format.md, "Limits"). Coordinates: fourth powers of scene distances stay finite in 32-bit
// floats (1e36 < 3.4e38), which the cone geometry and Embree's builder rely on. Light values and the colours of
// background and ambient: sums of many such terms, divided by small squared distances, stay finite. Material
// coefficients above 1 would gain energy at each bounce.
constexpr double kMaxCoordinate = 1e9;
constexpr float kMaxLightValue = 1e12f;
constexpr float kMaxMaterialValue = 1.0f;
constexpr float kMinFovDeg = 1e-3f;

/// True when `x` (or a component of `p`) lies beyond +-kMaxCoordinate, or is NaN.
bool beyondCoordinateLimit(double x) { return !(std::fabs(x) <= kMaxCoordinate); }
bool beyondCoordinateLimit(const Vec3& p) {
  return beyondCoordinateLimit(p.x) || beyondCoordinateLimit(p.y) || beyondCoordinateLimit(p.z);
}

// ---------------------------------------------------------------------------------------------------------
// "Did you mean" hints.

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// The candidate closest to `word` (case-insensitive edit distance), if it is close enough to be a typo.
std::optional<std::string> closest(const std::string& word, const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  size_t bestDistance = SIZE_MAX;
  for (const std::string& c : candidates) {
    const size_t d = editDistance(lower(word), lower(c));
    if (d < bestDistance) bestDistance = d, best = c;
  }
  if (!best || bestDistance > std::max<size_t>(2, word.size() / 3)) return std::nullopt;
  return best;
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

/// "; did you mean 'x'?" when a candidate is close, else "; expected one of a, b, c".
std::string hint(const std::string& word, const std::vector<std::string>& candidates, const char* listIntro) {
  if (auto c = closest(word, candidates)) return fmt::format("; did you mean '{}'?", *c);
  if (candidates.empty()) return "";
  return fmt::format("; {} {}", listIntro, joinNames(candidates));
}

bool isIdentifier(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

// ---------------------------------------------------------------------------------------------------------
// A JSON value with its path, and typed, checked accessors that throw SceneError naming that path.

class Node {
 public:
  Node(const Json& j, std::string path, const std::string& file) : m_j(&j), m_path(std::move(path)), m_file(&file) {}

  const Json& json() const { return *m_j; }
  const std::string& path() const { return m_path; }

  [[noreturn]] void fail(const std::string& message) const {
    throw SceneError(fmt::format("{}: {}: {}", *m_file, m_path.empty() ? "(root)" : m_path, message));
  }
  [[noreturn]] void expected(const std::string& what) const {
    fail(fmt::format("expected {}, got {}", what, m_j->type_name()));
  }

  std::string childPath(const std::string& key) const {
    if (!isIdentifier(key)) return fmt::format("{}[\"{}\"]", m_path, key);
    return m_path.empty() ? key : m_path + "." + key;
  }
  bool has(const std::string& key) const { return m_j->is_object() && m_j->contains(key); }
  /// Required member; "<path>.<key>: missing required key".
  Node child(const std::string& key) const {
    requireObject();
    const auto it = m_j->find(key);
    if (it == m_j->end()) Node(*m_j, childPath(key), *m_file).fail("missing required key");
    return Node(*it, childPath(key), *m_file);
  }
  std::optional<Node> optional(const std::string& key) const {
    requireObject();
    const auto it = m_j->find(key);
    if (it == m_j->end()) return std::nullopt;
    return Node(*it, childPath(key), *m_file);
  }
  Node element(size_t i) const { return Node((*m_j)[i], fmt::format("{}[{}]", m_path, i), *m_file); }

  void requireObject() const {
    if (!m_j->is_object()) expected("an object");
  }
  size_t arraySize() const {
    if (!m_j->is_array()) expected("an array");
    return m_j->size();
  }
  /// Every member must be one of `allowed`; otherwise "<path>.<key>: unknown key '<key>'; did you mean ...".
  void allowKeys(const std::vector<std::string>& allowed) const {
    requireObject();
    for (const auto& item : m_j->items())
      if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end())
        Node(item.value(), childPath(item.key()), *m_file)
            .fail(fmt::format("unknown key '{}'{}", item.key(), hint(item.key(), allowed, "valid keys are")));
  }

  /// Finite number (as double).
  double number() const {
    if (!m_j->is_number()) expected("a number");
    const double v = m_j->get<double>();
    if (!std::isfinite(v)) fail(fmt::format("must be a finite number, got {}", v));
    return v;
  }
  /// Finite number representable as a float.
  float real() const {
    const double v = number();
    if (std::fabs(v) > FLT_MAX) fail(fmt::format("{} is out of range for a 32-bit float", m_j->dump()));
    return static_cast<float>(v);
  }
  float realAbove(double lo) const {
    const float v = real();
    if (!(v > lo)) fail(fmt::format("must be > {}, got {}", lo, m_j->dump()));
    return v;
  }
  /// Integer-valued number (2.0 is accepted, 2.5 is not) in [lo, hi].
  int64_t integer(int64_t lo, int64_t hi) const {
    const int64_t v = anyInteger();
    if (v < lo || v > hi) {
      if (hi == INT_MAX) fail(fmt::format("must be >= {}, got {}", lo, m_j->dump()));
      fail(fmt::format("must be in [{}, {}], got {}", lo, hi, m_j->dump()));
    }
    return v;
  }
  int64_t anyInteger() const {
    if (m_j->is_number_unsigned()) {
      const uint64_t u = m_j->get<uint64_t>();
      if (u > static_cast<uint64_t>(INT64_MAX)) fail(fmt::format("integer {} is too large", u));
      return static_cast<int64_t>(u);
    }
    if (m_j->is_number_integer()) return m_j->get<int64_t>();
    if (!m_j->is_number()) expected("an integer");
    const double v = number();
    if (v != std::floor(v) || std::fabs(v) > 9.0e15) fail(fmt::format("expected an integer, got {}", m_j->dump()));
    return static_cast<int64_t>(v);
  }
  uint64_t unsignedInteger() const {
    if (m_j->is_number_unsigned()) return m_j->get<uint64_t>();
    if (m_j->is_number_integer()) fail(fmt::format("must be an unsigned integer, got {}", m_j->dump()));
    if (!m_j->is_number()) expected("an unsigned integer");
    const double v = number();
    if (v != std::floor(v) || v < 0 || v >= 18446744073709551616.0)
      fail(fmt::format("must be an unsigned integer, got {}", m_j->dump()));
    return static_cast<uint64_t>(v);
  }
  std::string string() const {
    if (!m_j->is_string()) expected("a string");
    return m_j->get<std::string>();
  }
  /// Array of exactly three finite numbers.
  Vec3 vec3() const {
    if (!m_j->is_array()) expected("an array of 3 numbers");
    if (m_j->size() != 3) fail(fmt::format("expected an array of 3 numbers, got {} element(s)", m_j->size()));
    return {element(0).real(), element(1).real(), element(2).real()};
  }
  /// A point or extent in the scene: every coordinate within +-kMaxCoordinate.
  Vec3 position() const {
    const Vec3 v = vec3();
    for (int i = 0; i < 3; ++i)
      if (beyondCoordinateLimit(v[i]))
        element(i).fail(fmt::format("{} is beyond the coordinate limit of +-{:g}", (*m_j)[i].dump(), kMaxCoordinate));
    return v;
  }
  /// Non-zero-length vector.
  Vec3 direction() const {
    const Vec3 v = vec3();
    if (!(lengthSquared(v) > 0) || !std::isfinite(lengthSquared(v))) fail("must be a non-zero, finite-length vector");
    return v;
  }
  /// Three numbers in [0, max] (colours, intensities, radiance).
  Color color(float max) const {
    const Vec3 v = vec3();
    for (int i = 0; i < 3; ++i) {
      if (v[i] < 0) element(i).fail(fmt::format("must be >= 0, got {}", (*m_j)[i].dump()));
      if (v[i] > max) element(i).fail(fmt::format("must be <= {:g}, got {}", max, (*m_j)[i].dump()));
    }
    return {v.x, v.y, v.z};
  }

 private:
  const Json* m_j;
  std::string m_path;
  const std::string* m_file;
};

// ---------------------------------------------------------------------------------------------------------
// Parsing: nlohmann's DOM builder behind a SAX front that records the error position (byte offset) and
// finds duplicate keys, which the DOM would silently collapse to the last one.

class CheckingSax {
 public:
  explicit CheckingSax(Json& root) : m_dom(root, false) {}

  bool null() { return value() && m_dom.null(); }
  bool boolean(bool v) { return value() && m_dom.boolean(v); }
  bool number_integer(Json::number_integer_t v) { return value() && m_dom.number_integer(v); }
  bool number_unsigned(Json::number_unsigned_t v) { return value() && m_dom.number_unsigned(v); }
  bool number_float(Json::number_float_t v, const Json::string_t& s) { return value() && m_dom.number_float(v, s); }
  bool string(Json::string_t& v) { return value() && m_dom.string(v); }
  bool binary(Json::binary_t& v) { return value() && m_dom.binary(v); }
  bool start_object(std::size_t n) {
    if (!value()) return false;
    m_frames.push_back({false, 0, {}, {}});
    return m_dom.start_object(n);
  }
  bool key(Json::string_t& k) {
    Frame& f = m_frames.back();
    f.key = k;
    if (!f.keys.insert(k).second && !m_duplicate) m_duplicate = path();
    return m_dom.key(k);
  }
  bool end_object() {
    m_frames.pop_back();
    return m_dom.end_object();
  }
  bool start_array(std::size_t n) {
    if (!value()) return false;
    m_frames.push_back({true, 0, {}, {}});
    return m_dom.start_array(n);
  }
  bool end_array() {
    m_frames.pop_back();
    return m_dom.end_array();
  }
  template <class Exception>
  bool parse_error(std::size_t position, const std::string& lastToken, const Exception& ex) {
    m_errorPosition = position;
    m_errorToken = lastToken;
    m_errorId = ex.id;
    m_error = ex.what();
    return false;
  }

  bool failed() const { return !m_error.empty(); }
  /// 0-based byte offset of the offending character (for an overflowing number: its first character).
  size_t errorOffset() const {
    if (m_errorId == 406) return m_errorPosition >= m_errorToken.size() ? m_errorPosition - m_errorToken.size() : 0;
    return m_errorPosition > 0 ? m_errorPosition - 1 : 0;
  }
  /// nlohmann's message without its "[json.exception...]" and "parse error at line L, column C: " prefixes.
  std::string errorMessage() const {
    std::string m = m_error;
    if (m.rfind("[json.exception.", 0) == 0 && m.find("] ") != std::string::npos) m = m.substr(m.find("] ") + 2);
    if (m.rfind("parse error", 0) == 0 && m.find(": ") != std::string::npos) m = m.substr(m.find(": ") + 2);
    return m;
  }
  const std::optional<std::string>& duplicateKeyPath() const { return m_duplicate; }

 private:
  struct Frame {
    bool isArray;
    size_t count;  // elements seen so far (arrays)
    std::string key;
    std::set<std::string> keys;
  };
  bool value() {
    if (!m_frames.empty() && m_frames.back().isArray) ++m_frames.back().count;
    return true;
  }
  std::string path() const {
    std::string p;
    for (const Frame& f : m_frames) {
      if (f.isArray) p += fmt::format("[{}]", f.count - 1);
      else if (isIdentifier(f.key)) p += (p.empty() ? "" : ".") + f.key;
      else p += fmt::format("[\"{}\"]", f.key);
    }
    return p;
  }

  nlohmann::detail::json_sax_dom_parser<Json> m_dom;
  std::vector<Frame> m_frames;
  std::optional<std::string> m_duplicate;
  size_t m_errorPosition = 0;
  std::string m_errorToken;
  int m_errorId = 0;
  std::string m_error;
};

Json parseDocument(const std::string& text, const std::string& file) {
  Json root;
  CheckingSax sax(root);
  Json::sax_parse(text, &sax, nlohmann::detail::input_format_t::json, true, false);
  if (sax.failed()) {
    // Line and column (1-based) of the byte offset; a column counts bytes from the line's start.
    const size_t offset = std::min(sax.errorOffset(), text.size());
    const size_t line = 1 + static_cast<size_t>(std::count(text.begin(), text.begin() + offset, '\n'));
    const size_t lineStart = offset == 0 ? 0 : text.rfind('\n', offset - 1);
    const size_t column = lineStart == std::string::npos || offset == 0 ? offset + 1 : offset - lineStart;
    throw SceneError(fmt::format("{}:{}:{}: {}", file, line, column, sax.errorMessage()));
  }
  if (const auto& dup = sax.duplicateKeyPath()) {
    throw SceneError(fmt::format("{}: {}: duplicate key", file, *dup));
  }
  return root;
}

// ---------------------------------------------------------------------------------------------------------
// The scene's sections.

Camera parseCamera(const Node& root) {
  const Node n = root.child("camera");
  n.allowKeys({"eye", "look_at", "up", "fov"});
  Camera c;
  c.eye = n.child("eye").position();
  const Node lookAt = n.child("look_at");
  c.lookAt = lookAt.position();
  if (c.lookAt == c.eye || !(lengthSquared(c.lookAt - c.eye) > 0)) lookAt.fail("must differ from camera.eye");
  const Vec3 forward = normalize(c.lookAt - c.eye);
  auto parallel = [&](const Vec3& up) { return length(cross(forward, normalize(up))) < 1e-6f; };
  if (auto up = n.optional("up")) {
    c.up = up->direction();
    if (parallel(c.up)) up->fail("must not be parallel to the view direction (look_at - eye)");
  } else if (parallel(c.up)) {
    c.up = {0, 0, forward.y < 0 ? -1.0f : 1.0f};  // a vertical view: image top towards -z looking down, +z up
  }
  const Node fov = n.child("fov");
  c.fovDeg = fov.real();
  if (!(c.fovDeg >= kMinFovDeg && c.fovDeg < 180))
    fov.fail(fmt::format("must be in [{:g}, 180), got {}", kMinFovDeg, fov.json().dump()));
  return c;
}

void parseLook(const Node& image, Look& look) {
  if (auto v = image.optional("exposure")) {
    look.exposureEv = v->real();
    if (std::fabs(look.exposureEv) > kMaxExposureEv)
      v->fail(fmt::format("must be in [-{0}, {0}] (EV), got {1}", kMaxExposureEv, v->json().dump()));
  }
  if (auto v = image.optional("tonemap")) {
    const std::string s = v->string();
    const auto curve = parseToneCurve(s);
    if (!curve) v->fail(fmt::format("unknown tone curve '{}'{}", s, hint(s, toneCurveNames(), "expected one of")));
    look.curve = *curve;
  }
}

void parseRender(const Node& root, RenderSettings& r, Look& look, bool imageOptional) {
  if (!imageOptional || root.has("image")) {
    const Node image = root.child("image");
    image.allowKeys({"width", "height", "exposure", "tonemap"});
    // With `import` a side may be left out: importedImageSize gave it to the glTF loader, which set both.
    if (!imageOptional || image.has("width")) r.width = static_cast<int>(image.child("width").integer(1, 16384));
    if (!imageOptional || image.has("height")) r.height = static_cast<int>(image.child("height").integer(1, 16384));
    parseLook(image, look);
  }

  const auto n = root.optional("render");
  if (!n) return;
  n->allowKeys({"spp", "shadows", "reflections", "shadow_samples", "glossy_samples", "cone_buffer", "glossy_buffer",
                "glossy_grid", "max_depth", "seed"});
  // Same bound as `render --spp`: beyond it the per-thread sample scratch alone would need gigabytes.
  if (auto v = n->optional("spp")) r.spp = static_cast<int>(v->integer(1, 65536));
  if (auto v = n->optional("shadows")) {
    const std::string s = v->string();
    const auto mode = parseShadowMode(s);
    if (!mode) v->fail(fmt::format("unknown shadow mode '{}'{}", s, hint(s, shadowModeNames(), "expected one of")));
    r.shadows = *mode;
  }
  if (auto v = n->optional("reflections")) {
    const std::string s = v->string();
    const auto mode = parseReflectionMode(s);
    if (!mode)
      v->fail(fmt::format("unknown reflection mode '{}'{}", s, hint(s, reflectionModeNames(), "expected one of")));
    r.reflections = *mode;
  }
  if (auto v = n->optional("shadow_samples")) r.shadowSamples = static_cast<int>(v->integer(1, 65536));
  if (auto v = n->optional("glossy_samples")) r.glossySamples = static_cast<int>(v->integer(1, 65536));
  if (auto v = n->optional("cone_buffer")) r.coneBuffer = static_cast<int>(v->integer(4, 256));
  if (auto v = n->optional("glossy_buffer")) r.glossyBuffer = static_cast<int>(v->integer(8, 256));
  if (auto v = n->optional("glossy_grid")) r.glossyGrid = static_cast<int>(v->integer(1, 256));
  if (auto v = n->optional("max_depth")) r.maxDepth = static_cast<int>(v->integer(0, 64));
  if (auto v = n->optional("seed")) r.seed = v->unsignedInteger();
}

/// `diffuse_texture`: an image file relative to the scene file, added to scene.textures once checked.
uint32_t parseTexture(const Node& n, const std::string& baseDir, Scene& scene) {
  const std::string name = n.string();
  if (name.empty()) n.fail("must not be empty");
  TextureSource t{(std::filesystem::path(baseDir) / name).lexically_normal().string(), nullptr, {}};
  if (const std::string why = textureProblem(t); !why.empty()) n.fail(fmt::format("'{}': {}", t.path, why));
  scene.textures.push_back(std::move(t));
  return static_cast<uint32_t>(scene.textures.size() - 1);
}

std::vector<Material> parseMaterials(const Node& root, const std::string& baseDir, Scene& scene) {
  std::vector<Material> out;
  const auto n = root.optional("materials");
  if (!n) return out;
  n->requireObject();
  for (const auto& item : n->json().items()) {
    const Node m = n->child(item.key());
    m.allowKeys({"diffuse", "specular", "exponent", "diffuse_texture"});
    Material mat;
    mat.name = item.key();
    if (auto v = m.optional("diffuse_texture")) {
      mat.diffuseTexture = parseTexture(*v, baseDir, scene);
      mat.diffuse = Color(1);  // the texture alone, unless `diffuse` scales it
    }
    if (auto v = m.optional("diffuse")) mat.diffuse = v->color(kMaxMaterialValue);
    if (auto v = m.optional("specular")) mat.specular = v->color(kMaxMaterialValue);
    if (auto v = m.optional("exponent")) mat.exponent = v->realAbove(0);
    out.push_back(std::move(mat));
  }
  return out;
}

std::string typeOf(const Node& n, const std::vector<std::string>& types, const char* kind) {
  n.requireObject();
  const Node t = n.child("type");
  const std::string s = t.string();
  if (std::find(types.begin(), types.end(), s) == types.end())
    t.fail(fmt::format("unknown {} type '{}'{}", kind, s, hint(s, types, "expected one of")));
  return s;
}

/// A sphere's bounds (centre +- radius) must stay within the coordinate limit.
void requireBoundedExtent(const Node& radiusNode, const Vec3& center, float radius) {
  for (int i = 0; i < 3; ++i)
    if (beyondCoordinateLimit(std::fabs(double(center[i])) + radius))
      radiusNode.fail(fmt::format("center +- radius is beyond the coordinate limit (|center[{}]| + radius > {:g})", i,
                                  kMaxCoordinate));
}

void parsePointLight(const Node& l, Light& light) {
  l.allowKeys({"type", "position", "intensity"});
  light.position = l.child("position").position();
  light.power = l.child("intensity").color(kMaxLightValue);
}

void parseSphereLight(const Node& l, Light& light) {
  l.allowKeys({"type", "center", "radius", "radiance"});
  light.position = l.child("center").position();
  light.radius = l.child("radius").realAbove(0);
  requireBoundedExtent(l.child("radius"), light.position, light.radius);
  light.power = l.child("radiance").color(kMaxLightValue);
}

/// An angle in degrees in (0, max].
float angleDegrees(const Node& n, double max) {
  const float v = n.realAbove(0);
  if (!(v <= max)) n.fail(fmt::format("must be <= {:g} degrees, got {}", max, n.json().dump()));
  return v;
}

void parseSunLight(const Node& l, Light& light) {
  l.allowKeys({"type", "direction", "angular_diameter", "irradiance"});
  light.direction = normalize(l.child("direction").direction());
  if (const auto a = l.optional("angular_diameter")) light.angleDeg = angleDegrees(*a, 90);
  light.power = l.child("irradiance").color(kMaxLightValue);
}

void parseQuadLight(const Node& l, Light& light) {
  l.allowKeys({"type", "origin", "edge1", "edge2", "radiance"});
  light.position = l.child("origin").position();
  light.edge1 = l.child("edge1").direction();
  const Node edge2 = l.child("edge2");
  light.edge2 = edge2.direction();
  const double cosine = dot(light.edge1, light.edge2) / (length(light.edge1) * length(light.edge2));
  if (!(std::fabs(cosine) <= 1e-4))
    edge2.fail(fmt::format("must be perpendicular to edge1 (a quad light is a rectangle), got an angle of {:.4g} degrees",
                           std::acos(std::clamp(cosine, -1.0, 1.0)) * 180 / kPiD));
  for (const Vec3& p : {light.position + light.edge1, light.position + light.edge1 + light.edge2,
                        light.position + light.edge2})
    for (int i = 0; i < 3; ++i)
      if (!(std::fabs(p[i]) <= kMaxCoordinate))
        edge2.fail(fmt::format("a corner of the quad is beyond the coordinate limit of +-{:g}", kMaxCoordinate));
  light.power = l.child("radiance").color(kMaxLightValue);
}

void parseDiskLight(const Node& l, Light& light) {
  l.allowKeys({"type", "center", "normal", "radius", "radiance"});
  light.position = l.child("center").position();
  light.direction = normalize(l.child("normal").direction());
  light.radius = l.child("radius").realAbove(0);
  requireBoundedExtent(l.child("radius"), light.position, light.radius);
  light.power = l.child("radiance").color(kMaxLightValue);
}

void parseSpotLight(const Node& l, Light& light) {
  l.allowKeys({"type", "position", "direction", "cone_angle", "falloff_angle", "intensity", "radius"});
  light.position = l.child("position").position();
  light.direction = normalize(l.child("direction").direction());
  light.angleDeg = angleDegrees(l.child("cone_angle"), 90);
  const Node falloff = l.child("falloff_angle");
  light.falloffDeg = falloff.real();
  if (!(light.falloffDeg >= 0 && light.falloffDeg <= light.angleDeg))
    falloff.fail(fmt::format("must be in [0, cone_angle = {:g}] degrees, got {}", light.angleDeg, falloff.json().dump()));
  light.power = l.child("intensity").color(kMaxLightValue);
  if (const auto r = l.optional("radius")) {
    light.radius = r->realAbove(0);
    requireBoundedExtent(*r, light.position, light.radius);
  }
}

/// The light types of the scene format: name, type, parser (each name written here only).
struct LightKind {
  const char* name;
  Light::Type type;
  void (*parse)(const Node&, Light&);
};
const std::vector<LightKind>& lightKinds() {
  static const std::vector<LightKind> kinds = {
      {"point", Light::Type::Point, parsePointLight},
      {"sphere", Light::Type::Sphere, parseSphereLight},
      {"quad", Light::Type::Quad, parseQuadLight},
      {"disk", Light::Type::Disk, parseDiskLight},
      {"sun", Light::Type::Sun, parseSunLight},
      {"spot", Light::Type::Spot, parseSpotLight},
  };
  return kinds;
}

std::vector<Light> parseLights(const Node& root) {
  std::vector<Light> out;
  const auto n = root.optional("lights");
  if (!n) return out;
  std::vector<std::string> names;
  for (const LightKind& k : lightKinds()) names.push_back(k.name);
  const size_t count = n->arraySize();
  for (size_t i = 0; i < count; ++i) {
    const Node l = n->element(i);
    Light light;
    light.objectIndex = static_cast<int>(i);
    const std::string type = typeOf(l, names, "light");
    for (const LightKind& k : lightKinds())
      if (type == k.name) {
        light.type = k.type;
        k.parse(l, light);
      }
    out.push_back(light);
  }
  return out;
}

uint32_t materialIndex(const Node& object, const std::vector<Material>& materials) {
  const Node m = object.child("material");
  const std::string name = m.string();
  std::vector<std::string> names;
  for (size_t i = 0; i < materials.size(); ++i) {
    if (materials[i].name == name) return static_cast<uint32_t>(i);
    names.push_back(materials[i].name);
  }
  if (names.empty()) m.fail(fmt::format("unknown material '{}' (no materials are defined)", name));
  m.fail(fmt::format("unknown material '{}'{}", name, hint(name, names, "defined materials are")));
}

Mesh parseTriangles(const Node& o) {
  Mesh mesh;
  mesh.source = "triangles";
  const Node vertices = o.child("vertices");
  const size_t nv = vertices.arraySize();
  for (size_t i = 0; i < nv; ++i) mesh.positions.push_back(vertices.element(i).position());
  const Node indices = o.child("indices");
  const size_t nt = indices.arraySize();
  if (nt == 0) indices.fail("must contain at least one triangle");
  for (size_t t = 0; t < nt; ++t) {
    const Node tri = indices.element(t);
    if (!tri.json().is_array()) tri.expected("an array of 3 vertex indices");
    if (tri.json().size() != 3) tri.fail(fmt::format("expected an array of 3 vertex indices, got {} element(s)", tri.json().size()));
    std::array<uint32_t, 3> idx{};
    for (size_t k = 0; k < 3; ++k) {
      const Node e = tri.element(k);
      const int64_t v = e.anyInteger();
      if (v < 0 || static_cast<uint64_t>(v) >= nv) e.fail(fmt::format("index {} out of range ({} vertices)", v, nv));
      idx[k] = static_cast<uint32_t>(v);
    }
    mesh.triangles.push_back(idx);
  }
  return mesh;
}

Mesh parseQuad(const Node& o) {
  const Vec3 origin = o.child("origin").position();
  const Vec3 e1 = o.child("edge1").direction();
  const Node edge2 = o.child("edge2");
  const Vec3 e2 = edge2.direction();
  if (length(cross(e1, e2)) <= 1e-6f * length(e1) * length(e2)) edge2.fail("is parallel to edge1 (the quad has no area)");
  Mesh mesh;
  mesh.source = "quad";
  mesh.positions = {origin, origin + e1, origin + e1 + e2, origin + e2};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  mesh.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};  // s along edge1, t = 1 - (fraction along edge2): an upright image
  for (const Vec3& p : mesh.positions)
    if (beyondCoordinateLimit(p))
      edge2.fail(fmt::format("a corner of the quad is beyond the coordinate limit of +-{:g}", kMaxCoordinate));
  return mesh;
}

/// Every vertex of an imported (and transformed) mesh within the coordinate limit.
void requireBoundedVertices(const Node& file, const Mesh& mesh) {
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    const Vec3& p = mesh.positions[v];
    if (beyondCoordinateLimit(p))
      file.fail(fmt::format("'{}': vertex {} ({:g}, {:g}, {:g}) is beyond the coordinate limit of +-{:g} after the "
                            "transform", mesh.source, v, p.x, p.y, p.z, kMaxCoordinate));
  }
}

MeshTransform parseTransform(const Node& o) {
  MeshTransform t;
  const auto n = o.optional("transform");
  if (!n) return t;
  n->allowKeys({"scale", "rotate", "translate"});
  if (auto s = n->optional("scale")) {
    if (s->json().is_number()) {
      const float k = s->real();
      t.scale = {k, k, k};
    } else {
      t.scale = s->vec3();
    }
    for (int i = 0; i < 3; ++i)
      if (t.scale[i] == 0) (s->json().is_number() ? *s : s->element(i)).fail("must be non-zero, got 0");
  }
  if (auto r = n->optional("rotate")) t.rotateDeg = r->vec3();
  if (auto tr = n->optional("translate")) t.translate = tr->position();
  return t;
}

/// `smooth_normals`: true (every edge smoothed), false (off: 0 is returned), or a crease angle in (0, 180] degrees.
float smoothingCrease(const Node& n) {
  if (n.json().is_boolean()) return n.json().get<bool>() ? kSmoothAllDeg : 0;
  if (!n.json().is_number()) n.expected("true, false or a crease angle in degrees");
  const float deg = n.real();
  if (!(deg > 0 && deg <= kSmoothAllDeg)) n.fail(fmt::format("must be in (0, 180] degrees, got {}", n.json().dump()));
  return deg;
}

/// `referenced_folders`: folders (relative to the scene file's folder, or absolute) that the files meshes refer to may
/// also come from, besides each mesh's own folder; each must be an existing folder.
std::vector<std::string> parseReferencedFolders(const Node& root, const std::string& baseDir) {
  std::vector<std::string> folders;
  const auto n = root.optional("referenced_folders");
  if (!n) return folders;
  for (size_t i = 0, count = n->arraySize(); i < count; ++i) {
    const Node e = n->element(i);
    const std::string name = e.string();
    if (name.empty()) e.fail("must not be empty");
    const std::string resolved = (std::filesystem::path(baseDir) / name).lexically_normal().string();
    std::error_code ec;
    if (!std::filesystem::is_directory(resolved, ec)) e.fail(fmt::format("'{}' is not a folder", resolved));
    folders.push_back(resolved);
  }
  return folders;
}

void parseObjects(const Node& root, const std::string& baseDir, const std::vector<std::string>& referencedFolders,
                  Scene& scene) {
  const Node n = root.child("objects");
  const size_t count = n.arraySize();
  for (size_t i = 0; i < count; ++i) {
    const Node o = n.element(i);
    const int index = static_cast<int>(i);
    const std::string type = typeOf(o, {"sphere", "plane", "quad", "triangles", "mesh"}, "object");
    if (type == "sphere") {
      o.allowKeys({"type", "center", "radius", "material"});
      Sphere s{o.child("center").position(), o.child("radius").realAbove(0), materialIndex(o, scene.materials), index};
      requireBoundedExtent(o.child("radius"), s.center, s.radius);
      scene.spheres.push_back(s);
    } else if (type == "plane") {
      o.allowKeys({"type", "point", "normal", "material"});
      Plane p{o.child("point").position(), normalize(o.child("normal").direction()), materialIndex(o, scene.materials), index};
      scene.planes.push_back(p);
    } else {
      Mesh mesh;
      if (type == "quad") {
        o.allowKeys({"type", "origin", "edge1", "edge2", "material"});
        mesh = parseQuad(o);
      } else if (type == "triangles") {
        o.allowKeys({"type", "vertices", "indices", "material"});
        mesh = parseTriangles(o);
      } else {
        o.allowKeys({"type", "file", "material", "transform", "smooth_normals"});
        const Node file = o.child("file");
        const std::string name = file.string();
        if (name.empty()) file.fail("must not be empty");
        const MeshTransform t = parseTransform(o);
        const std::string resolved = (std::filesystem::path(baseDir) / name).lexically_normal().string();
        MeshFileContents contents;
        contents.materialPrefix = name + ":";
        contents.inspect = [&contents](const aiScene& ai) { noteIgnoredSceneContent(ai, contents.ignored); };
        try {
          mesh = importMesh(resolved, t, o.has("material") ? nullptr : &contents, referencedFolders);
        } catch (const std::exception& e) {
          file.fail(e.what());
        }
        requireBoundedVertices(file, mesh);
        if (auto smooth = o.optional("smooth_normals"))
          if (const float crease = smoothingCrease(*smooth); crease > 0) computeSmoothNormals(mesh, crease);
        if (!o.has("material")) {
          addMeshWithFileMaterials(scene, mesh, contents.triangleMaterial, contents.materials, contents.textures, index);
          if (std::string w = ignoredWarning(resolved, contents.ignored); !w.empty())
            scene.warnings.push_back(fmt::format("{}: {}", file.path(), w));
          continue;
        }
      }
      mesh.material = materialIndex(o, scene.materials);
      mesh.objectIndex = index;
      scene.meshes.push_back(std::move(mesh));
    }
  }
}

/// With `import`, the sides `image` gives are handed to the glTF loader as the CLI's size flags are: the file's camera
/// (or the view framing its bounds) is set up for them, and its aspect ratio fills in a side left out.
GltfImageSize importedImageSize(const Node& root) {
  GltfImageSize size;
  const auto image = root.optional("image");
  if (!image) return size;
  if (auto w = image->optional("width")) size.width = static_cast<int>(w->integer(1, 16384));
  if (auto h = image->optional("height")) size.height = static_cast<int>(h->integer(1, 16384));
  return size;
}

/// `import`: a glTF file (loadGltfScene, resolved like mesh files) whose scene the JSON's keys add to; its
/// sourcePath is the resolved file. Whether it ends up without lights is checked after the JSON's own lights.
Scene importGltf(const Node& n, const std::string& baseDir, const std::vector<std::string>& referencedFolders,
                 const GltfImageSize& size) {
  const std::string name = n.string();
  if (!isGltfPath(name)) n.fail(fmt::format("'{}' is not a glTF file (.gltf or .glb)", name));
  const std::string resolved = (std::filesystem::path(baseDir) / name).lexically_normal().string();
  Scene scene;
  try {
    scene = loadGltfScene(resolved, size, GltfLightWarning::ByCaller, referencedFolders);
  } catch (const SceneError& e) {
    n.fail(e.what());
  }
  for (std::string& w : scene.warnings) w = n.path() + ": " + w;
  return scene;
}

}  // namespace

size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

Scene parseSceneText(const std::string& text, const std::string& sourceName, const std::string& baseDir) {
  const Json doc = parseDocument(text, sourceName);
  const Node root(doc, "", sourceName);
  root.allowKeys({"camera", "image", "render", "background", "ambient", "materials", "lights", "objects", "import",
                  "referenced_folders"});
  const std::vector<std::string> referencedFolders = parseReferencedFolders(root, baseDir);

  // With `import`, the glTF file's scene comes first and camera, image and objects become optional.
  const bool imported = root.has("import");
  const GltfImageSize importSize = imported ? importedImageSize(root) : GltfImageSize{};
  Scene scene = imported ? importGltf(root.child("import"), baseDir, referencedFolders, importSize) : Scene{};
  const std::string importedFile = scene.sourcePath;
  scene.sourcePath = sourceName;
  if (!imported || root.has("camera")) scene.camera = parseCamera(root);
  parseRender(root, scene.render, scene.look, imported);
  if (importSize.width && importSize.height) scene.sizeAspect = 0;  // the JSON's own size: flags change one side only
  if (auto v = root.optional("background")) scene.background = v->color(kMaxLightValue);
  if (auto v = root.optional("ambient")) scene.ambient = v->color(kMaxLightValue);
  for (Material& m : parseMaterials(root, baseDir, scene)) scene.materials.push_back(std::move(m));
  for (const Light& l : parseLights(root)) scene.lights.push_back(l);
  if (imported && scene.lights.empty())
    scene.warnings.push_back(root.child("import").path() + ": " + noLightsWarning(importedFile));
  if (!imported || root.has("objects")) parseObjects(root, baseDir, referencedFolders, scene);
  return scene;
}

std::string coneDensityWarning(const Scene& scene) {
  const bool cones = scene.render.shadows == ShadowMode::Cone || scene.render.reflections == ReflectionMode::Cone;
  size_t triangles = 0;
  for (const Mesh& m : scene.meshes) triangles += m.triangles.size();
  if (!cones || triangles <= kConeTriangleWarning) return {};
  return fmt::format("warning: {} triangles with cone shadows or reflections: every cone draws every triangle "
                     "inside it, so this render may be very slow (the rays modes scale better)", triangles);
}

Scene loadSceneFile(const std::string& path) {
  std::string text;
  try {
    text = readInputFile(path, kMaxSceneFileBytes);
  } catch (const std::runtime_error& e) {
    const std::string why = e.what();
    throw SceneError(fmt::format("{}: cannot open scene file{}", path, why == "no such file" ? "" : ": " + why));
  }
  const std::string baseDir = std::filesystem::path(path).parent_path().string();
  return parseSceneText(text, path, baseDir);
}

Scene loadSceneOrGltfFile(const std::string& path, const GltfImageSize& size) {
  if (isGltfPath(path)) return loadGltfScene(path, size);  // applies the size before framing its camera
  Scene scene = loadSceneFile(path);
  applyImageSize(size, scene);
  return scene;
}

}  // namespace ct
