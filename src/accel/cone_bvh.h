// The cone BVH: an acceleration structure for cone queries (the paper, §5, paid for every polygon; this does not).
// Built with Embree 3's rtcBuildBVH (binned SAH), flattened into a compact BVH4 array owned by this object, and
// traversed by our own code with a conservative cone-vs-box test, four child boxes per SSE test.
#pragma once

#include <bit>
#include <cassert>
#include <cstdint>
#include <type_traits>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "cone/cone.h"
#include "core/math.h"
#include "scene/scene.h"
#include "shapes/cone_primitive.h"
#include "shapes/shape.h"

namespace ct {

/// A cone prepared for many box tests (per-query constants). Two conservative tests are combined; a box is
/// rejected only when one of them proves that no point of the box lies in the cone segment [tMin, tMax]:
///  1. "Fat slabs": a cone point x = o + t a + q (q perpendicular to a, |q| <= h t) has |q_i| <= h t sqrt(1 - a_i^2)
///     =: e_i t, so x inside the box implies lo_i - e_i t <= o_i + t a_i <= hi_i + e_i t. Each of the six
///     inequalities is linear in t; intersected with [tMin, tMax] and with the box's projection on the axis
///     [dot(c - o, a) -+ dot(|a|, half extent)] they give an interval [t0, t1] that must be non-empty.
///     This is a ray-vs-slab test against the box inflated by the axis-aligned extent of the cone's disc.
///  2. Bounding sphere of the box (centre c, radius R) against the lateral surface: the distance from c to the
///     cone is at least perp cos(alpha) - along sin(alpha) (Cauchy-Schwarz; equal when the nearest point is on
///     the lateral surface), so perp cos(alpha) - along sin(alpha) > R proves separation. perp is taken from
///     |(c - o) x a|^2 (no cancellation for far boxes near the axis) and compared squared.
/// Dropping test 2 raises the visits of 5-degree cones by 11-18% without making queries faster (measured).
class ConeBoxTester {
 public:
  explicit ConeBoxTester(const Cone& cone);

  /// True unless the box [lo, hi] provably holds no point of the cone with t in [tMin, tMax]. On true,
  /// tEnter receives a lower bound on t over the box's part of the cone (for front-to-back ordering).
  bool overlaps(const Vec3& lo, const Vec3& hi, float& tEnter) const {
    // Projection of the box on the axis, clipped to [tMin, tMax].
    const Vec3 c = (lo + hi) * 0.5f - m_origin;
    const Vec3 half = (hi - lo) * 0.5f;
    const float along = dot(c, m_axis);
    const float ext = dot(half, m_absAxis);
    float t0 = std::max(m_tMin, along - ext);
    float t1 = std::min(m_tMax, along + ext);
    // Test 1: fat slabs, one axis at a time. Candidates that are NaN (0 * inf) are ignored by the
    // std::max/std::min argument order (the NaN is always the second argument).
    for (int i = 0; i < 3; ++i) {
      const float bl = (lo[i] - m_origin[i]) * m_invP[i];  // P_i t >= lo_i - o_i
      const float bh = (hi[i] - m_origin[i]) * m_invM[i];  // M_i t <= hi_i - o_i
      if (m_pPos[i]) t0 = std::max(t0, bl); else t1 = std::min(t1, bl);
      if (m_mPos[i]) t1 = std::min(t1, bh); else t0 = std::max(t0, bh);
    }
    if (!(t0 <= t1)) return false;
    // Test 2: the box's bounding sphere against the lateral surface.
    const float r = length(half);
    const float rhs = r + along * m_sin;
    if (rhs < 0) return false;
    const Vec3 x = cross(c, m_axis);
    if (dot(x, x) * m_cos2 > rhs * rhs) return false;
    tEnter = t0;
    return true;
  }

  /// The same test on four boxes in structure-of-arrays form (lo[axis][lane], hi[axis][lane], 16-byte aligned),
  /// with SSE2 where available. Bit k of the result is overlaps(lane k); tEnter[k] is set for every lane.
  /// The operations are those of overlaps() in the same order, so both give identical answers.
  int overlaps4(const float (&lo)[3][4], const float (&hi)[3][4], float (&tEnter)[4]) const;

 private:
  Vec3 m_origin, m_axis, m_absAxis;
  float m_tMin, m_tMax;
  float m_invP[3], m_invM[3];  ///< 1 / (a_i + e_i) and 1 / (a_i - e_i)
  bool m_pPos[3], m_mPos[3];   ///< signs of a_i + e_i and a_i - e_i (>= 0)
  float m_sin, m_cos2;         ///< sin(alpha), cos^2(alpha) of the half-angle alpha
};

/// Conservative test: false only if NO point of the box lies inside the cone between tMin and tMax.
/// See ConeBoxTester for the two tests used. An empty box (lo > hi) is rejected.
bool coneOverlapsBox(const Cone& cone, const Bounds3& box);

/// Build options; the defaults are the measured best (bench/cone_bvh_bench.cpp). The SAH (unit traversal and
/// intersection costs) makes small leaves (1.7 primitives on average in a binary build), so maxLeafSize 2, 4 and
/// 8 measure the same. Culling leaf primitives removes 0.3-8% of the visits but costs 8-30% more query time
/// with a trivial visitor; it pays only for visitors costing well over 100 ns a primitive, so it is off.
struct ConeBvhOptions {
  int maxLeafSize = 4;          ///< in [1, 32]; Embree's SAH decides below this
  bool cullPrimitives = false;  ///< test each primitive of a multi-primitive leaf by its own box first
};

class ConeBvh {
 public:
  /// Builds over the cone primitives of every bounded shape of `shapes` (Shape::appendConePrimitives; lights are
  /// not shapes: they never occlude). Creates its own Embree device, builds with rtcBuildBVH
  /// (RTC_BUILD_QUALITY_HIGH, which without split callbacks is Embree's binned SAH, so no primitive is duplicated),
  /// flattens the tree into m_nodes / m_prims and releases all Embree objects before returning. Degenerate
  /// triangles are kept. Throws std::runtime_error if Embree fails.
  /// Shapes i with skipShapes[i] set are left out (shadow cones draw those meshes by their silhouette edges). The
  /// parts of a surface of several meshes are culled by the closed parts of their joined surface: skip all of them
  /// or none.
  ConeBvh(const ShapeList& shapes, const ConeBvhOptions& options, const std::vector<bool>& skipShapes = {});
  /// The same over makeShapes(scene), leaving out the meshes m with skipMeshes[m] set (the renderer passes the
  /// ray accelerator's shapes instead, made once).
  explicit ConeBvh(const Scene& scene, const ConeBvhOptions& options = {}, const std::vector<bool>& skipMeshes = {});
  ~ConeBvh();
  ConeBvh(ConeBvh&&) noexcept;
  ConeBvh& operator=(ConeBvh&&) noexcept;

  /// Calls visit(const ConePrimitive&) for every primitive whose box the cone may overlap (conservative: never
  /// misses one that intersects the cone segment [tMin, tMax]); each primitive at most once. visit returns
  /// bool: false stops the traversal (void visitors are allowed and never stop it). Children are visited
  /// nearer-first along the axis. Allocates nothing; thread-safe for concurrent queries.
  template <class Visitor>
  void query(const Cone& cone, Visitor&& visit) const;

  /// Number of primitives (triangles + spheres) in the tree.
  size_t primitiveCount() const { return m_prims.size(); }
  /// Number of inner (two- to four-child) nodes; 0 when the tree is empty or a single leaf.
  size_t nodeCount() const { return m_nodes.size(); }
  /// Number of inner nodes on the longest root-to-leaf path (0 for an empty tree or a lone leaf).
  int depth() const { return m_depth; }
  /// Bounds of all primitives (empty Bounds3 when there are none).
  Bounds3 bounds() const { return m_bounds; }
  /// The primitives in leaf order (for tests and statistics).
  const std::vector<ConePrimitive>& primitives() const { return m_prims; }

  /// Traversal stack size. A pop pushes at most 3 more entries than it removes, so depth d needs 3 d + 1;
  /// the build's depth limit keeps every tree within that (checked when flattening).
  static constexpr int kStackSize = 128;
  static constexpr int kMaxBuildDepth = 40;

 private:
  /// A child reference: bit 31 set = leaf (bits 0-4: count - 1, bits 5-30: first primitive), else a node index.
  static constexpr uint32_t kLeafBit = 0x80000000u;
  static bool isLeaf(uint32_t ref) { return (ref & kLeafBit) != 0; }
  static uint32_t leafFirst(uint32_t ref) { return (ref & ~kLeafBit) >> 5; }
  static uint32_t leafCount(uint32_t ref) { return (ref & 31u) + 1; }

  /// BVH4 node (Embree's BVH4 layout): the four child boxes as structure of arrays, so one SSE test covers all
  /// four; two cache lines. Unused lanes (nodes with 2 or 3 children) have valid bit 0 and a zero box.
  struct alignas(64) Node {
    float lo[3][4];
    float hi[3][4];
    uint32_t child[4];
    uint32_t validMask;
  };
  template <class Visitor>
  bool visitLeaf(uint32_t ref, const ConeBoxTester& tester, Visitor& visit) const;

  friend struct ConeBvhBuilder;
  std::vector<Node> m_nodes;
  std::vector<ConePrimitive> m_prims;
  Bounds3 m_bounds;
  uint32_t m_root = 0;  ///< child reference of the root (node 0 or a lone leaf)
  float m_pad = 0;      ///< padding of every primitive box against rounding: 2^-20 of the largest coordinate
  bool m_cullPrimitives = false;
  int m_depth = 0;
};

// ---------------------------------------------------------------------------------------------------------------

template <class Visitor>
bool ConeBvh::visitLeaf(uint32_t ref, const ConeBoxTester& tester, Visitor& visit) const {
  const ConePrimitive* p = m_prims.data() + leafFirst(ref);
  const uint32_t n = leafCount(ref);
  const Vec3 pad{m_pad, m_pad, m_pad};
  // A one-primitive leaf's box is the box its parent just tested: culling it again would be redundant.
  const bool cull = m_cullPrimitives && n > 1;
  for (uint32_t k = 0; k < n; ++k) {
    if (cull) {
      const Bounds3 b = p[k].bounds();
      float t;
      if (!tester.overlaps(b.lo - pad, b.hi + pad, t)) continue;
    }
    if constexpr (std::is_void_v<std::invoke_result_t<Visitor&, const ConePrimitive&>>) {
      visit(p[k]);
    } else {
      if (!visit(p[k])) return false;
    }
  }
  return true;
}

template <class Visitor>
void ConeBvh::query(const Cone& cone, Visitor&& visit) const {
  if (m_prims.empty()) return;
  const ConeBoxTester tester(cone);
  float tRoot;
  if (!tester.overlaps(m_bounds.lo, m_bounds.hi, tRoot)) return;

  // Depth-first walk; every reference on the stack has passed its box test already.
  uint32_t stack[kStackSize];
  int sp = 0;
  stack[sp++] = m_root;
  while (sp > 0) {
    const uint32_t ref = stack[--sp];
    if (isLeaf(ref)) {
      if (!visitLeaf(ref, tester, visit)) return;
      continue;
    }
    const Node& node = m_nodes[ref];
    alignas(16) float tEnter[4];
    int mask = tester.overlaps4(node.lo, node.hi, tEnter) & static_cast<int>(node.validMask);
    if (mask == 0) continue;
    // Push the hit children farthest first so the nearest (smallest entry t) is popped next: front to back.
    uint32_t refs[4];
    float ts[4];
    int n = 0;
    while (mask) {
      const int k = std::countr_zero(static_cast<unsigned>(mask));
      mask &= mask - 1;
      int j = n++;
      for (; j > 0 && ts[j - 1] < tEnter[k]; --j) {  // insertion sort, descending t
        ts[j] = ts[j - 1];
        refs[j] = refs[j - 1];
      }
      ts[j] = tEnter[k];
      refs[j] = node.child[k];
    }
    assert(sp + n <= kStackSize);
    for (int j = 0; j < n; ++j) stack[sp++] = refs[j];
  }
}

}  // namespace ct
