#include "accel/cone_bvh.h"

#include <embree3/rtcore.h>

#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <type_traits>


namespace ct {

namespace {

/// 1 / x with +inf for a zero of either sign, so that the slab test's constraint 0 * t >= b becomes
/// t >= b * inf: infeasible for b > 0, vacuous for b < 0, and NaN (ignored) for b = 0.
float safeInverse(float x) { return x == 0.0f ? INFINITY : 1.0f / x; }

}  // namespace

ConeBoxTester::ConeBoxTester(const Cone& cone)
    : m_origin(cone.origin), m_axis(cone.axis), m_tMin(std::max(cone.tMin, 0.0f)), m_tMax(cone.tMax) {
  const float h = std::max(cone.spread, 0.0f);
  m_absAxis = {std::fabs(m_axis.x), std::fabs(m_axis.y), std::fabs(m_axis.z)};
  for (int i = 0; i < 3; ++i) {
    // e_i t bounds the i-th component of any vector of length h t perpendicular to the axis.
    const float ai = m_axis[i];
    const float e = h * std::sqrt(std::max(0.0f, 1.0f - ai * ai));
    const float p = ai + e, m = ai - e;
    m_invP[i] = safeInverse(p);
    m_invM[i] = safeInverse(m);
    m_pPos[i] = p >= 0.0f;
    m_mPos[i] = m >= 0.0f;
  }
  // tan(alpha) = h, so sin(alpha) = h / sqrt(1 + h^2) and cos^2(alpha) = 1 / (1 + h^2).
  m_sin = h / std::sqrt(1.0f + h * h);
  m_cos2 = 1.0f / (1.0f + h * h);
}

int ConeBoxTester::overlaps4(const float (&lo)[3][4], const float (&hi)[3][4], float (&tEnter)[4]) const {
#if defined(__SSE2__)
  // overlaps() lane by lane; the comments name the scalar expressions. _mm_max_ps(x, y) is (x > y ? x : y)
  // and so keeps y when x is NaN, like std::max(y, x).
  const __m128 halfC = _mm_set1_ps(0.5f);
  __m128 c[3], h[3], l[3], u[3];
  for (int i = 0; i < 3; ++i) {
    l[i] = _mm_load_ps(lo[i]);
    u[i] = _mm_load_ps(hi[i]);
    const __m128 o = _mm_set1_ps(m_origin[i]);
    c[i] = _mm_sub_ps(_mm_mul_ps(_mm_add_ps(l[i], u[i]), halfC), o);  // (lo + hi) * 0.5 - o
    h[i] = _mm_mul_ps(_mm_sub_ps(u[i], l[i]), halfC);                // (hi - lo) * 0.5
    l[i] = _mm_sub_ps(l[i], o);                                       // lo - o
    u[i] = _mm_sub_ps(u[i], o);                                       // hi - o
  }
  const auto dot3 = [](const __m128* v, float x, float y, float z) {
    return _mm_add_ps(_mm_add_ps(_mm_mul_ps(v[0], _mm_set1_ps(x)), _mm_mul_ps(v[1], _mm_set1_ps(y))),
                      _mm_mul_ps(v[2], _mm_set1_ps(z)));
  };
  const __m128 along = dot3(c, m_axis.x, m_axis.y, m_axis.z);
  const __m128 ext = dot3(h, m_absAxis.x, m_absAxis.y, m_absAxis.z);
  __m128 t0 = _mm_max_ps(_mm_sub_ps(along, ext), _mm_set1_ps(m_tMin));
  __m128 t1 = _mm_min_ps(_mm_add_ps(along, ext), _mm_set1_ps(m_tMax));
  for (int i = 0; i < 3; ++i) {
    const __m128 bl = _mm_mul_ps(l[i], _mm_set1_ps(m_invP[i]));
    const __m128 bh = _mm_mul_ps(u[i], _mm_set1_ps(m_invM[i]));
    if (m_pPos[i]) t0 = _mm_max_ps(bl, t0); else t1 = _mm_min_ps(bl, t1);
    if (m_mPos[i]) t1 = _mm_min_ps(bh, t1); else t0 = _mm_max_ps(bh, t0);
  }
  __m128 keep = _mm_cmple_ps(t0, t1);
  // Bounding sphere against the lateral surface.
  const __m128 hh = _mm_add_ps(_mm_add_ps(_mm_mul_ps(h[0], h[0]), _mm_mul_ps(h[1], h[1])), _mm_mul_ps(h[2], h[2]));
  const __m128 rhs = _mm_add_ps(_mm_sqrt_ps(hh), _mm_mul_ps(along, _mm_set1_ps(m_sin)));
  keep = _mm_and_ps(keep, _mm_cmpnlt_ps(rhs, _mm_setzero_ps()));
  const __m128 ax = _mm_set1_ps(m_axis.x), ay = _mm_set1_ps(m_axis.y), az = _mm_set1_ps(m_axis.z);
  const __m128 x0 = _mm_sub_ps(_mm_mul_ps(c[1], az), _mm_mul_ps(c[2], ay));
  const __m128 x1 = _mm_sub_ps(_mm_mul_ps(c[2], ax), _mm_mul_ps(c[0], az));
  const __m128 x2 = _mm_sub_ps(_mm_mul_ps(c[0], ay), _mm_mul_ps(c[1], ax));
  const __m128 xx = _mm_add_ps(_mm_add_ps(_mm_mul_ps(x0, x0), _mm_mul_ps(x1, x1)), _mm_mul_ps(x2, x2));
  keep = _mm_and_ps(keep, _mm_cmpngt_ps(_mm_mul_ps(xx, _mm_set1_ps(m_cos2)), _mm_mul_ps(rhs, rhs)));
  _mm_store_ps(tEnter, t0);
  return _mm_movemask_ps(keep);
#else
  int mask = 0;
  for (int k = 0; k < 4; ++k) {
    tEnter[k] = 0;
    if (overlaps({lo[0][k], lo[1][k], lo[2][k]}, {hi[0][k], hi[1][k], hi[2][k]}, tEnter[k])) mask |= 1 << k;
  }
  return mask;
#endif
}

bool coneOverlapsBox(const Cone& cone, const Bounds3& box) {
  if (!(box.lo.x <= box.hi.x && box.lo.y <= box.hi.y && box.lo.z <= box.hi.z)) return false;
  float t;
  return ConeBoxTester(cone).overlaps(box.lo, box.hi, t);
}

// ---------------------------------------------------------------------------------------------------------------
// Build: Embree's rtcBuildBVH calls these back (possibly from several TBB threads) to make its tree in memory
// from rtcThreadLocalAlloc; we then copy it into our own flat arrays and release Embree's memory.

namespace {

/// The common first member of BuildNode and BuildLeaf (both standard layout, so a pointer to either is a pointer
/// to its header and back).
struct BuildItem {
  bool isLeaf;
};

struct BuildNode {
  BuildItem header{false};
  unsigned int count = 0;  ///< 2 to 4
  const BuildItem* child[4] = {nullptr, nullptr, nullptr, nullptr};
  RTCBounds box[4] = {};
};

struct BuildLeaf {
  BuildItem header{true};
  uint32_t count = 0;
  uint32_t ids[RTC_BUILD_MAX_PRIMITIVES_PER_LEAF];  // the first `count` are used
};

void* createNode(RTCThreadLocalAllocator alloc, unsigned int childCount, void*) {
  assert(childCount >= 2 && childCount <= 4);
  void* mem = rtcThreadLocalAlloc(alloc, sizeof(BuildNode), alignof(BuildNode));
  auto* node = ::new (mem) BuildNode();
  node->count = childCount;
  return node;
}

void setNodeChildren(void* nodePtr, void** children, unsigned int childCount, void*) {
  auto* node = static_cast<BuildNode*>(nodePtr);
  for (unsigned int i = 0; i < childCount; ++i) node->child[i] = static_cast<const BuildItem*>(children[i]);
  static_assert(std::is_standard_layout_v<BuildNode> && std::is_standard_layout_v<BuildLeaf>);
}

void setNodeBounds(void* nodePtr, const RTCBounds** bounds, unsigned int childCount, void*) {
  auto* node = static_cast<BuildNode*>(nodePtr);
  for (unsigned int i = 0; i < childCount; ++i) node->box[i] = *bounds[i];
}

void* createLeaf(RTCThreadLocalAllocator alloc, const RTCBuildPrimitive* prims, size_t count, void*) {
  assert(count >= 1 && count <= RTC_BUILD_MAX_PRIMITIVES_PER_LEAF);
  // Full-size leaves keep this simple; the build memory is released as soon as the tree is flattened.
  void* mem = rtcThreadLocalAlloc(alloc, sizeof(BuildLeaf), alignof(BuildLeaf));
  auto* leaf = ::new (mem) BuildLeaf();
  leaf->count = static_cast<uint32_t>(count);
  for (size_t i = 0; i < count; ++i) leaf->ids[i] = prims[i].primID;
  return leaf;
}

struct DeviceDeleter {
  void operator()(RTCDeviceTy* d) const { rtcReleaseDevice(d); }
};
struct BvhDeleter {
  void operator()(RTCBVHTy* b) const { rtcReleaseBVH(b); }
};

}  // namespace

/// Copies Embree's pointer tree into the flat arrays, depth first (a node's first child follows it).
struct ConeBvhBuilder {
  ConeBvh& bvh;
  const std::vector<ConePrimitive>& source;

  uint32_t flatten(const BuildItem* item, int depth) {
    if (item->isLeaf) {
      const auto* leaf = reinterpret_cast<const BuildLeaf*>(item);
      const auto first = static_cast<uint32_t>(bvh.m_prims.size());
      for (uint32_t i = 0; i < leaf->count; ++i) bvh.m_prims.push_back(source[leaf->ids[i]]);
      return ConeBvh::kLeafBit | (first << 5) | (leaf->count - 1);
    }
    bvh.m_depth = std::max(bvh.m_depth, depth + 1);
    if (3 * bvh.m_depth + 1 > ConeBvh::kStackSize) throw std::runtime_error("ConeBvh: tree deeper than the stack");
    const auto* node = reinterpret_cast<const BuildNode*>(item);
    const auto index = static_cast<uint32_t>(bvh.m_nodes.size());
    bvh.m_nodes.emplace_back();
    ConeBvh::Node out{};  // zero boxes and references in unused lanes
    for (unsigned int c = 0; c < node->count; ++c) {
      const RTCBounds& b = node->box[c];
      out.lo[0][c] = b.lower_x; out.lo[1][c] = b.lower_y; out.lo[2][c] = b.lower_z;
      out.hi[0][c] = b.upper_x; out.hi[1][c] = b.upper_y; out.hi[2][c] = b.upper_z;
      out.child[c] = flatten(node->child[c], depth + 1);
      out.validMask |= 1u << c;
    }
    bvh.m_nodes[index] = out;  // the vector may have grown meanwhile
    return index;
  }
};

ConeBvh::ConeBvh(const Scene& scene, const ConeBvhOptions& options, const std::vector<bool>& skipMeshes)
    : ConeBvh(makeShapes(scene), options, shapesOfMeshes(scene, skipMeshes)) {}

ConeBvh::ConeBvh(const ShapeList& shapes, const ConeBvhOptions& options, const std::vector<bool>& skipShapes)
    : m_cullPrimitives(options.cullPrimitives) {
  if (options.maxLeafSize < 1 || options.maxLeafSize > RTC_BUILD_MAX_PRIMITIVES_PER_LEAF)
    throw std::invalid_argument("ConeBvh: maxLeafSize must be in [1, 32]");

  // Gather the primitives in shape order.
  std::vector<ConePrimitive> source;
  for (uint32_t i = 0; i < shapes.size(); ++i)
    if (!(i < skipShapes.size() && skipShapes[i])) shapes[i]->appendConePrimitives(i, source);
  if (source.empty()) return;
  if (source.size() >= (size_t{1} << 26)) throw std::runtime_error("ConeBvh: more than 2^26 primitives");

  // Scene bounds and the rounding pad (~8 ulps of the largest coordinate), applied to every primitive box.
  Bounds3 raw;
  for (const ConePrimitive& p : source) raw.extend(p.bounds());
  if (!isFinite(raw.lo) || !isFinite(raw.hi)) throw std::runtime_error("ConeBvh: non-finite primitive coordinates");
  m_pad = std::max(maxAbsComponent(raw.lo), maxAbsComponent(raw.hi)) * 0x1p-20f;
  const Vec3 pad{m_pad, m_pad, m_pad};
  m_bounds.lo = raw.lo - pad;
  m_bounds.hi = raw.hi + pad;

  std::vector<RTCBuildPrimitive> build(source.size());
  for (size_t i = 0; i < source.size(); ++i) {
    const Bounds3 b = source[i].bounds();
    RTCBuildPrimitive& r = build[i];
    r.lower_x = b.lo.x - m_pad; r.lower_y = b.lo.y - m_pad; r.lower_z = b.lo.z - m_pad;
    r.upper_x = b.hi.x + m_pad; r.upper_y = b.hi.y + m_pad; r.upper_z = b.hi.z + m_pad;
    r.geomID = 0;
    r.primID = static_cast<unsigned int>(i);
  }

  std::unique_ptr<RTCDeviceTy, DeviceDeleter> device(rtcNewDevice(nullptr));
  if (!device) throw std::runtime_error("ConeBvh: rtcNewDevice failed");
  std::unique_ptr<RTCBVHTy, BvhDeleter> embreeBvh(rtcNewBVH(device.get()));

  RTCBuildArguments args = rtcDefaultBuildArguments();
  args.byteSize = sizeof(args);
  args.buildQuality = RTC_BUILD_QUALITY_HIGH;  // no splitPrimitive callback: binned SAH, no duplicates
  args.maxBranchingFactor = 4;
  args.maxDepth = kMaxBuildDepth;
  args.sahBlockSize = 1;
  args.minLeafSize = 1;
  args.maxLeafSize = static_cast<unsigned int>(options.maxLeafSize);
  args.traversalCost = 1.0f;
  args.intersectionCost = 1.0f;
  args.bvh = embreeBvh.get();
  args.primitives = build.data();
  args.primitiveCount = build.size();
  args.primitiveArrayCapacity = build.size();
  args.createNode = createNode;
  args.setNodeChildren = setNodeChildren;
  args.setNodeBounds = setNodeBounds;
  args.createLeaf = createLeaf;
  args.splitPrimitive = nullptr;
  args.buildProgress = nullptr;
  args.userPtr = nullptr;
  // Both callbacks return a pointer to a struct whose first member is its BuildItem header.
  const auto* root = static_cast<const BuildItem*>(rtcBuildBVH(&args));
  if (!root || rtcGetDeviceError(device.get()) != RTC_ERROR_NONE)
    throw std::runtime_error("ConeBvh: rtcBuildBVH failed (error " +
                             std::to_string(static_cast<int>(rtcGetDeviceError(device.get()))) + ")");

  m_prims.reserve(source.size());
  m_nodes.reserve(source.size());  // a binary tree over n >= 1 leaves has fewer than n inner nodes
  ConeBvhBuilder builder{*this, source};
  m_root = builder.flatten(root, 0);
  if (m_prims.size() != source.size()) throw std::runtime_error("ConeBvh: Embree dropped or duplicated primitives");
  m_nodes.shrink_to_fit();
}

ConeBvh::~ConeBvh() = default;
ConeBvh::ConeBvh(ConeBvh&&) noexcept = default;
ConeBvh& ConeBvh::operator=(ConeBvh&&) noexcept = default;

}  // namespace ct
