// An OBJ reader of our own for untrusted files, fuzzed like the PLY reader (tests/fuzz/mesh_import_fuzz.cpp):
// assimp's OBJ importer leaked its meshes on faces with out-of-range indices. Only geometry is read: `v`, `vt`, `vn`
// and `f` (polygons with `v`, `v/vt`, `v//vn` or `v/vt/vn` corners, 1-based or negative = relative indices), and,
// when asked, `mtllib` and `usemtl` (the MTL files are read by mtl_reader.h), with the other statements named as
// ignored (ObjMaterialUse::ignored).
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "scene/ply_reader.h"

namespace ct {

/// Parses a whole OBJ file held in memory into one vertex per face corner (joined later by importMesh),
/// polygons fan-triangulated. Normals (and texture coordinates, as (s, t) = (u, 1 - v)) are kept only when every
/// corner names one. Throws std::runtime_error
/// "line <n>: <reason>" for a malformed number or an index out of range.
RawMesh parseObj(std::string_view data);

/// The materials an OBJ refers to, and what it holds that is not rendered.
struct ObjMaterialUse {
  static constexpr uint32_t kNone = UINT32_MAX;  ///< a face before the first `usemtl`
  std::vector<std::string> libraries;  ///< `mtllib` file names, in file order
  std::vector<std::string> names;      ///< `usemtl` names, in order of first use
  std::vector<size_t> firstUseLine;    ///< the line of each name's first `usemtl`, parallel to names
  /// One phrase per ignored feature: "lines (OBJ l)", "points (OBJ p)", "smoothing groups (OBJ s)", "free-form
  /// curves and surfaces", "normals (only some face corners name one)", the same for texture coordinates, and
  /// "OBJ statement '<keyword>'" for any other statement but the object and group names `o` and `g`.
  std::set<std::string> ignored;
};

/// parseObj, also filling `use` and RawMesh::triangleMaterials (an index into use.names, or kNone).
RawMesh parseObj(std::string_view data, ObjMaterialUse& use);

}  // namespace ct
