// Triangle-mesh import (PLY, OBJ and MTL by our own readers, glTF/GLB through assimp), with the scene format's object transform.
#pragma once

#include <functional>
#include <set>
#include <string>
#include <vector>

#include "core/math.h"
#include "scene/scene.h"

struct aiScene;

namespace ct {

/// An object's placement: p' = translate + Rz(rz) Ry(ry) Rx(rx) (scale * p), angles in degrees.
/// Every scale component must be non-zero (the normal transform needs the inverse).
struct MeshTransform {
  Vec3 scale{1, 1, 1};
  Vec3 rotateDeg{0, 0, 0};
  Vec3 translate{0, 0, 0};
};

/// Applies `t` to a point: scale, then rotate about x, then y, then z (degrees, right-handed), then translate.
/// Computed in double and rounded once, so equal inputs give bit-identical outputs.
Vec3 applyTransform(const MeshTransform& t, const Vec3& p);

/// Applies `t` to a normal: the inverse transpose of the linear part (R S^-1), renormalised to unit length.
/// Returns a non-finite vector if `n` is zero.
Vec3 applyNormalTransform(const MeshTransform& t, const Vec3& n);

/// True when the transform mirrors (odd number of negative scale components): triangle winding is flipped
/// on import so that face normals keep their orientation relative to the surface.
bool transformMirrors(const MeshTransform& t);

/// What a file holds besides its merged mesh, for objects that use the file's own materials.
struct MeshFileContents {
  std::string materialPrefix;              ///< in: prepended to every material name
  std::function<void(const aiScene&)> inspect;  ///< in, optional: sees the file as read, node hierarchy intact
  std::vector<uint32_t> triangleMaterial;  ///< file material index of each kept triangle, parallel to Mesh::triangles
  std::vector<Material> materials;         ///< the file's materials (mapFileMaterial), by file index
  std::vector<TextureSource> textures;     ///< the textures they name (Material::diffuseTexture indexes this)
  std::set<std::string> ignored;           ///< what those materials hold that is not used
};

/// Loads every mesh of a file (PLY and OBJ by our own readers, glTF/GLB by assimp with node transforms baked in; any
/// other extension is refused; all meshes merged into one), applies
/// `t`, keeps per-vertex normals when every mesh in the file has them (all unit after transform; if any
/// normal is zero or non-finite, all are dropped and renderers fall back to face normals), and joins
/// identical vertices exactly (same position and normal), so adjacent triangles share vertex indices and
/// bit-identical positions, as the cone rasterizer's watertightness needs. Triangles with a repeated
/// vertex index after joining are dropped. Mesh::source is set to `path`; material/objectIndex are left 0.
/// The file and every file it refers to (glTF buffers and images, an OBJ's MTL libraries and textures) must be
/// regular files of at most kMaxMeshFileBytes, the referenced ones inside the mesh's folder or one of
/// `referencedFolders` (the scene's `referenced_folders`; io/input_file.h checkReferencedFile); assimp's output is
/// validated (arrays present, indices in range, positions finite) before use.
/// `contents`, when given, receives the file's materials and each kept triangle's material (an OBJ's `usemtl`
/// materials from its MTL libraries, read by mtl_reader.h; a `usemtl` no library defines is an error).
/// Throws std::runtime_error: "cannot read '<path>': <reason>" for a missing, unreadable or malformed file,
/// "'<path>' contains no triangles", "'<path>': vertex <i> is not finite (x, y, z)".
Mesh importMesh(const std::string& path, const MeshTransform& t, MeshFileContents* contents = nullptr,
                const std::vector<std::string>& referencedFolders = {});

}  // namespace ct
