// An OBJ reader of our own for untrusted files, fuzzed like the PLY reader (tests/fuzz/mesh_import_fuzz.cpp):
// assimp's OBJ importer leaked its meshes on faces with out-of-range indices. Only geometry is read: `v`, `vt`, `vn`
// and `f` (polygons with `v`, `v/vt`, `v//vn` or `v/vt/vn` corners, 1-based or negative = relative indices);
// materials come from the scene, so `mtllib` and every other statement are ignored and no other file is opened.
#pragma once

#include <string_view>

#include "scene/ply_reader.h"

namespace ct {

/// Parses a whole OBJ file held in memory into one vertex per face corner (joined later by importMesh),
/// polygons fan-triangulated. Normals (and texture coordinates, as (s, t) = (u, 1 - v)) are kept only when every
/// corner names one. Throws std::runtime_error
/// "line <n>: <reason>" for a malformed number or an index out of range.
RawMesh parseObj(std::string_view data);

}  // namespace ct
