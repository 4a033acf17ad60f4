// The materials that model files carry (OBJ/MTL, glTF, ...), mapped onto the scene's diffuse + Phong model, and
// the split of a file's mesh into one object per material. The mapping is documented in docs/scene-format.md.
#pragma once

#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "scene/mtl_reader.h"
#include "scene/scene.h"

struct aiMaterial;
struct aiScene;

namespace ct {

/// Phong exponent for a glTF roughness r in [0, 1] (B. Walter et al., "Microfacet models for refraction through
/// rough surfaces", 2007: e = 2 / alpha^2 - 2 matches a Beckmann lobe of width alpha; alpha = r^2 as in glTF),
/// at least 1; nullopt (a perfect mirror) for r = 0.
std::optional<float> phongExponentFromRoughness(float r);

/// Diffuse reflectance of the material given to files that have none (assimp's AI_DEFAULT_MATERIAL_NAME).
inline constexpr float kFileDefaultDiffuse = 0.6f;

/// Turns the name a file's material gives its diffuse texture (assimp's form: a path, or "*N" for embedded image N)
/// into an index of the texture list it adds it to; throws std::runtime_error when the texture cannot be used.
using FileTextureResolver = std::function<uint32_t(const std::string& name)>;

/// One material of a file, named `prefix` + its name in the file. glTF metallic-roughness (recognised by a metallic
/// factor): kd = (1 - m) base, ks = m base, exponent from the roughness. Otherwise (MTL and other classic
/// formats): kd = Kd, ks = Ks, exponent = max(Ns, 1). Emissive colour (times its strength) becomes the emission.
/// The diffuse texture (glTF baseColorTexture, MTL map_Kd) goes through `texture` when given, and multiplies kd.
/// What the material holds that is not used is added to `ignored` as a short phrase ("opacity", "transmission");
/// its other textures are named from the file's JSON (gltf_json.h).
Material mapFileMaterial(const aiMaterial& m, const std::string& prefix, std::set<std::string>& ignored,
                         const FileTextureResolver& texture = {});

/// An MTL material (our own reader's), mapped as the classic formats in mapFileMaterial: kd = Kd, ks = Ks,
/// exponent = max(Ns, 1), emission = Ke, map_Kd through `texture` (when given) multiplying kd.
Material mapMtlMaterial(const MtlMaterial& m, const std::string& prefix, const FileTextureResolver& texture = {});

/// The texture file `name`, relative to the folder of the mesh file `meshPath`, which checkReferencedFile must allow
/// (inside that folder or one of `referencedFolders`). Checked by textureProblem; throws std::runtime_error
/// "texture '<name>': <reason>".
TextureSource meshFolderTexture(const std::string& meshPath, const std::string& name,
                                const std::vector<std::string>& referencedFolders);

/// The texture a mesh file names: an image embedded in `ai` ("*N", or a name assimp matches to one), else a file
/// relative to the mesh's folder that checkReferencedFile allows (inside that folder or `referencedFolders`).
/// Checked by textureProblem; throws std::runtime_error "texture '<name>': <reason>".
TextureSource fileTexture(const aiScene& ai, const std::string& meshPath, const std::string& name,
                          const std::vector<std::string>& referencedFolders);

/// Adds to `ignored` what a file's meshes hold that is not rendered: animations, skins, morph targets, points and lines.
void noteIgnoredGeometry(const aiScene& ai, std::set<std::string>& ignored);

/// noteIgnoredGeometry, and the file's cameras and lights (which a mesh object does not use).
void noteIgnoredSceneContent(const aiScene& ai, std::set<std::string>& ignored);

/// A merged mesh split by the file material of each triangle (`triangleMaterial`, parallel to merged.triangles):
/// one mesh per material that is used, in material order, holding only its vertices (positions, normals, uvs copied
/// exactly, so the parts still meet without gaps). Returns (material index in the file, mesh) pairs.
std::vector<std::pair<uint32_t, Mesh>> splitByMaterial(const Mesh& merged, const std::vector<uint32_t>& triangleMaterial);

/// Adds the parts of `merged` to scene.meshes with the file's own materials appended to scene.materials
/// (`fileMaterials`, by file index; their diffuseTexture indices point into `fileTextures`, which are appended to
/// scene.textures); each part gets `objectIndex`, and all of them one surface id (Mesh::surface: the index of the
/// first part), as parts of one surface. Only the materials some triangle uses are added.
void addMeshWithFileMaterials(Scene& scene, const Mesh& merged, const std::vector<uint32_t>& triangleMaterial,
                              const std::vector<Material>& fileMaterials, const std::vector<TextureSource>& fileTextures,
                              int objectIndex);

/// "'<file>': ignored <phrases joined by ', '>" for the scene's warnings, or empty when nothing was ignored.
std::string ignoredWarning(const std::string& file, const std::set<std::string>& ignored);

}  // namespace ct
