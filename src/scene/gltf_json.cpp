#include "scene/gltf_json.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>

#include <fmt/format.h>

namespace ct {
namespace {

using Json = nlohmann::json;

/// The member `key` of `j` when `j` is an object that has it, else null.
const Json& member(const Json& j, const char* key) {
  static const Json kNull;
  if (!j.is_object()) return kNull;
  const auto it = j.find(key);
  return it == j.end() ? kNull : *it;
}

/// Element `index` of the top-level array `key` of `gltf` when both exist, else null.
const Json& element(const Json& gltf, const char* key, const Json& index) {
  static const Json kNull;
  const Json& array = member(gltf, key);
  if (!index.is_number_unsigned() || !array.is_array() || index.get<size_t>() >= array.size()) return kNull;
  return array[index.get<size_t>()];
}

[[noreturn]] void fail(const std::string& where, const std::string& why) {
  throw std::runtime_error(fmt::format("{}: {}", where, why));
}

unsigned readSet(const Json& v, const std::string& where) {
  if (!v.is_number_integer() || v.get<long long>() < 0 || v.get<long long>() > 64)
    fail(where, "must be a texture coordinate set number in [0, 64]");
  return static_cast<unsigned>(v.get<long long>());
}

float readFinite(const Json& v, const std::string& where) {
  if (!v.is_number() || !std::isfinite(v.get<double>()) || std::abs(v.get<double>()) > 1e30)
    fail(where, "must be a finite number");
  return v.get<float>();
}

Vec2 readPair(const Json& v, const std::string& where) {
  if (!v.is_array() || v.size() != 2) fail(where, "must be an array of two numbers");
  return {readFinite(v[0], where + "[0]"), readFinite(v[1], where + "[1]")};
}

/// The mapping of one textureInfo object (`info`, at JSON path `where`).
GltfUvMapping readMapping(const Json& info, const std::string& where) {
  GltfUvMapping m;
  if (const Json& set = member(info, "texCoord"); !set.is_null()) m.set = readSet(set, where + ".texCoord");
  const Json& t = member(member(info, "extensions"), "KHR_texture_transform");
  if (t.is_null()) return m;
  const std::string at = where + ".extensions.KHR_texture_transform";
  if (!t.is_object()) fail(at, "must be an object");
  if (const Json& v = member(t, "offset"); !v.is_null()) m.offset = readPair(v, at + ".offset");
  if (const Json& v = member(t, "rotation"); !v.is_null()) m.rotation = readFinite(v, at + ".rotation");
  if (const Json& v = member(t, "scale"); !v.is_null()) m.scale = readPair(v, at + ".scale");
  if (const Json& v = member(t, "texCoord"); !v.is_null()) m.set = readSet(v, at + ".texCoord");
  return m;
}

std::string nameOf(const Json& object, size_t i) {
  const Json& name = member(object, "name");
  return name.is_string() && !name.get<std::string>().empty() ? fmt::format("'{}'", name.get<std::string>().substr(0, 60))
                                                              : fmt::format("#{}", i);
}

/// "normal textures (materials 'a', #2)": one phrase per feature, naming where it is.
void addPhrases(const std::map<std::string, std::vector<std::string>>& where, const char* what,
                std::set<std::string>& ignored) {
  for (const auto& [feature, names] : where)
    ignored.insert(fmt::format("{} ({} {})", feature, what, fmt::join(names, ", ")));
}

/// Texture kinds, alpha modes and sampler wrap modes that materials use and the renderer does not.
void noteIgnoredMaterialContent(const Json& gltf, std::set<std::string>& ignored) {
  const Json& materials = member(gltf, "materials");
  if (!materials.is_array()) return;
  std::map<std::string, std::vector<std::string>> where;  // feature -> material names
  for (size_t i = 0; i < materials.size(); ++i) {
    const Json& m = materials[i];
    const Json& pbr = member(m, "pbrMetallicRoughness");
    const std::string name = nameOf(m, i);
    if (!member(pbr, "metallicRoughnessTexture").is_null()) where["metallic-roughness textures"].push_back(name);
    for (const char* kind : {"normal", "occlusion", "emissive"})
      if (!member(m, fmt::format("{}Texture", kind).c_str()).is_null())
        where[fmt::format("{} textures", kind)].push_back(name);
    if (const Json& mode = member(m, "alphaMode"); mode.is_string() && mode != "OPAQUE")
      where[fmt::format("alpha mode {}", mode.get<std::string>())].push_back(name);
    // Lookups repeat the image; a sampler asking to clamp (33071) or mirror (33648) is not followed.
    const Json& sampler = member(element(gltf, "textures", member(member(pbr, "baseColorTexture"), "index")), "sampler");
    const Json& s = element(gltf, "samplers", sampler);
    const auto repeats = [&](const char* wrap) {
      const Json& w = member(s, wrap);
      return !w.is_number_integer() || w.get<long long>() == 10497;
    };
    if (!repeats("wrapS") || !repeats("wrapT")) where["texture wrap modes other than repeat"].push_back(name);
  }
  addPhrases(where, "materials", ignored);
}

}  // namespace

Vec2 GltfUvMapping::apply(const Vec2& uv) const {
  const double c = std::cos(double(rotation)), s = std::sin(double(rotation));
  const double u = double(scale.x) * uv.x, v = double(scale.y) * uv.y;
  return {static_cast<float>(c * u + s * v + offset.x), static_cast<float>(-s * u + c * v + offset.y)};
}

Json gltfJson(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(20, '\0');
  in.read(head.data(), 20);
  head.resize(static_cast<size_t>(in.gcount()));
  // A .glb: little-endian header (magic, version, length), then the first chunk's length and type "JSON".
  if (head.size() == 20 && head.compare(0, 4, "glTF") == 0 && head.compare(16, 4, "JSON") == 0) {
    uint32_t length = 0;
    std::memcpy(&length, head.data() + 12, 4);
    std::error_code ec;
    const uintmax_t fileSize = std::filesystem::file_size(path, ec);
    if (ec || length > fileSize) return nullptr;  // a lying header: assimp reports the file
    std::string json(length, '\0');
    in.read(json.data(), length);
    json.resize(static_cast<size_t>(in.gcount()));
    return Json::parse(json, nullptr, false);
  }
  std::string text = head + std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return Json::parse(text, nullptr, false);
}

std::vector<GltfUvMapping> baseColorUvMappings(const Json& gltf) {
  const Json& materials = member(gltf, "materials");
  std::vector<GltfUvMapping> out;
  if (!materials.is_array()) return out;
  for (size_t i = 0; i < materials.size(); ++i) {
    const Json& m = materials[i];
    const Json& pbr = member(m, "pbrMetallicRoughness");
    const auto mapping = [&](const Json& info, const std::string& where) {
      return info.is_object() ? readMapping(info, fmt::format("materials[{}].{}", i, where)) : GltfUvMapping{};
    };
    out.push_back(mapping(member(pbr, "baseColorTexture"), "pbrMetallicRoughness.baseColorTexture"));
    // The other textures are not read, but assimp would read their transforms unchecked.
    mapping(member(pbr, "metallicRoughnessTexture"), "pbrMetallicRoughness.metallicRoughnessTexture");
    for (const char* kind : {"normalTexture", "occlusionTexture", "emissiveTexture"}) mapping(member(m, kind), kind);
  }
  return out;
}

void noteIgnoredGltfContent(const Json& gltf, std::set<std::string>& ignored) {
  std::vector<std::string> unmapped;
  if (const Json& used = member(gltf, "extensionsUsed"); used.is_array())
    for (const Json& e : used)
      if (e.is_string() && e != "KHR_lights_punctual" && e != "KHR_texture_transform") unmapped.push_back(e);
  if (!unmapped.empty()) ignored.insert(fmt::format("extensions {}", fmt::join(unmapped, ", ")));
  // assimp reads the default scene (`scene`, else the first) and nothing of the others.
  if (const Json& scenes = member(gltf, "scenes"); scenes.is_array() && scenes.size() > 1) {
    const Json& chosen = member(gltf, "scene");
    const size_t used = chosen.is_number_unsigned() ? chosen.get<size_t>() : 0;
    std::vector<std::string> names;
    for (size_t i = 0; i < scenes.size(); ++i)
      if (i != used) names.push_back(nameOf(scenes[i], i));
    ignored.insert(fmt::format("scenes other than the default one ({})", fmt::join(names, ", ")));
  }
  std::map<std::string, std::vector<std::string>> where;  // feature -> mesh names
  const Json& meshes = member(gltf, "meshes");
  for (size_t i = 0; meshes.is_array() && i < meshes.size(); ++i) {
    const Json& primitives = member(meshes[i], "primitives");
    bool colours = false;
    for (size_t p = 0; primitives.is_array() && p < primitives.size(); ++p)
      if (const Json& a = member(primitives[p], "attributes"); a.is_object())
        for (const auto& [key, value] : a.items()) colours = colours || key.rfind("COLOR_", 0) == 0;
    if (colours) where["vertex colours"].push_back(nameOf(meshes[i], i));
  }
  addPhrases(where, "meshes", ignored);
  noteIgnoredMaterialContent(gltf, ignored);
}

}  // namespace ct
