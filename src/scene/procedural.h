// Meshes made in code, for tests and benchmarks whose exact answers need a known shape.
#pragma once

#include "scene/scene.h"

namespace ct {

/// Icosahedron subdivided `levels` times (20 * 4^levels triangles, shared vertices), every vertex on the sphere
/// (centre, radius); counter-clockwise seen from outside. Face normals (no vertex normals).
Mesh makeIcosphere(const Vec3& centre, float radius, int levels, uint32_t material = 0);

}  // namespace ct
