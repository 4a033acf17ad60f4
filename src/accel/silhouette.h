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
inline bool facesPoint(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& x) {
  const Vec3d ad{a.x, a.y, a.z};
  const Vec3d n = cross(Vec3d{b.x, b.y, b.z} - ad, Vec3d{c.x, c.y, c.z} - ad);
  return dot(n, Vec3d{x.x, x.y, x.z} - ad) > 0;
}

/// One mesh prepared for silhouette cones: its edges (MeshEdges) in a binary hierarchy whose nodes bound the faces
/// adjacent to their edges (a box) and those faces' unit normals (a cone of directions).
///
/// draw() gives a cone buffer the same coverage as drawing every triangle the triangle path draws (for closed,
/// consistently oriented meshes the triangles not facing the apex, else all), by linearity of winding numbers:
/// triangles lying wholly within the cone's depth range [zNear, tMax] contribute their edges, each counted with the
/// signs of its adjacent such faces (a face facing the apex of an open mesh counted reversed, so that all have the
/// orientation of the back faces); an edge whose counts cancel (two back faces, say) is no silhouette and is never
/// drawn. Triangles straddling the near or far plane are drawn as triangles (the fallback): only those are clipped
/// in depth. A node is skipped when its box misses the region whose edges can reach a buffer row on the counted
/// side of a pixel centre (see side()), or when its normal cone proves all its faces face the same way and either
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
  struct Node {
    Vec3 lo, hi;          ///< bounds of the faces adjacent to the node's edges
    Vec3 axis;            ///< unit mean of their normals
    /// Cosine and sine of the normal cone's half-angle plus the safety margin; cosHalf below -1 when no cone is
    /// known (or it is wider than 90 degrees).
    float cosHalf = -2, sinHalf = 0;
    uint32_t first = 0;   ///< leaf: first index into m_order; inner: index of the left child
    uint32_t right = 0;   ///< inner: index of the right child
    uint32_t count = 0;   ///< leaf: number of edges; 0 for inner nodes
    bool skippable = false;  ///< no special edge and no degenerate face below this node
  };
  /// +1 when the normal cone of `node` proves that all its faces face the apex, -1 when it proves none does, 0
  /// otherwise. c and half are the node box's centre relative to the apex and its half extent.
  int uniformFacing(const Node& node, const Vec3d& c, const Vec3d& half) const;
  uint32_t build(uint32_t first, uint32_t count, int depth);
  /// Exact per-edge work: the edge's count from its faces, and the fallback triangles it owns.
  /// inDepth: the caller proved every adjacent face lies within the depth range (no per-vertex test needed).
  void visitEdge(uint32_t e, bool inDepth, bool leftward, ConeBuffer& buffer, const Vec3& apex, Counts& counts,
                 const std::function<void(uint32_t)>& onEdge, const std::function<void(uint32_t)>& onFallback) const;

  const Mesh* m_mesh;
  bool m_closed;
  MeshEdges m_edges;
  std::vector<Vec3> m_faceNormals;    ///< unit, or zero for degenerate faces
  std::vector<Bounds3> m_edgeBounds;  ///< per edge: its adjacent faces
  std::vector<uint32_t> m_order;      ///< edge indices in leaf order
  std::vector<Node> m_nodes;
};

}  // namespace ct
