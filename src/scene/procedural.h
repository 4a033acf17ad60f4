// Meshes made in code, for tests and benchmarks whose exact answers need a known shape.
#pragma once

#include "scene/scene.h"

namespace ct {

/// Icosahedron subdivided `levels` times (20 * 4^levels triangles, shared vertices), every vertex on the sphere
/// (centre, radius); counter-clockwise seen from outside. Face normals (no vertex normals).
Mesh makeIcosphere(const Vec3& centre, float radius, int levels, uint32_t material = 0);

/// `mesh` with every triangle split into four at its edge midpoints, `levels` times (4^levels times the triangles,
/// the same surface; vertex normals averaged). For dense versions of a mesh in benchmarks and tests.
Mesh subdivideMidpoints(Mesh mesh, int levels);

/// makeIcosphere with every vertex moved radially by up to about 1.5 `bump` of the radius along a smooth random
/// field (seeded): concave, several layers deep from most viewpoints, still closed and consistently oriented.
Mesh makeBumpySphere(const Vec3& centre, float radius, int levels, float bump, uint64_t seed, uint32_t material = 0);

/// `mesh` with every vertex moved along its normal (the sum of its faces' winding normals, normalised) by a
/// uniform random amount in [-amount, amount] times the mesh's mean edge length (seeded): the same topology with a
/// rough surface, as scanned and photogrammetry meshes are at their triangles' scale. Vertices without a normal
/// stay. Vertex normals, if any, are dropped (they no longer fit).
Mesh roughen(Mesh mesh, float amount, uint64_t seed);

/// `mesh` with three vertices of its own for every triangle (normals and texture coordinates copied): the same
/// surface, indexed as a flat-shaded export writes it, where no two faces share a vertex index.
Mesh splitVerticesPerFace(const Mesh& mesh);

}  // namespace ct
