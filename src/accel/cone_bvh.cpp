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
  const BuildItem* child[2] = {nullptr, nullptr};
  RTCBounds box[2] = {};
};

struct BuildLeaf {
  BuildItem header{true};
  uint32_t count = 0;
  uint32_t ids[RTC_BUILD_MAX_PRIMITIVES_PER_LEAF];  // the first `count` are used
};

void* createNode(RTCThreadLocalAllocator alloc, unsigned int childCount, void*) {
  assert(childCount == 2);
  void* mem = rtcThreadLocalAlloc(alloc, sizeof(BuildNode), alignof(BuildNode));
  return ::new (mem) BuildNode();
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

Vec3 toVec(float x, float y, float z) { return {x, y, z}; }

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
    if (bvh.m_depth + 1 > ConeBvh::kStackSize) throw std::runtime_error("ConeBvh: tree deeper than the stack");
    const auto* node = reinterpret_cast<const BuildNode*>(item);
    const auto index = static_cast<uint32_t>(bvh.m_nodes.size());
    bvh.m_nodes.emplace_back();
    for (int c = 0; c < 2; ++c) {
      const RTCBounds& b = node->box[c];
      const uint32_t ref = flatten(node->child[c], depth + 1);
      ConeBvh::Node& out = bvh.m_nodes[index];  // re-fetched: the vector may have grown
      out.lo[c] = toVec(b.lower_x, b.lower_y, b.lower_z);
      out.hi[c] = toVec(b.upper_x, b.upper_y, b.upper_z);
      out.child[c] = ref;
    }
    return index;
  }
};

ConeBvh::ConeBvh(const Scene& scene, const ConeBvhOptions& options)
    : m_planes(scene.planes), m_cullPrimitives(options.cullPrimitives) {
  if (options.maxLeafSize < 1 || options.maxLeafSize > RTC_BUILD_MAX_PRIMITIVES_PER_LEAF)
    throw std::invalid_argument("ConeBvh: maxLeafSize must be in [1, 32]");

  // Gather the primitives in scene order.
  std::vector<ConePrimitive> source;
  source.reserve(scene.triangleCount() + scene.spheres.size());
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    const Mesh& mesh = scene.meshes[m];
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
      const auto& tri = mesh.triangles[t];
      ConePrimitive p;
      p.kind = ConePrimitive::Kind::Triangle;
      p.geomIndex = static_cast<uint32_t>(m);
      p.primIndex = static_cast<uint32_t>(t);
      p.v0 = mesh.positions.at(tri[0]);
      p.v1 = mesh.positions.at(tri[1]);
      p.v2 = mesh.positions.at(tri[2]);
      source.push_back(p);
    }
  }
  for (size_t s = 0; s < scene.spheres.size(); ++s) {
    ConePrimitive p;
    p.kind = ConePrimitive::Kind::Sphere;
    p.geomIndex = static_cast<uint32_t>(s);
    p.v0 = scene.spheres[s].center;
    p.v1 = {std::fabs(scene.spheres[s].radius), 0, 0};
    source.push_back(p);
  }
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
  args.maxBranchingFactor = 2;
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
