// Silhouette-edge search for shadow cones: a hierarchy over a mesh's edges that finds the edges whose
// adjacent faces differ in facing as seen from a cone's apex, so a cone draws a mesh's silhouette instead of its
// triangles (after Sander et al. 2000 and Johnson and Cohen 2001: spatial bounds plus a normal cone per node).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "core/math.h"
#include "scene/mesh_topology.h"
#include "scene/scene.h"

namespace ct {

class ConeBuffer;

/// The apex x lies strictly on the side of the triangle (a, b, c)'s winding normal (in double: the sign matters).
/// Shadow cones skip such triangles of closed, consistently oriented parts (closedParts).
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
  bool faces(const Vec3& x) const { return faces(Vec3d{x.x, x.y, x.z}); }
  bool faces(const Vec3d& x) const {
    return dot(n, Vec3d{x.x - double(a.x), x.y - double(a.y), x.z - double(a.z)}) > 0;
  }
};

inline bool facesPoint(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& x) {
  return FacePlane(a, b, c).faces(x);
}

/// One mesh prepared for silhouette cones: its edges (MeshEdges) in a hierarchy (built binary, searched four nodes
/// at a time) whose nodes bound the faces adjacent to their edges (a box), those faces' unit normals (an axis and a
/// chord) and their planes' offsets.
///
/// draw() gives a cone buffer the same coverage as drawing every triangle the triangle path draws (in closed,
/// consistently oriented parts, MeshTopology::closedFaces, the triangles not facing the apex, else all), by
/// linearity of winding numbers:
/// triangles lying wholly within the cone's depth range [zNear, tMax] contribute their edges, each counted with the
/// signs of its adjacent such faces (a face facing the apex in an open part counted reversed, so that all have the
/// orientation of the back faces); an edge whose counts cancel (two back faces, say) is no silhouette and is never
/// drawn. Triangles straddling the near or far plane are drawn as triangles (the fallback): only those are clipped
/// in depth. A node is skipped when its box misses the region where edges can count (the guard frustum and, beyond
/// the counted side, the escape plane: Side, regionMatters), or when its facing bound proves all its faces face the
/// same way and either it lies inside the depth range or they all face the apex in closed parts (culled) - unless
/// it holds boundary, non-manifold or degenerate elements.
class SilhouetteMesh {
 public:
  /// Over the edges of `topology` (its mesh's), which must outlive this.
  explicit SilhouetteMesh(const MeshTopology& topology);
  SilhouetteMesh(const MeshTopology&&) = delete;
  /// Over the edges of `mesh`, built here (a topology of its own).
  explicit SilhouetteMesh(const Mesh& mesh);
  SilhouetteMesh(const Mesh&&) = delete;  // it keeps a pointer to the mesh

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

  /// How draw() counts winding numbers for a cone (ConeBuffer::addEdge): along -x or +x (`leftward`), and closing
  /// the outline beyond that side via the top or the bottom guard plane (`viaTop`), each the way less of the mesh's
  /// box reaches beyond; `covers` is false when the box misses the buffer's guard frustum (the mesh covers nothing).
  /// Edges matter within the guard frustum and where, beyond the counted side's guard, they cross the escape plane:
  /// the region regionPlanes describes.
  struct Side {
    bool covers = false, leftward = false, viaTop = false;
  };

  const MeshEdges& edges() const { return *m_edges; }
  const Mesh& mesh() const { return *m_mesh; }

  /// A check of the build: the hierarchy's lanes whose bounds fail for an edge or face below them (a face's vertex
  /// outside the lane's box; a skippable lane above a special edge or a degenerate face; a closed lane above a face
  /// of an open part; a face's unit normal,
  /// rounded to float as the build rounds it, beyond the lane's chord from its axis, or its plane offset from the
  /// lane's centre outside the lane's range; the search uses the last two only on skippable lanes).
  struct BoundCheck {
    size_t failures = 0;      ///< lanes whose bounds fail (0 when sound)
    size_t facingBounds = 0;  ///< facing bounds checked
    size_t merged = 0;        ///< of those, merged from children (lanes over 2048 edges) with a chord below 1
    size_t lanes = 0, closedLanes = 0;  ///< lanes, and those marked closed
  };
  BoundCheck checkBounds() const;

 private:
  /// The constructors' work: the hierarchy over the edges of `topology`.
  void prepare(const MeshTopology& topology);
  Side side(const ConeBuffer& buffer) const;
  /// A node of the binary hierarchy (build only): one cache line, in depth-first order, the left child implicit.
  struct alignas(64) Node {
    Vec3 lo, hi;          ///< bounds of the faces adjacent to the node's edges
    Vec3 axis;            ///< unit mean of their normals
    /// An upper bound on |n - axis| over the faces' unit normals n (plus a margin), or -1 when no axis is known; the
    /// range of the faces' plane offsets n . (v0 - centre) from the box centre, rounded outwards.
    float chord = -1, offsetLo = 0, offsetHi = 0;
    uint32_t first = 0;         ///< leaf: first index into m_order; inner: index of the right child
    uint32_t count : 30 = 0;    ///< leaf: number of edges; 0 for inner nodes
    uint32_t skippable : 1 = 0; ///< no special edge and no degenerate face below this node
    uint32_t closed : 1 = 0;    ///< every face below lies in a closed part
  };
  /// A node as the scalar tests see it: its box as a centre and a half extent, and its facing bound (as in Node,
  /// the offsets measured from this centre).
  struct NodeBound {
    Vec3 centre, half, axis;
    float chord, offsetLo, offsetHi;
    bool skippable, closed;
  };
  /// A leaf: its edge slots [firstSlot, firstSlot + slotCount) and the faces of its simple edges (faceCount of them in
  /// m_faceQuads from firstQuad on), so that each face's facing is found once per leaf. A simple edge has two faces
  /// running opposite ways; bit k of `general` marks slot firstSlot + k as any other edge (one face, more than two,
  /// two running the same way), drawn by visitEdge; bit k of `reversed` marks a simple edge whose first face runs
  /// b -> a, bit k of `open` one whose faces lie in an open part.
  struct Leaf {
    uint32_t firstSlot, slotCount, firstQuad, faceCount;
    uint32_t general, reversed, open;
  };
  static constexpr uint32_t kMaxLeafSlots = 32;  // the bits of one edge mask
  /// Four faces of a leaf for its facing tests: each face's vertex a and winding normal n rounded to float (a filter
  /// with an error bound; a NaN normal leaves every decision to FacePlane::faces), its index in m_faces (for
  /// FacePlane::faces, where the filter cannot decide), and the leaf's simple edges it is the first / second face
  /// of (bit k: slot firstSlot + k).
  struct alignas(16) FaceQuad {
    float ax[4], ay[4], az[4], nx[4], ny[4], nz[4];
    uint32_t face[4], first[4], second[4];
  };
  /// The search's hierarchy: the binary one collapsed to up to four nodes per record, laid out by lane for the
  /// per-cone search's vector tests. The box of lane i is a float centre with a half extent that absorbs the
  /// centre's rounding, and the facing bound's offsets are widened by the same amount. Lane i is the leaf
  /// m_leaves[child[i]] when count[i] > 0, else the WideNode child[i].
  struct alignas(64) WideNode {
    float cx[4], cy[4], cz[4], hx[4], hy[4], hz[4];
    float ax[4], ay[4], az[4], chord[4], offLo[4], offHi[4];
    uint32_t child[4], count[4];  ///< count: a leaf's slot count
    uint8_t lanes = 0;      ///< bit i: lane i holds a node
    uint8_t skippable = 0;  ///< bit i: lane i's node is skippable
    uint8_t closed = 0;     ///< bit i: every face below lane i lies in a closed part
    NodeBound bound(int i) const {
      return {{cx[i], cy[i], cz[i]}, {hx[i], hy[i], hz[i]}, {ax[i], ay[i], az[i]}, chord[i], offLo[i], offHi[i],
              (skippable >> i & 1) != 0, (closed >> i & 1) != 0};
    }
  };
  /// Bounds the binary hierarchy's depth: median splits of at most 2^32 edges stop within 32 levels.
  static constexpr int kMaxDepth = 33;
  /// Entries a walk's stack needs: each record pops one and pushes at most four, one level down.
  static constexpr int kSearchStack = 3 * kMaxDepth + 4;
  class LaneTests;

  /// Sets node.chord / offsetLo / offsetHi from the faces adjacent to the edges of m_keys[first, first + count).
  void setFacingBound(Node& node, uint32_t first, uint32_t count) const;
  /// A node's box, skippable flag, axis and facing bound from its edges m_keys[first, first + count); `sum` gets
  /// the sum of their faces' unit normals.
  void summarise(Node& node, uint32_t first, uint32_t count, Vec3d& sum) const;
  /// node.axis from its faces' normal sum; false (no axis) when the sum nearly vanishes.
  static bool setAxis(Node& node, const Vec3d& sum);
  /// The same from its built children a and b, `sum` being its normal sum.
  static void mergeChildren(Node& node, const Node& a, const Node& b, const Vec3d& sum);
  /// Sets them from the bounds of the node's children a and b (valid, looser).
  static void mergeFacingBound(Node& node, const Node& a, const Node& b);
  /// The leaf slots below lane i of `w`, appended to `slots`.
  void slotsBelow(const WideNode& w, int i, std::vector<uint32_t>& slots) const;
  /// checkBounds' test of one lane's bound `b` against the edges of `slots`.
  bool laneBoundHolds(const NodeBound& b, const std::vector<uint32_t>& slots) const;
  struct NodeCounts;
  /// Builds the node `index` over the edges m_keys[first, first + count) and its subtree (halves of many edges in
  /// parallel), each node placed by the sizes of the subtrees before it (`nodes`). Returns the sum of the unit
  /// normals of the faces of those edges (each face once per edge).
  Vec3d build(uint32_t index, uint32_t first, uint32_t count, const NodeCounts& nodes);
  /// m_leaves and m_faceQuads from the binary leaves (after layOutFaces); returns each binary node's index in
  /// m_leaves (for leaves).
  std::vector<uint32_t> buildLeaves();
  /// The leaf of the binary leaf `node`: its simple edges' faces appended to m_faceQuads.
  Leaf makeLeaf(const Node& node);
  /// Collapses the binary subtree below the inner node `index` into WideNodes; returns the first one's index.
  uint32_t buildWide(uint32_t index, const std::vector<uint32_t>& leafOf);
  void setLane(WideNode& wide, int lane, uint32_t index, const std::vector<uint32_t>& leafOf) const;
  /// The OR of the first / second edge masks of the leaf's faces that face the apex x, each face's facing exactly
  /// FacePlane::faces'.
  /// filter: decide in float where the error bound allows (valid only with gradual underflow).
  void leafFacing(const Leaf& leaf, const Vec3& x, bool filter, uint32_t& first, uint32_t& second) const;

  /// One cone's drawing of this mesh (draw's state): the buffer, the apex, how it counts and what is drawn.
  struct Drawing {
    Drawing(ConeBuffer& buffer, const Vec3& apex, Side side, Counts& counts,
            const std::function<void(uint32_t)>& onEdge, const std::function<void(uint32_t)>& onFallback);
    ConeBuffer& buffer;
    const Vec3 apex;
    const Side side;
    Counts& counts;
    const std::function<void(uint32_t)>& onEdge;
    const std::function<void(uint32_t)>& onFallback;
    /// Edges found but not yet added (drawEdge), their end points already being fetched: on large meshes the
    /// vertex loads miss the caches, so the search goes on while they arrive.
    static constexpr int kPending = 16;
    struct Pending {
      uint32_t a, b, slot;
      int multiplicity;
    };
    Pending pending[kPending];
    int pendingCount = 0;
  };
  /// Adds the pending edges of `d` to its buffer; draw() ends with it.
  void flushEdges(Drawing& d) const;

  /// Exact per-edge work: the edge's count from its faces, and the fallback triangles it owns.
  /// inDepth: the caller proved every adjacent face lies within the depth range (no per-vertex test needed).
  void visitEdge(uint32_t slot, bool inDepth, Drawing& d) const;
  /// visitEdge for every edge of a leaf; within the depth range each face's facing is found once (in float where
  /// `filter`: leafFacing).
  void visitLeaf(const Leaf& leaf, bool inDepth, bool filter, Drawing& d) const;
  /// Adds the edge of `slot` to the buffer and counts it when the buffer takes it (ConeBuffer::addEdge).
  void drawEdge(uint32_t slot, int multiplicity, Drawing& d) const;

  /// Lays the facing data out in leaf order (m_slots, m_slotFaces, m_faces), so that a leaf's edges and their
  /// faces lie together in memory: on large meshes the search is bound by memory latency, not arithmetic.
  void layOutFaces();

  std::unique_ptr<MeshTopology> m_ownTopology;  ///< set when built from a mesh alone
  const Mesh* m_mesh = nullptr;
  const MeshEdges* m_edges = nullptr;
  const std::vector<uint8_t>* m_closedFaces = nullptr;  ///< MeshTopology::closedFaces
  std::vector<Vec3> m_faceNormals;    ///< unit, or zero for degenerate faces (build only)
  std::vector<Bounds3> m_edgeBounds;  ///< per edge: its adjacent faces (build only)
  std::vector<Node> m_nodes;          ///< the binary hierarchy (build only)
  /// An edge as the build sorts it: the centre of its faces' box, and its index.
  struct SortKey {
    Vec3 centre;
    uint32_t edge;
  };
  std::vector<SortKey> m_keys;        ///< in leaf order once built (build only)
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
    uint32_t triangle : 31;
    uint32_t closed : 1;  ///< it lies in a closed part: culled when it faces the apex
  };
  std::vector<Face> m_faces;  ///< in order of first use by the leaf slots
  std::vector<WideNode> m_wide;  ///< the root first
  std::vector<Leaf> m_leaves;
  std::vector<FaceQuad> m_faceQuads;
  Vec3 m_rootLo{0, 0, 0}, m_rootHi{0, 0, 0};  ///< the box of the whole hierarchy
};

}  // namespace ct
