#include "scene/mesh_topology.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include <tbb/parallel_sort.h>

namespace ct {

void MeshTopology::build() const {
  if (m_built.load(std::memory_order_acquire)) return;
  const std::lock_guard<std::mutex> lock(m_mutex);
  if (m_built.load(std::memory_order_relaxed)) return;
  MeshEdges edges = buildMeshEdges(m_mesh);  // a throw leaves it unbuilt, to be tried again
  m_closed = isClosedOriented(m_mesh, edges);
  m_edges = std::move(edges);
  m_built.store(true, std::memory_order_release);
}

bool isClosedOriented(const Mesh& mesh, const MeshEdges& edges) {
  if (mesh.triangles.size() < 4 || edges.collapsed) return false;  // a collapsed triangle: no clean 2-manifold
  // Every directed edge unique with its reverse present is: every undirected edge has exactly two faces, running
  // along it in opposite directions.
  return std::none_of(edges.edges.begin(), edges.edges.end(), [](const MeshEdges::Edge& e) { return e.special; });
}

}  // namespace ct

namespace ct {

namespace {

/// One (triangle, edge) pair: the undirected key (lower vertex, higher vertex) and the face reference.
struct EdgeRecord {
  uint64_t key;
  uint32_t ref;
};

/// Calls f(record) for every edge of every triangle that joins two distinct welded vertices (`welded`:
/// weldedVertices), in triangle order.
template <class F>
void forEachEdgeRecord(const Mesh& mesh, const std::vector<uint32_t>& welded, F&& f) {
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    bool owned = false;
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = welded[mesh.triangles[t][k]], b = welded[mesh.triangles[t][(k + 1) % 3]];
      if (a == b) continue;
      const uint32_t lo = std::min(a, b), hi = std::max(a, b);
      const uint32_t ref = (uint32_t(t) << 2) | (a > b ? MeshEdges::kReversed : 0u) | (owned ? 0u : MeshEdges::kOwner);
      owned = true;
      f(EdgeRecord{(uint64_t(lo) << 32) | hi, ref});
    }
  }
}

/// Every edge record sorted by (key, ref): a counting sort by the lower vertex straight from the triangles
/// (linear), then each vertex's few records by the higher vertex and the reference.
std::vector<EdgeRecord> sortedEdgeRecords(const Mesh& mesh, const std::vector<uint32_t>& welded) {
  // Face references hold the triangle index in 30 bits.
  if (mesh.triangles.size() >= (size_t(1) << 30))
    throw std::length_error("mesh edges: a mesh of 2^30 triangles or more is not supported");
  std::vector<size_t> start(mesh.positions.size() + 1, 0);
  forEachEdgeRecord(mesh, welded, [&](const EdgeRecord& r) { ++start[(r.key >> 32) + 1]; });
  for (size_t v = 1; v < start.size(); ++v) start[v] += start[v - 1];
  std::vector<EdgeRecord> sorted(start.back());
  std::vector<size_t> next(start.begin(), start.end() - 1);
  forEachEdgeRecord(mesh, welded, [&](const EdgeRecord& r) { sorted[next[r.key >> 32]++] = r; });
  for (size_t v = 0; v + 1 < start.size(); ++v)
    std::sort(sorted.begin() + start[v], sorted.begin() + start[v + 1], [](const EdgeRecord& x, const EdgeRecord& y) {
      return x.key < y.key || (x.key == y.key && x.ref < y.ref);
    });
  return sorted;
}

/// A vertex as weldedVertices sorts them: its position's bits (-0 taken as +0), then its index.
struct WeldKey {
  uint32_t x, y, z, index;
  bool operator<(const WeldKey& o) const {
    return x != o.x ? x < o.x : y != o.y ? y < o.y : z != o.z ? z < o.z : index < o.index;
  }
  bool samePlace(const WeldKey& o) const { return x == o.x && y == o.y && z == o.z; }
};

}  // namespace

std::vector<uint32_t> weldedVertices(const Mesh& mesh) {
  const size_t vertices = mesh.positions.size();
  for (const auto& t : mesh.triangles)
    for (const uint32_t v : t)
      if (v >= vertices)
        throw std::out_of_range("mesh edges: a triangle names vertex " + std::to_string(v) + " of " +
                                std::to_string(vertices));
  std::vector<WeldKey> keys(vertices);
  for (size_t v = 0; v < vertices; ++v) {
    const float c[3] = {mesh.positions[v].x + 0.0f, mesh.positions[v].y + 0.0f, mesh.positions[v].z + 0.0f};
    std::memcpy(&keys[v], c, sizeof c);
    keys[v].index = uint32_t(v);
  }
  // Each run of equal positions maps to its first (lowest) index.
  tbb::parallel_sort(keys.begin(), keys.end());
  std::vector<uint32_t> welded(vertices);
  uint32_t first = 0;
  for (size_t k = 0; k < vertices; ++k) {
    if (k == 0 || !keys[k].samePlace(keys[k - 1])) first = keys[k].index;
    welded[keys[k].index] = first;
  }
  return welded;
}

MeshEdges buildMeshEdges(const Mesh& mesh) {
  const std::vector<uint32_t> welded = weldedVertices(mesh);
  MeshEdges out;
  for (const auto& t : mesh.triangles) {
    const uint32_t a = welded[t[0]], b = welded[t[1]], c = welded[t[2]];
    out.collapsed |= a == b || b == c || c == a;
  }
  // Equal keys are one edge.
  const std::vector<EdgeRecord> records = sortedEdgeRecords(mesh, welded);
  out.faceRefs.reserve(records.size());
  out.edges.reserve(records.size() / 2 + 1);  // two faces per edge in a closed mesh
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
