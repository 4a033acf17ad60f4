#include "scene/mesh_topology.h"

#include <algorithm>
#include <vector>

namespace ct {

bool isClosedOriented(const Mesh& mesh) {
  if (mesh.triangles.size() < 4) return false;
  // Sort all directed edges; each must be unique, and its reverse must be present.
  std::vector<uint64_t> edges;
  edges.reserve(mesh.triangles.size() * 3);
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = t[k], b = t[(k + 1) % 3];
      if (a == b) return false;  // a collapsed triangle: no clean 2-manifold
      edges.push_back((uint64_t(a) << 32) | b);
    }
  std::sort(edges.begin(), edges.end());
  if (std::adjacent_find(edges.begin(), edges.end()) != edges.end()) return false;
  for (const uint64_t e : edges) {
    const uint64_t reverse = (e << 32) | (e >> 32);
    if (!std::binary_search(edges.begin(), edges.end(), reverse)) return false;
  }
  return true;
}

}  // namespace ct
