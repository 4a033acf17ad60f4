// What the importer reads from a glTF file's own JSON beside assimp: the texture coordinates a base colour texture
// reads (its TEXCOORD_n set and KHR_texture_transform), and what the file holds that is not rendered.
// docs/scene-format.md, "glTF scenes".
#pragma once

#include <nlohmann/json.hpp>

#include <set>
#include <string>
#include <vector>

#include "core/math.h"

namespace ct {

/// The JSON of a .gltf file or of a .glb's first chunk; null when it cannot be read (assimp then reports the file).
nlohmann::json gltfJson(const std::string& path);

/// How a material's base colour texture reads texture coordinates: the set TEXCOORD_`set` (the texture's
/// `texCoord`, or the KHR_texture_transform's own `texCoord`, which overrides it), then the extension's affine map
/// uv' = T(offset) R(rotation) S(scale) uv in glTF's texture space (origin at the image's top left, the space
/// Mesh::uvs use).
struct GltfUvMapping {
  unsigned set = 0;
  Vec2 offset{0, 0};
  float rotation = 0;  ///< radians; positive turns +u towards -v (glTF's R = [cos sin; -sin cos])
  Vec2 scale{1, 1};
  Vec2 apply(const Vec2& uv) const;
};

/// One mapping per entry of `materials` (glTF material i is assimp's material i); the default for a material
/// without a base colour texture. Every texture of a material is checked, since assimp 5.2.5 reads their transforms
/// unchecked (a non-number in `scale` fails an assertion inside it). Throws std::runtime_error naming the JSON path
/// of a malformed value ("materials[1].pbrMetallicRoughness.baseColorTexture.extensions.KHR_texture_transform.scale[1]:
/// must be a finite number").
std::vector<GltfUvMapping> baseColorUvMappings(const nlohmann::json& gltf);

/// Adds to `ignored` what the file holds that is not rendered, one phrase per feature naming its materials or
/// names: extensions other than KHR_lights_punctual and KHR_texture_transform, scenes other than the default one,
/// normal / occlusion / emissive / metallic-roughness textures, alpha modes MASK and BLEND, base colour textures
/// whose sampler clamps or mirrors (lookups repeat), and vertex colours (COLOR_n).
void noteIgnoredGltfContent(const nlohmann::json& gltf, std::set<std::string>& ignored);

}  // namespace ct
