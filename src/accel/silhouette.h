// Silhouette-edge search for shadow cones (issue 9): a hierarchy over a mesh's edges that finds the edges whose
// adjacent faces differ in facing as seen from a cone's apex, so a cone draws a mesh's silhouette instead of its
// triangles (after Sander et al. 2000 and Johnson and Cohen 2001: spatial bounds plus a normal cone per node).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "core/math.h"
#include "scene/mesh_topology.h"
#include "scene/scene.h"

namespace ct {

class ConeBuffer;

/// The apex x lies strictly on the side of the triangle (a, b, c)'s winding normal (in double: the sign matters).
/// Shadow cones skip such triangles of closed, consistently oriented meshes.
/// The triangle's winding normal n = (b - a) x (c - a) in double and its vertex a: facesPoint's test, prepared once
/// (the silhouette search stores one per face, so that its facing tests read no vertices).
struct FacePlane {
  Vec3d n;
  Vec3 a;
  FacePlane() = default;
  FacePlane(const Vec3& a_, const Vec3& b, const Vec3& c) : a(a_) {
    const Vec3d ad{a.x, a.y, a.z};
    n = cross(Vec3d{b.x, b.y, b.z} - ad, Vec3d{c.x, c.y, c.z} - ad);
  }
  bool faces(const Vec3& x) const { return dot(n, Vec3d{x.x - double(a.x), x.y - double(a.y), x.z - double(a.z)}) > 0; }
};

inline bool facesPoint(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& x) {
  return FacePlane(a, b, c).faces(x);
}

/// One mesh prepared for silhouette cones: its edges (MeshEdges) in a binary hierarchy whose nodes bound the faces
/// adjacent to their edges (a box), those faces' unit normals (an axis and a chord) and their planes' offsets.
///
/// draw() gives a cone buffer the same coverage as drawing every triangle the triangle path draws (for closed,
/// consistently oriented meshes the triangles not facing the apex, else all), by linearity of winding numbers:
/// triangles lying wholly within the cone's depth range [zNear, tMax] contribute their edges, each counted with the
/// signs of its adjacent such faces (a face facing the apex of an open mesh counted reversed, so that all have the
/// orientation of the back faces); an edge whose counts cancel (two back faces, say) is no silhouette and is never
/// drawn. Triangles straddling the near or far plane are drawn as triangles (the fallback): only those are clipped
/// in depth. A node is skipped when its box misses the region whose edges can reach a buffer row on the counted
/// side of a pixel centre (see side()), or when its facing bound proves all its faces face the same way and either
/// it lies inside the depth range or they all face the apex of a closed mesh (culled) - unless it holds boundary,
/// non-manifold or degenerate elements.
class SilhouetteMesh {
 public:
  explicit SilhouetteMesh(const Mesh& mesh);

  struct Counts {
    uint64_t edges = 0;      ///< silhouette edges added to a buffer
    uint64_t fallbacks = 0;  ///< triangles drawn as triangles because they straddle the near or far plane
  };
  /// Adds this mesh's silhouette edges (as seen from `apex`, the cone's origin) to `buffer`'s pending winding numbers
  /// and draws its fallback triangles; the caller calls buffer.fillEdges() once after all meshes. With
  /// `bruteForce` every edge is examined (the reference for tests). onEdge / onFallback, when given, receive the
  /// edge index / triangle index of everything drawn.
  void draw(ConeBuffer& buffer, const Vec3& apex, Counts& counts, bool bruteForce = false,
            const std::function<void(uint32_t)>& onEdge = {},
            const std::function<void(uint32_t)>& onFallback = {}) const;

  /// Which way draw() counts winding numbers for this cone: None when the mesh's box misses the buffer's guard
  /// frustum (it covers nothing), else along +x (Right) or -x (Left), whichever side less of the box reaches
  /// beyond. Edges matter in the region of the depth range between the top and bottom guard planes and on the
  /// counted side of the other side plane.
  enum class Side { None, Right, Left };
  Side side(const ConeBuffer& buffer) const;

  const MeshEdges& edges() const { return m_edges; }
  const Mesh& mesh() const { return *m_mesh; }
  size_t nodeCount() const { return m_nodes.size(); }

 private:
  /// One cache line. Nodes are stored in depth-first order: an inner node's left child follows it.
  struct alignas(64) Node {
    Vec3 lo, hi;          ///< bounds of the faces adjacent to the node's edges
    Vec3 axis;            ///< unit mean of their normals
    /// An upper bound on |n - axis| over the faces' unit normals n (plus a margin), or -1 when no axis is known; the
    /// range of the faces' plane offsets n . (v0 - centre) from the box centre, rounded outwards.
    float chord = -1, offsetLo = 0, offsetHi = 0;
    uint32_t first = 0;         ///< leaf: first index into m_order; inner: index of the right child
    uint32_t count : 31 = 0;    ///< leaf: number of edges; 0 for inner nodes
    uint32_t skippable : 1 = 0; ///< no special edge and no degenerate face below this node
  };
  /// +1 when the node's facing bound proves that all its faces face the apex, -1 when it proves none does, 0
  /// otherwise. c and half are the node box's centre relative to the apex and its half extent.
  static int uniformFacing(const Node& node, const Vec3d& c, const Vec3d& half);
  /// Sets node.chord / offsetLo / offsetHi from the faces adjacent to the edges m_order[first, first + count).
  void setFacingBound(Node& node, uint32_t first, uint32_t count) const;
  uint32_t build(uint32_t first, uint32_t count, int depth);
  /// Exact per-edge work: the edge's count from its faces, and the fallback triangles it owns.
  /// inDepth: the caller proved every adjacent face lies within the depth range (no per-vertex test needed).
  void visitEdge(uint32_t slot, bool inDepth, bool leftward, ConeBuffer& buffer, const Vec3& apex, Counts& counts,
                 const std::function<void(uint32_t)>& onEdge, const std::function<void(uint32_t)>& onFallback) const;

  /// Lays the facing data out in leaf order (m_slots, m_slotFaces, m_faces), so that a leaf's edges and their
  /// faces lie together in memory: on large meshes the search is bound by memory latency, not arithmetic.
  void layOutFaces();

  const Mesh* m_mesh;
  bool m_closed;
  MeshEdges m_edges;
  std::vector<Vec3> m_faceNormals;    ///< unit, or zero for degenerate faces (build only)
  std::vector<Bounds3> m_edgeBounds;  ///< per edge: its adjacent faces (build only)
  std::vector<uint32_t> m_order;      ///< edge indices in leaf order
  /// Leaf slot k (edge m_order[k]): its end vertices and its face references m_slotFaces[m_slots[k].firstFace,
  /// m_slots[k + 1].firstFace) (the last slot is a sentinel), each an index into m_faces shifted by 2 with the
  /// MeshEdges::kReversed / kOwner bits of the edge's own reference.
  struct Slot {
    uint32_t firstFace, a, b;
  };
  std::vector<Slot> m_slots;
  std::vector<uint32_t> m_slotFaces;
  struct Face {
    FacePlane plane;
    uint32_t triangle;
  };
  std::vector<Face> m_faces;  ///< in order of first use by the leaf slots
  std::vector<Node> m_nodes;
};

}  // namespace ct
