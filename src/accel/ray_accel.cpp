#include "accel/ray_accel.h"

#include <embree3/rtcore.h>
#include <fmt/core.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "materials/material.h"

namespace ct {

namespace {

struct SphereGeom {
  const std::vector<Sphere>* spheres;
};

void sphereBounds(const RTCBoundsFunctionArguments* args) {
  const auto* g = static_cast<const SphereGeom*>(args->geometryUserPtr);
  const Sphere& s = (*g->spheres)[args->primID];
  RTCBounds* b = args->bounds_o;
  b->lower_x = s.center.x - s.radius;
  b->lower_y = s.center.y - s.radius;
  b->lower_z = s.center.z - s.radius;
  b->upper_x = s.center.x + s.radius;
  b->upper_y = s.center.y + s.radius;
  b->upper_z = s.center.z + s.radius;
}

void sphereIntersect(const RTCIntersectFunctionNArguments* args) {
  const auto* g = static_cast<const SphereGeom*>(args->geometryUserPtr);
  const Sphere& s = (*g->spheres)[args->primID];
  RTCRayN* rays = RTCRayHitN_RayN(args->rayhit, args->N);
  RTCHitN* hits = RTCRayHitN_HitN(args->rayhit, args->N);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const Vec3 o{RTCRayN_org_x(rays, args->N, i), RTCRayN_org_y(rays, args->N, i),
                 RTCRayN_org_z(rays, args->N, i)};
    const Vec3 d{RTCRayN_dir_x(rays, args->N, i), RTCRayN_dir_y(rays, args->N, i),
                 RTCRayN_dir_z(rays, args->N, i)};
    const double t = intersectSphere(o, d, s.center, s.radius, RTCRayN_tnear(rays, args->N, i),
                                     RTCRayN_tfar(rays, args->N, i));
    if (t < 0) continue;
    RTCRayN_tfar(rays, args->N, i) = static_cast<float>(t);
    const Vec3 ng = (o + d * static_cast<float>(t)) - s.center;
    RTCHitN_Ng_x(hits, args->N, i) = ng.x;
    RTCHitN_Ng_y(hits, args->N, i) = ng.y;
    RTCHitN_Ng_z(hits, args->N, i) = ng.z;
    RTCHitN_u(hits, args->N, i) = 0;
    RTCHitN_v(hits, args->N, i) = 0;
    RTCHitN_primID(hits, args->N, i) = args->primID;
    RTCHitN_geomID(hits, args->N, i) = args->geomID;
    RTCHitN_instID(hits, args->N, i, 0) = args->context->instID[0];
  }
}

void sphereOccluded(const RTCOccludedFunctionNArguments* args) {
  const auto* g = static_cast<const SphereGeom*>(args->geometryUserPtr);
  const Sphere& s = (*g->spheres)[args->primID];
  RTCRayN* rays = args->ray;
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const Vec3 o{RTCRayN_org_x(rays, args->N, i), RTCRayN_org_y(rays, args->N, i),
                 RTCRayN_org_z(rays, args->N, i)};
    const Vec3 d{RTCRayN_dir_x(rays, args->N, i), RTCRayN_dir_y(rays, args->N, i),
                 RTCRayN_dir_z(rays, args->N, i)};
    if (intersectSphere(o, d, s.center, s.radius, RTCRayN_tnear(rays, args->N, i),
                        RTCRayN_tfar(rays, args->N, i)) >= 0)
      RTCRayN_tfar(rays, args->N, i) = -INFINITY;
  }
}

void embreeError(void*, RTCError code, const char* str) {
  // Embree reports problems through this callback; they are printed here, and the constructor turns a failed
  // build into an exception through rtcGetDeviceError.
  fmt::print(stderr, "conetrace: embree error {}: {}\n", static_cast<int>(code), str ? str : "");
}

}  // namespace

struct RayAccel::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  SphereGeom sphereGeom;
  std::vector<uint32_t> meshOfGeomId;  ///< Embree geometry id -> mesh index (or ~0u for the sphere geometry)
  unsigned sphereGeomId = RTC_INVALID_GEOMETRY_ID;
  OcclusionBatching autoBatching = OcclusionBatching::Packets;
  /// Releases what was made, also when the constructor throws half way.
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

RayAccel::RayAccel(const Scene& scene)
    : m_scene(scene), m_lights(makeLights(scene)), m_materials(makeMaterials(scene)), m_impl(std::make_unique<Impl>()) {
  Impl& im = *m_impl;
  im.device = rtcNewDevice(nullptr);
  if (!im.device) throw std::runtime_error("cannot create the Embree device");
  rtcSetDeviceErrorFunction(im.device, embreeError, nullptr);
  im.scene = rtcNewScene(im.device);
  rtcSetSceneFlags(im.scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(im.scene, RTC_BUILD_QUALITY_HIGH);

  for (uint32_t m = 0; m < scene.meshes.size(); ++m) {
    const Mesh& mesh = scene.meshes[m];
    if (mesh.triangles.empty()) continue;
    RTCGeometry g = rtcNewGeometry(im.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), mesh.positions.size()));
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
      v[3 * i + 0] = mesh.positions[i].x;
      v[3 * i + 1] = mesh.positions[i].y;
      v[3 * i + 2] = mesh.positions[i].z;
    }
    auto* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(uint32_t), mesh.triangles.size()));
    for (size_t i = 0; i < mesh.triangles.size(); ++i)
      for (int k = 0; k < 3; ++k) idx[3 * i + k] = mesh.triangles[i][k];
    rtcCommitGeometry(g);
    const unsigned id = rtcAttachGeometry(im.scene, g);
    rtcReleaseGeometry(g);
    if (im.meshOfGeomId.size() <= id) im.meshOfGeomId.resize(id + 1, ~0u);
    im.meshOfGeomId[id] = m;
  }
  if (!scene.spheres.empty()) {
    im.sphereGeom.spheres = &scene.spheres;
    RTCGeometry g = rtcNewGeometry(im.device, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(g, static_cast<unsigned>(scene.spheres.size()));
    rtcSetGeometryUserData(g, &im.sphereGeom);
    rtcSetGeometryBoundsFunction(g, sphereBounds, nullptr);
    rtcSetGeometryIntersectFunction(g, sphereIntersect);
    rtcSetGeometryOccludedFunction(g, sphereOccluded);
    rtcCommitGeometry(g);
    im.sphereGeomId = rtcAttachGeometry(im.scene, g);
    rtcReleaseGeometry(g);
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
    hit.t = rh.ray.tfar;
    if (rh.hit.geomID == im.sphereGeomId) {
      const Sphere& s = m_scene.spheres[rh.hit.primID];
      hit.kind = SurfaceHit::Kind::Sphere;
      hit.geom = rh.hit.primID;
      hit.prim = 0;
      const Vec3 n = normalize(ray.origin + ray.dir * hit.t - s.center);
      hit.p = s.center + n * s.radius;  // on the surface, not wherever rounding put o + t d
      hit.ng = hit.ns = n;
      hit.material = s.material;
    } else {
      const uint32_t m = im.meshOfGeomId[rh.hit.geomID];
      const Mesh& mesh = m_scene.meshes[m];
      const auto& tri = mesh.triangles[rh.hit.primID];
      const Vec3& a = mesh.positions[tri[0]];
      const Vec3& b = mesh.positions[tri[1]];
      const Vec3& c = mesh.positions[tri[2]];
      const float u = rh.hit.u, v = rh.hit.v;
      hit.kind = SurfaceHit::Kind::Triangle;
      hit.geom = m;
      hit.prim = rh.hit.primID;
      hit.p = a + (b - a) * u + (c - a) * v;
      hit.ng = normalize(cross(b - a, c - a));
      hit.ns = mesh.shadingNormal(rh.hit.primID, u, v, hit.ng);
      hit.material = mesh.material;
    }
  }
  // Planes and lights beside Embree: a nearer analytic hit replaces the current one.
  const auto acceptNearer = [&](double t, SurfaceHit::Kind kind, uint32_t geom) {
    if (t < 0 || (found && t >= tBest)) return false;
    found = true;
    tBest = t;
    hit.kind = kind;
    hit.geom = geom;
    hit.prim = 0;
    hit.t = static_cast<float>(t);
    hit.p = ray.origin + ray.dir * hit.t;
    return true;
  };
  for (uint32_t i = 0; i < m_scene.planes.size(); ++i) {
    const Plane& pl = m_scene.planes[i];
    if (!acceptNearer(intersectPlane(ray.origin, ray.dir, pl.point, pl.normal, ray.tMin, tBest),
                      SurfaceHit::Kind::Plane, i))
      continue;
    // Project onto the plane so the point is exactly as far from it as rounding allows.
    hit.p = hit.p - pl.normal * dot(hit.p - pl.point, pl.normal);
    hit.ng = hit.ns = pl.normal;
    hit.material = pl.material;
  }
  for (uint32_t i = 0; i < m_lights.size(); ++i) {
    Ray bounded = ray;
    bounded.tMax = float(tBest);
    if (!acceptNearer(m_lights[i]->intersect(bounded), SurfaceHit::Kind::Light, i)) continue;
    hit.ng = hit.ns = -ray.dir;  // an emitter faces the ray that sees it
    hit.material = 0;
  }
  return found;
}

namespace {

/// True when one of the infinite planes blocks the ray (same test as intersectPlane, t in (tMin, tMax]).
inline bool planesBlock(const std::vector<Plane>& planes, const Ray& ray) {
  for (const Plane& pl : planes)
    if (intersectPlane(ray.origin, ray.dir, pl.point, pl.normal, ray.tMin, ray.tMax) >= 0) return true;
  return false;
}

inline void initOcclusionContext(RTCIntersectContext& ctx, bool coherent) {
  rtcInitIntersectContext(&ctx);
  if (coherent) ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
}

/// One Embree packet of K <= 16 lanes (RTCRay4/8/16): lanes whose ray a plane already blocks stay inactive.
template <int K, typename RayK, void (*Trace)(const int*, RTCScene, RTCIntersectContext*, RayK*)>
void occludedPacket(RTCScene scene, RTCIntersectContext* ctx, const std::vector<Plane>& planes, const Ray* rays,
                    int n, bool* out) {
  RayK r;
  alignas(64) int valid[K];
  int active = 0;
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
    out[i] = planesBlock(planes, ray);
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
  if (planesBlock(m_scene.planes, ray)) return true;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay r;
  fillRay(r, ray);
  rtcOccluded1(m_impl->scene, &ctx, &r);
  return r.tfar == -INFINITY;
}

void RayAccel::occludedN(const Ray* rays, int n, bool* out, OcclusionBatching how) const {
  const std::vector<Plane>& planes = m_scene.planes;
  RTCScene scene = m_impl->scene;
  if (how == OcclusionBatching::Auto) how = m_impl->autoBatching;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  if (how == OcclusionBatching::Packets) {
    // Packets of 16 (AVX-512 width; 8 and 4 measured slower) with Embree's coherent hybrid traversal.
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    for (int i = 0; i < n; i += 16)
      occludedPacket<16, RTCRay16, rtcOccluded16>(scene, &ctx, planes, rays + i, n - i, out + i);
    return;
  }
  // Stream: the rays no plane blocks go to rtcOccluded1M in chunks of 64 (incoherent flag: Embree's stream
  // traversal, which measured faster than the coherent packetising of the stream on dense meshes).
  constexpr int kChunk = 64;
  RTCRay buf[kChunk];
  int idx[kChunk];
  for (int i0 = 0; i0 < n; i0 += kChunk) {
    int m = 0;
    for (int i = i0; i < n && i < i0 + kChunk; ++i) {
      out[i] = planesBlock(planes, rays[i]);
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
