#include "scene/file_materials.h"

#include <assimp/material.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "io/input_file.h"
#include "materials/texture.h"
#include "scene/mesh_import.h"

namespace ct {
namespace {

/// A colour property, negative or non-finite components set to 0; false when the material lacks it.
bool readColor(const aiMaterial& m, const char* key, unsigned type, unsigned index, Color& out) {
  aiColor4D c;
  if (m.Get(key, type, index, c) != AI_SUCCESS) return false;
  auto sane = [](float v) { return std::isfinite(v) && v > 0 ? v : 0.0f; };
  out = {sane(c.r), sane(c.g), sane(c.b)};
  return true;
}

std::optional<float> readFloat(const aiMaterial& m, const char* key, unsigned type, unsigned index) {
  float v = 0;
  if (m.Get(key, type, index, v) != AI_SUCCESS || !std::isfinite(v)) return std::nullopt;
  return v;
}

/// The diffuse texture's name (glTF baseColorTexture, which assimp also lists as the diffuse one; MTL map_Kd).
std::optional<std::string> diffuseTextureName(const aiMaterial& m) {
  aiString path;
  if (m.GetTexture(aiTextureType_BASE_COLOR, 0, &path) == AI_SUCCESS || m.GetTexture(aiTextureType_DIFFUSE, 0, &path) == AI_SUCCESS)
    return std::string(path.C_Str());
  return std::nullopt;
}

/// Textures other than the base colour one are named per kind and material from the file's JSON (gltf_json.h).
void noteIgnored(const aiMaterial& m, std::set<std::string>& ignored) {
  if (auto o = readFloat(m, AI_MATKEY_OPACITY); o && *o < 1) ignored.insert("opacity");
  if (auto t = readFloat(m, AI_MATKEY_TRANSMISSION_FACTOR); t && *t > 0) ignored.insert("transmission");
}

/// The Phong exponent of a classic material's shininess (MTL Ns): at least 1.
float classicExponent(float shininess) { return std::max(shininess, 1.0f); }

}  // namespace

std::optional<float> phongExponentFromRoughness(float r) {
  r = std::clamp(r, 0.0f, 1.0f);
  if (r == 0) return std::nullopt;
  const double alpha = double(r) * r;
  return static_cast<float>(std::max(2.0 / (alpha * alpha) - 2.0, 1.0));
}

Material mapFileMaterial(const aiMaterial& m, const std::string& prefix, std::set<std::string>& ignored,
                         const FileTextureResolver& texture) {
  Material out;
  aiString name;
  const bool named = m.Get(AI_MATKEY_NAME, name) == AI_SUCCESS;
  out.name = prefix + (named ? name.C_Str() : "");
  if (auto metallic = readFloat(m, AI_MATKEY_METALLIC_FACTOR)) {
    Color base{1, 1, 1};
    if (!readColor(m, AI_MATKEY_BASE_COLOR, base)) readColor(m, AI_MATKEY_COLOR_DIFFUSE, base);
    const float k = std::clamp(*metallic, 0.0f, 1.0f);
    out.diffuse = base * (1 - k);
    out.specular = base * k;
    out.exponent = phongExponentFromRoughness(readFloat(m, AI_MATKEY_ROUGHNESS_FACTOR).value_or(1.0f));
  } else if (!named || std::string(name.C_Str()) == AI_DEFAULT_MATERIAL_NAME) {
    // assimp's stand-in for a file without materials: unnamed (PLY, STL) or AI_DEFAULT_MATERIAL_NAME (OBJ).
    out.diffuse = Color(kFileDefaultDiffuse);
    return out;
  } else {
    readColor(m, AI_MATKEY_COLOR_DIFFUSE, out.diffuse);
    readColor(m, AI_MATKEY_COLOR_SPECULAR, out.specular);
    out.exponent = classicExponent(readFloat(m, AI_MATKEY_SHININESS).value_or(1.0f));
  }
  if (readColor(m, AI_MATKEY_COLOR_EMISSIVE, out.emission))
    out.emission *= std::max(readFloat(m, AI_MATKEY_EMISSIVE_INTENSITY).value_or(1.0f), 0.0f);
  if (auto name = diffuseTextureName(m); name && texture) out.diffuseTexture = texture(*name);
  noteIgnored(m, ignored);
  return out;
}

TextureSource fileTexture(const aiScene& ai, const std::string& meshPath, const std::string& name,
                          const std::vector<std::string>& referencedFolders) {
  TextureSource t;
  if (const aiTexture* embedded = ai.GetEmbeddedTexture(name.c_str())) {
    if (embedded->mHeight != 0 || embedded->pcData == nullptr)
      throw std::runtime_error(fmt::format("texture '{}': only compressed (PNG, JPEG, ...) embedded images are read", name));
    t.path = fmt::format("{}: embedded image '{}'", meshPath, name);
    t.bytes = std::make_shared<const std::string>(reinterpret_cast<const char*>(embedded->pcData), embedded->mWidth);
    t.format = embedded->achFormatHint[0] ? embedded->achFormatHint : "png";
  } else {
    return meshFolderTexture(meshPath, name, referencedFolders);
  }
  if (std::string why = textureProblem(t); !why.empty())
    throw std::runtime_error(fmt::format("texture '{}': '{}' {}", name, t.path, why));
  return t;
}

TextureSource meshFolderTexture(const std::string& meshPath, const std::string& name,
                                const std::vector<std::string>& referencedFolders) {
  TextureSource t;
  const std::filesystem::path folder = std::filesystem::path(meshPath).parent_path();
  t.path = (folder / name).lexically_normal().string();
  if (const ReferencedFileCheck check = checkReferencedFile(t.path, meshPath, referencedFolders);
      !check.problem.empty())
    throw std::runtime_error(fmt::format("texture '{}': {}", name, check.problem));
  if (std::string why = textureProblem(t); !why.empty())
    throw std::runtime_error(fmt::format("texture '{}': '{}' {}", name, t.path, why));
  return t;
}

Material mapMtlMaterial(const MtlMaterial& m, const std::string& prefix, const FileTextureResolver& texture) {
  Material out;
  out.name = prefix + m.name;
  out.diffuse = m.kd;
  out.specular = m.ks;
  out.exponent = classicExponent(m.ns);
  out.emission = m.ke;
  if (m.mapKd && texture) out.diffuseTexture = texture(*m.mapKd);
  return out;
}

void noteIgnoredGeometry(const aiScene& ai, std::set<std::string>& ignored) {
  if (ai.mNumAnimations > 0) ignored.insert(fmt::format("{} animation(s)", ai.mNumAnimations));
  for (unsigned m = 0; m < ai.mNumMeshes; ++m) {
    const aiMesh& mesh = *ai.mMeshes[m];
    if (mesh.mNumBones > 0) ignored.insert("skins");
    if (mesh.mNumAnimMeshes > 0) ignored.insert("morph targets");
    if (mesh.mPrimitiveTypes & (aiPrimitiveType_POINT | aiPrimitiveType_LINE)) ignored.insert("points and lines");
  }
}

void noteIgnoredSceneContent(const aiScene& ai, std::set<std::string>& ignored) {
  if (ai.mNumCameras > 0) ignored.insert(fmt::format("{} camera(s)", ai.mNumCameras));
  if (ai.mNumLights > 0) ignored.insert(fmt::format("{} light(s)", ai.mNumLights));
  noteIgnoredGeometry(ai, ignored);
}

std::vector<std::pair<uint32_t, Mesh>> splitByMaterial(const Mesh& merged,
                                                       const std::vector<uint32_t>& triangleMaterial) {
  std::vector<uint32_t> used(triangleMaterial.begin(), triangleMaterial.end());
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  std::vector<std::pair<uint32_t, Mesh>> parts;
  std::vector<uint32_t> remap(merged.positions.size());
  for (uint32_t material : used) {
    Mesh part = merged.emptyCopy();
    std::fill(remap.begin(), remap.end(), UINT32_MAX);
    for (size_t t = 0; t < merged.triangles.size(); ++t) {
      if (triangleMaterial[t] != material) continue;
      std::array<uint32_t, 3> tri{};
      for (int k = 0; k < 3; ++k) {
        const uint32_t v = merged.triangles[t][k];
        if (remap[v] == UINT32_MAX) {
          remap[v] = static_cast<uint32_t>(part.positions.size());
          part.positions.push_back(merged.positions[v]);
          if (!merged.normals.empty()) part.normals.push_back(merged.normals[v]);
          if (!merged.uvs.empty()) part.uvs.push_back(merged.uvs[v]);
        }
        tri[k] = remap[v];
      }
      part.triangles.push_back(tri);
    }
    parts.emplace_back(material, std::move(part));
  }
  return parts;
}

namespace {

/// What a file without materials of its own (PLY, OBJ without MTL) is shaded with.
Material fileDefaultMaterial() {
  Material m;
  m.diffuse = Color(kFileDefaultDiffuse);
  return m;
}

}  // namespace

void addMeshWithFileMaterials(Scene& scene, const Mesh& merged, const std::vector<uint32_t>& triangleMaterial,
                              const std::vector<Material>& fileMaterials, const std::vector<TextureSource>& fileTextures,
                              int objectIndex) {
  const auto textureBase = static_cast<uint32_t>(scene.textures.size());
  scene.textures.insert(scene.textures.end(), fileTextures.begin(), fileTextures.end());
  const int surface = static_cast<int>(scene.meshes.size());  // unique: the index of its first part
  for (auto& [material, part] : splitByMaterial(merged, triangleMaterial)) {
    part.material = static_cast<uint32_t>(scene.materials.size());
    part.objectIndex = objectIndex;
    part.surface = surface;
    scene.materials.push_back(material < fileMaterials.size() ? fileMaterials[material] : fileDefaultMaterial());
    if (auto& t = scene.materials.back().diffuseTexture) *t += textureBase;
    scene.meshes.push_back(std::move(part));
  }
}

std::string ignoredWarning(const std::string& file, const std::set<std::string>& ignored) {
  if (ignored.empty()) return {};
  return fmt::format("'{}': ignored {}", file, fmt::join(ignored, ", "));
}

}  // namespace ct
