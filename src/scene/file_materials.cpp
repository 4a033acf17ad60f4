#include "scene/file_materials.h"

#include <assimp/material.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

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

void noteIgnored(const aiMaterial& m, std::set<std::string>& ignored) {
  for (int t = aiTextureType_DIFFUSE; t <= AI_TEXTURE_TYPE_MAX; ++t)
    if (m.GetTextureCount(static_cast<aiTextureType>(t)) > 0) ignored.insert("textures");
  if (auto o = readFloat(m, AI_MATKEY_OPACITY); o && *o < 1) ignored.insert("opacity");
  if (auto t = readFloat(m, AI_MATKEY_TRANSMISSION_FACTOR); t && *t > 0) ignored.insert("transmission");
}

}  // namespace

std::optional<float> phongExponentFromRoughness(float r) {
  r = std::clamp(r, 0.0f, 1.0f);
  if (r == 0) return std::nullopt;
  const double alpha = double(r) * r;
  return static_cast<float>(std::max(2.0 / (alpha * alpha) - 2.0, 1.0));
}

Material mapFileMaterial(const aiMaterial& m, const std::string& prefix, std::set<std::string>& ignored) {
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
    out.exponent = std::max(readFloat(m, AI_MATKEY_SHININESS).value_or(1.0f), 1.0f);
  }
  if (readColor(m, AI_MATKEY_COLOR_EMISSIVE, out.emission))
    out.emission *= std::max(readFloat(m, AI_MATKEY_EMISSIVE_INTENSITY).value_or(1.0f), 0.0f);
  noteIgnored(m, ignored);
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
    Mesh part;
    part.source = merged.source;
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
                              const std::vector<Material>& fileMaterials, int objectIndex) {
  for (auto& [material, part] : splitByMaterial(merged, triangleMaterial)) {
    part.material = static_cast<uint32_t>(scene.materials.size());
    part.objectIndex = objectIndex;
    scene.materials.push_back(material < fileMaterials.size() ? fileMaterials[material] : fileDefaultMaterial());
    scene.meshes.push_back(std::move(part));
  }
}

std::string ignoredWarning(const std::string& file, const std::set<std::string>& ignored) {
  if (ignored.empty()) return {};
  return fmt::format("'{}': ignored {}", file, fmt::join(ignored, ", "));
}

}  // namespace ct
