// Topology facts about meshes that the cone tracer can exploit.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <vector>

#include "scene/scene.h"

namespace ct {

/// The undirected edges of a mesh with their adjacent faces (for silhouette extraction). Edges are told apart by
/// where their ends lie, not by vertex index: files split vertices where normals or texture coordinates jump (hard
/// edges, UV seams, flat shading), and two faces meeting there share an edge all the same.
struct MeshEdges {
  /// A reference to a face adjacent to an edge: bits 2.. the triangle index; bit 0 set when the triangle runs
  /// along the edge from b to a (against the edge's own direction); bit 1 set when this edge is the triangle's
  /// owner (its first edge), so a walk over edges can visit each triangle once.
  static constexpr uint32_t kReversed = 1, kOwner = 2;
  static uint32_t triangleOf(uint32_t ref) { return ref >> 2; }

  struct Edge {
    uint32_t a = 0, b = 0;        ///< vertex indices, a < b: the first vertex at each end's position
    uint32_t firstFace = 0;       ///< into faceRefs
    uint32_t faceCount = 0;
    /// Not an edge shared by exactly two triangles running along it in opposite directions: a boundary,
    /// non-manifold or inconsistently oriented edge. Its faces never cancel, so it is always a candidate.
    bool special = false;
  };
  std::vector<Edge> edges;
  std::vector<uint32_t> faceRefs;
};

/// Each vertex's representative: the first vertex with the same position (bit for bit, -0 taken as +0).
/// Throws std::out_of_range for a triangle naming a vertex beyond the positions.
std::vector<uint32_t> weldedVertices(const Mesh& mesh);

/// Every undirected edge of `mesh` with its adjacent faces, the vertices welded by weldedVertices. Triangles with
/// two corners at one position are left out: they have no area, and the cone buffers draw nothing for them.
/// Throws std::out_of_range for a vertex index beyond the positions, std::length_error for 2^30 triangles or more.
MeshEdges buildMeshEdges(const Mesh& mesh);

/// Per triangle of `mesh` (with its edges), 1 when the part it belongs to is closed and consistently oriented: the
/// parts are the sets of triangles joined through edges of exactly two faces running opposite ways (ends compared
/// by position), and a part is closed when no other edge touches it. Every ray that meets a closed part (from
/// inside or outside) crosses exactly one of its triangles facing away from the ray's origin per entry/exit pair,
/// so its occlusion can be decided from the triangles of one facing alone (back-face culling for shadow cones),
/// whatever the rest of the mesh is: a closed model and an open floor in one mesh keep the model's culling.
/// Triangles left out of the edges (two corners at one place) get 0.
std::vector<uint8_t> closedParts(const Mesh& mesh, const MeshEdges& edges);

/// A mesh's edges (buildMeshEdges) and its closed parts (closedParts), built on first use, once, from any thread,
/// and then shared: the triangle mesh shape owns one (or shares its surface's, SurfaceTopology), and the silhouette
/// search reads the same edges, so a dense mesh's edges are built once per render however many parts need them.
/// They are kept as long as the topology (about 28 bytes per edge with its face references), also where only
/// closedness was asked for.
class MeshTopology {
 public:
  explicit MeshTopology(const Mesh& mesh) : m_mesh(mesh) {}
  MeshTopology(const Mesh&&) = delete;  // it keeps a reference to the mesh
  /// Rethrows buildMeshEdges' errors on every call until a build succeeds.
  const MeshEdges& edges() const {
    build();
    return m_edges;
  }
  /// Every triangle in the edges lies in a closed part (closedFaces), and some does.
  bool closed() const {
    build();
    return m_closed;
  }
  /// Per triangle, 1 when its part is closed and consistently oriented (closedParts): its faces towards an apex
  /// may be culled, whatever the rest of the mesh is.
  const std::vector<uint8_t>& closedFaces() const {
    build();
    return m_closedFaces;
  }
  const Mesh& mesh() const { return m_mesh; }

 private:
  void build() const;
  const Mesh& m_mesh;
  mutable std::atomic<bool> m_built{false};  ///< the members below are set (read without the lock)
  mutable std::mutex m_mutex;                ///< held while building
  mutable MeshEdges m_edges;
  mutable bool m_closed = false;
  mutable std::vector<uint8_t> m_closedFaces;
};

/// The scene's meshes by surface (Mesh::surface): each group the indices of one surface's meshes in scene order,
/// a mesh of surface -1 alone.
std::vector<std::vector<size_t>> meshSurfaces(const Scene& scene);

/// Several meshes as one: their positions and triangles, in order (the first one's material, object and source).
/// Throws std::out_of_range for a triangle naming a vertex beyond its own mesh's, std::length_error beyond 2^32
/// vertices.
Mesh joinMeshes(const std::vector<const Mesh*>& parts);

/// A surface of several meshes (a file's meshes, one per material): their joined copy and its topology, which the
/// parts' shapes share, so that they are culled by the closedness of the whole and the silhouette search reads the
/// whole's edges (each part alone is open along its borders with the others).
struct SurfaceTopology {
  explicit SurfaceTopology(Mesh joined) : mesh(std::move(joined)), topology(mesh) {}
  SurfaceTopology(const SurfaceTopology&) = delete;  // the topology refers to the mesh
  SurfaceTopology& operator=(const SurfaceTopology&) = delete;
  const Mesh mesh;
  const MeshTopology topology;
};

}  // namespace ct
