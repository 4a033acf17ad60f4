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

namespace ct {

MeshEdges buildMeshEdges(const Mesh& mesh) {
  // One record per (triangle, edge): the undirected key, then the face reference; sorted, equal keys are one edge.
  struct Record {
    uint64_t key;
    uint32_t ref;
  };
  std::vector<Record> records;
  records.reserve(mesh.triangles.size() * 3);
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    bool owned = false;
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
      if (a == b) continue;
      const uint32_t lo = std::min(a, b), hi = std::max(a, b);
      const uint32_t ref = (uint32_t(t) << 2) | (a > b ? MeshEdges::kReversed : 0u) | (owned ? 0u : MeshEdges::kOwner);
      owned = true;
      records.push_back({(uint64_t(lo) << 32) | hi, ref});
    }
  }
  std::sort(records.begin(), records.end(),
            [](const Record& x, const Record& y) { return x.key < y.key || (x.key == y.key && x.ref < y.ref); });
  MeshEdges out;
  out.faceRefs.reserve(records.size());
  for (size_t i = 0; i < records.size();) {
    size_t j = i;
    while (j < records.size() && records[j].key == records[i].key) ++j;
    MeshEdges::Edge e;
    e.a = uint32_t(records[i].key >> 32);
    e.b = uint32_t(records[i].key);
    e.firstFace = uint32_t(out.faceRefs.size());
    e.faceCount = uint32_t(j - i);
    for (size_t k = i; k < j; ++k) out.faceRefs.push_back(records[k].ref);
    e.special = e.faceCount != 2 || ((records[i].ref ^ records[i + 1].ref) & MeshEdges::kReversed) == 0;
    out.edges.push_back(e);
    i = j;
  }
  return out;
}

}  // namespace ct
