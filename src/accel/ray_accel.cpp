#include "accel/ray_accel.h"

#include <embree3/rtcore.h>
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "materials/material.h"

namespace ct {

namespace {

void embreeError(void*, RTCError code, const char* str) {
  // Embree reports problems through this callback; they are printed here, and the constructor turns a failed
  // build into an exception through rtcGetDeviceError.
  fmt::print(stderr, "conetrace: embree error {}: {}\n", static_cast<int>(code), str ? str : "");
}

}  // namespace

struct RayAccel::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<uint32_t> shapeOfGeomId;  ///< Embree geometry id -> shape index
  OcclusionBatching autoBatching = OcclusionBatching::Packets;
  /// Releases what was made, also when the constructor throws half way.
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

RayAccel::RayAccel(const Scene& scene)
    : m_scene(scene), m_lights(makeLights(scene)), m_materials(makeMaterials(scene)), m_shapes(makeShapes(scene)),
      m_impl(std::make_unique<Impl>()) {
  Impl& im = *m_impl;
  im.device = rtcNewDevice(nullptr);
  if (!im.device) throw std::runtime_error("cannot create the Embree device");
  rtcSetDeviceErrorFunction(im.device, embreeError, nullptr);
  im.scene = rtcNewScene(im.device);
  rtcSetSceneFlags(im.scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(im.scene, RTC_BUILD_QUALITY_HIGH);

  for (uint32_t i = 0; i < m_shapes.size(); ++i) {
    const Shape& shape = *m_shapes[i];
    if (shape.unbounded()) {
      m_unbounded.push_back(&shape);
      m_unboundedIndex.push_back(i);
      continue;
    }
    const unsigned id = shape.attachEmbree(im.device, im.scene);
    if (id == kNoEmbreeGeometry) continue;  // nothing to trace (a mesh without triangles)
    if (im.shapeOfGeomId.size() <= id) im.shapeOfGeomId.resize(id + 1, ~0u);
    im.shapeOfGeomId[id] = i;
  }
  // occludedN's default, from shadow rays/s with 64 rays per shading point (renders and bench/ray_bench.cpp):
  // packets won by ~25% on the 200-triangle bunny and the sphere scene, the stream tied (renders) or won by
  // ~25% (bench) at 3.7k triangles, and won by ~20% (renders) to ~35% (bench) at 59k.
  im.autoBatching = scene.triangleCount() >= 1024 ? OcclusionBatching::Stream : OcclusionBatching::Packets;
  rtcCommitScene(im.scene);
  if (rtcGetDeviceError(im.device) != RTC_ERROR_NONE)
    throw std::runtime_error("Embree failed to build the scene");
}

RayAccel::~RayAccel() = default;

bool RayAccel::intersect(const Ray& ray, SurfaceHit& hit) const {
  const Impl& im = *m_impl;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  rh.ray.org_x = ray.origin.x;
  rh.ray.org_y = ray.origin.y;
  rh.ray.org_z = ray.origin.z;
  rh.ray.dir_x = ray.dir.x;
  rh.ray.dir_y = ray.dir.y;
  rh.ray.dir_z = ray.dir.z;
  rh.ray.tnear = ray.tMin;
  rh.ray.tfar = ray.tMax;
  rh.ray.time = 0;
  rh.ray.mask = ~0u;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(im.scene, &ctx, &rh);

  bool found = false;
  double tBest = ray.tMax;
  if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
    found = true;
    tBest = rh.ray.tfar;
    const uint32_t i = im.shapeOfGeomId[rh.hit.geomID];
    hit.shape = m_shapes[i].get();
    hit.light = false;
    hit.geom = i;
    hit.t = rh.ray.tfar;
    hit.shape->rayHit(ray, hit.t, rh.hit.primID, {rh.hit.u, rh.hit.v}, hit);
  }
  // Unbounded shapes and lights beside Embree: a nearer analytic hit replaces the current one.
  const auto acceptNearer = [&](double t) {
    if (t < 0 || (found && t >= tBest)) return false;
    found = true;
    tBest = t;
    hit.t = static_cast<float>(t);
    return true;
  };
  for (size_t k = 0; k < m_unbounded.size(); ++k) {
    if (!acceptNearer(m_unbounded[k]->intersect(ray.origin, ray.dir, ray.tMin, tBest))) continue;
    hit.shape = m_unbounded[k];
    hit.light = false;
    hit.geom = m_unboundedIndex[k];
    hit.shape->rayHit(ray, hit.t, 0, {0, 0}, hit);
  }
  for (uint32_t i = 0; i < m_lights.size(); ++i) {
    Ray bounded = ray;
    bounded.tMax = float(tBest);
    if (!acceptNearer(m_lights[i]->intersect(bounded))) continue;
    hit.shape = nullptr;
    hit.light = true;
    hit.geom = i;
    hit.prim = 0;
    hit.p = ray.origin + ray.dir * hit.t;
    hit.ng = hit.ns = -ray.dir;  // an emitter faces the ray that sees it
    hit.material = 0;
  }
  return found;
}

namespace {

/// blocked[i] = whether one of the unbounded shapes blocks rays[i] (t in (tMin, tMax]), i in [0, n): one call per
/// shape and batch.
inline void unboundedBlock(const std::vector<const Shape*>& shapes, const Ray* rays, int n, bool* blocked) {
  std::fill(blocked, blocked + n, false);
  for (const Shape* s : shapes) s->occludeN(rays, n, blocked);
}

inline void initOcclusionContext(RTCIntersectContext& ctx, bool coherent) {
  rtcInitIntersectContext(&ctx);
  if (coherent) ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
}

/// One Embree packet of K <= 16 lanes (RTCRay4/8/16): lanes whose ray an unbounded shape already blocks stay inactive.
template <int K, typename RayK, void (*Trace)(const int*, RTCScene, RTCIntersectContext*, RayK*)>
void occludedPacket(RTCScene scene, RTCIntersectContext* ctx, const std::vector<const Shape*>& unbounded, const Ray* rays,
                    int n, bool* out) {
  RayK r;
  alignas(64) int valid[K];
  int active = 0;
  unboundedBlock(unbounded, rays, std::min(n, K), out);
  for (int i = 0; i < K; ++i) {
    valid[i] = 0;
    const bool inRange = i < n;
    const Ray& ray = rays[inRange ? i : 0];
    r.org_x[i] = ray.origin.x;
    r.org_y[i] = ray.origin.y;
    r.org_z[i] = ray.origin.z;
    r.dir_x[i] = ray.dir.x;
    r.dir_y[i] = ray.dir.y;
    r.dir_z[i] = ray.dir.z;
    r.tnear[i] = ray.tMin;
    r.tfar[i] = ray.tMax;
    r.time[i] = 0;
    r.mask[i] = ~0u;
    r.id[i] = static_cast<unsigned>(i);
    r.flags[i] = 0;
    if (!inRange) continue;
    if (!out[i]) {
      valid[i] = -1;
      ++active;
    }
  }
  if (active == 0) return;
  Trace(valid, scene, ctx, &r);
  for (int i = 0; i < n && i < K; ++i)
    if (valid[i]) out[i] = r.tfar[i] == -INFINITY;
}

void fillRay(RTCRay& r, const Ray& ray) {
  r.org_x = ray.origin.x;
  r.org_y = ray.origin.y;
  r.org_z = ray.origin.z;
  r.dir_x = ray.dir.x;
  r.dir_y = ray.dir.y;
  r.dir_z = ray.dir.z;
  r.tnear = ray.tMin;
  r.tfar = ray.tMax;
  r.time = 0;
  r.mask = ~0u;
  r.id = 0;
  r.flags = 0;
}

}  // namespace

bool RayAccel::occluded(const Ray& ray) const {
  bool blocked;
  unboundedBlock(m_unbounded, &ray, 1, &blocked);
  if (blocked) return true;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay r;
  fillRay(r, ray);
  rtcOccluded1(m_impl->scene, &ctx, &r);
  return r.tfar == -INFINITY;
}

void RayAccel::occludedN(const Ray* rays, int n, bool* out, OcclusionBatching how) const {
  RTCScene scene = m_impl->scene;
  if (how == OcclusionBatching::Auto) how = m_impl->autoBatching;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  if (how == OcclusionBatching::Packets) {
    // Packets of 16 (AVX-512 width; 8 and 4 measured slower) with Embree's coherent hybrid traversal.
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    for (int i = 0; i < n; i += 16)
      occludedPacket<16, RTCRay16, rtcOccluded16>(scene, &ctx, m_unbounded, rays + i, n - i, out + i);
    return;
  }
  // Stream: the rays no unbounded shape blocks go to rtcOccluded1M in chunks of 64 (incoherent flag: Embree's stream
  // traversal, which measured faster than the coherent packetising of the stream on dense meshes).
  constexpr int kChunk = 64;
  RTCRay buf[kChunk];
  int idx[kChunk];
  for (int i0 = 0; i0 < n; i0 += kChunk) {
    int m = 0;
    unboundedBlock(m_unbounded, rays + i0, std::min(n - i0, kChunk), out + i0);
    for (int i = i0; i < n && i < i0 + kChunk; ++i) {
      if (out[i]) continue;
      fillRay(buf[m], rays[i]);
      idx[m++] = i;
    }
    if (m == 0) continue;
    rtcOccluded1M(scene, &ctx, buf, static_cast<unsigned>(m), sizeof(RTCRay));
    for (int k = 0; k < m; ++k) out[idx[k]] = buf[k].tfar == -INFINITY;
  }
}

}  // namespace ct
