// Topology facts about meshes that the cone tracer can exploit.
#pragma once

#include "scene/scene.h"

namespace ct {

/// True when the mesh is closed and consistently oriented: every directed edge (a, b) of a triangle appears exactly
/// once, and its reverse (b, a) exactly once, in another triangle. Then every ray that meets the mesh (from inside
/// or outside) crosses exactly one triangle facing away from the ray's origin per entry/exit pair, so occlusion can
/// be decided from the triangles of one facing alone (back-face culling for shadow cones).
bool isClosedOriented(const Mesh& mesh);

}  // namespace ct
