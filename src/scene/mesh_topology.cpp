#include "scene/mesh_topology.h"

#include <algorithm>
#include <cstring>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include <tbb/parallel_sort.h>
#include <tbb/task_arena.h>

namespace ct {

void MeshTopology::build() const {
  if (m_built.load(std::memory_order_acquire)) return;
  const std::lock_guard<std::mutex> lock(m_mutex);
  if (m_built.load(std::memory_order_relaxed)) return;
  // The build's parallel sort may run other tasks on this thread while it waits: isolated, none of them can be
  // one that asks this topology again (and would lock its mutex twice).
  MeshEdges edges;
  tbb::this_task_arena::isolate([&] { edges = buildMeshEdges(m_mesh); });  // a throw leaves it unbuilt
  m_closedFaces = closedParts(m_mesh, edges);
  // Closed as a whole: every triangle in the edges lies in a closed part.
  m_closed = !edges.faceRefs.empty() && std::all_of(edges.faceRefs.begin(), edges.faceRefs.end(), [&](uint32_t ref) {
    return m_closedFaces[MeshEdges::triangleOf(ref)] != 0;
  });
  m_edges = std::move(edges);
  m_built.store(true, std::memory_order_release);
}

std::vector<uint8_t> closedParts(const Mesh& mesh, const MeshEdges& edges) {
  // Union-find over the triangles, joined through simple edges; a part touched by any other edge is open.
  std::vector<uint32_t> parent(mesh.triangles.size());
  std::iota(parent.begin(), parent.end(), 0u);
  const auto root = [&](uint32_t t) {
    while (parent[t] != t) t = parent[t] = parent[parent[t]];
    return t;
  };
  for (const MeshEdges::Edge& e : edges.edges) {
    if (e.special) continue;
    const uint32_t a = root(MeshEdges::triangleOf(edges.faceRefs[e.firstFace]));
    const uint32_t b = root(MeshEdges::triangleOf(edges.faceRefs[e.firstFace + 1]));
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  std::vector<uint8_t> closed(mesh.triangles.size(), 0), rootOpen(mesh.triangles.size(), 0);
  for (const uint32_t ref : edges.faceRefs) closed[MeshEdges::triangleOf(ref)] = 1;  // in the edges at all
  for (const MeshEdges::Edge& e : edges.edges) {
    if (!e.special) continue;
    for (uint32_t k = 0; k < e.faceCount; ++k) {
      const uint32_t t = MeshEdges::triangleOf(edges.faceRefs[e.firstFace + k]);
      rootOpen[root(t)] = 1;
    }
  }
  for (uint32_t t = 0; t < closed.size(); ++t) closed[t] &= uint8_t(!rootOpen[root(t)]);
  return closed;
}

}  // namespace ct

namespace ct {

namespace {

/// One (triangle, edge) pair: the undirected key (lower vertex, higher vertex) and the face reference.
struct EdgeRecord {
  uint64_t key;
  uint32_t ref;
};

/// Calls f(record) for every edge of every triangle whose three corners lie at distinct places (`welded`:
/// weldedVertices), in triangle order; the first edge owns the triangle.
template <class F>
void forEachEdgeRecord(const Mesh& mesh, const std::vector<uint32_t>& welded, F&& f) {
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const uint32_t v[3] = {welded[mesh.triangles[t][0]], welded[mesh.triangles[t][1]], welded[mesh.triangles[t][2]]};
    if (v[0] == v[1] || v[1] == v[2] || v[2] == v[0]) continue;  // no area
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = v[k], b = v[(k + 1) % 3];
      const uint32_t lo = std::min(a, b), hi = std::max(a, b);
      const uint32_t ref = (uint32_t(t) << 2) | (a > b ? MeshEdges::kReversed : 0u) | (k == 0 ? MeshEdges::kOwner : 0u);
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
  const std::vector<EdgeRecord> records = sortedEdgeRecords(mesh, weldedVertices(mesh));
  // Equal keys are one edge.
  MeshEdges out;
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

std::vector<std::vector<size_t>> meshSurfaces(const Scene& scene) {
  std::map<int, size_t> groupOf;
  std::vector<std::vector<size_t>> groups;
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    const int surface = scene.meshes[m].surface;
    if (surface < 0) {
      groups.push_back({m});
      continue;
    }
    const auto [it, inserted] = groupOf.try_emplace(surface, groups.size());
    if (inserted) groups.emplace_back();
    groups[it->second].push_back(m);
  }
  return groups;
}

Mesh joinMeshes(const std::vector<const Mesh*>& parts) {
  if (parts.empty()) return {};
  Mesh joined = parts[0]->emptyCopy();
  for (const Mesh* part : parts) {
    if (joined.positions.size() + part->positions.size() > UINT32_MAX)
      throw std::length_error("joined meshes: more than 2^32 vertices");
    const uint32_t base = uint32_t(joined.positions.size()), count = uint32_t(part->positions.size());
    joined.positions.insert(joined.positions.end(), part->positions.begin(), part->positions.end());
    for (const auto& t : part->triangles) {
      for (const uint32_t v : t)
        if (v >= count)
          throw std::out_of_range("joined meshes: a triangle names vertex " + std::to_string(v) + " of " +
                                  std::to_string(count));
      joined.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
    }
  }
  return joined;
}

}  // namespace ct
