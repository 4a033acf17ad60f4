// A PLY reader of our own (ascii, binary_little_endian, binary_big_endian 1.0), for untrusted files: every count
// is checked against the bytes that remain before anything is allocated, every read is bounds-checked, and the
// parser only ever moves forward, so no input can crash it, exhaust memory or loop forever. It is fuzzed by
// tests/fuzz/mesh_import_fuzz.cpp. (assimp's PLY reader crashed, aborted and looped on malformed files.)
#pragma once

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "core/math.h"

namespace ct {

/// A triangle soup as read from a file, before vertices are joined or transformed.
struct RawMesh {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;  ///< one per position when the file has nx, ny, nz; else empty
  std::vector<Vec2> uvs;      ///< one (s, t) per position when the file has texture coordinates; else empty
  std::vector<std::array<uint32_t, 3>> triangles;  ///< polygons fan-triangulated; indices not yet range-checked
  std::vector<uint32_t> triangleMaterials;  ///< the file's material index per triangle, or empty (one material)
};

/// Parses a whole PLY file held in memory. The `vertex` element must have x, y, z properties (nx, ny, nz are
/// read when all three are present, and texture coordinates u, v or s, t as (s, t) = (u, 1 - v)); the `face` element's `vertex_indices` (or `vertex_index`) list gives
/// polygons, fan-triangulated (faces with fewer than 3 indices are skipped). Other elements and properties
/// are skipped. Throws std::runtime_error with the reason, located by header line ("line 3: ...") or, in the
/// data, by line (ascii) or byte offset (binary); a header count larger than the file can hold reads
/// "the header declares <n> '<element>' elements but the file holds only <size> bytes".
RawMesh parsePly(std::string_view data);

}  // namespace ct
