// Smooth vertex normals for meshes that come without them (the mesh object's `smooth_normals` key).
#pragma once

#include "scene/scene.h"

namespace ct {

/// Crease angle that smooths across every edge: one normal per vertex.
inline constexpr float kSmoothAllDeg = 180;

/// Replaces mesh.normals by smooth shading normals. Each triangle corner gets the angle-weighted mean of the
/// face normals around its vertex (G. Thürmer, C. Wüthrich, "Computing vertex normals from polygonal facets",
/// 1998), over the faces whose normal is within `creaseDeg` (in (0, 180]) of the corner's own face normal;
/// sharper edges stay sharp. Where the corners of one vertex end up with different normals the vertex is split
/// into copies with the same position (bit-identical), so the mesh stays watertight for the cone rasterizer.
/// Degenerate triangles contribute nothing; a corner with no usable neighbour keeps its face normal (or +z for
/// a degenerate triangle). Face orientation follows the winding (counter-clockwise = front).
void computeSmoothNormals(Mesh& mesh, float creaseDeg);

}  // namespace ct
