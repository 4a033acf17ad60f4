#include "accel/ray_accel.h"

#include <embree3/rtcore.h>
#include <fmt/core.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace ct {

double intersectSphere(const Vec3& o, const Vec3& d, const Vec3& c, float radius, double tMin, double tMax) {
  const double ox = double(o.x) - c.x, oy = double(o.y) - c.y, oz = double(o.z) - c.z;
  const double dx = d.x, dy = d.y, dz = d.z;
  const double a = dx * dx + dy * dy + dz * dz;
  const double b = ox * dx + oy * dy + oz * dz;
  const double cc = ox * ox + oy * oy + oz * oz - double(radius) * radius;
  const double disc = b * b - a * cc;
  if (disc < 0) return -1;
  // Numerically stable roots (no cancellation between -b and sqrt(disc)).
  const double sq = std::sqrt(disc);
  const double q = b > 0 ? -(b + sq) : -(b - sq);
  double t0 = q / a, t1 = (q != 0) ? cc / q : t0;
  if (t0 > t1) std::swap(t0, t1);
  if (t0 > tMin && t0 <= tMax) return t0;
  if (t1 > tMin && t1 <= tMax) return t1;
  return -1;
}

double intersectPlane(const Vec3& o, const Vec3& d, const Vec3& p, const Vec3& n, double tMin, double tMax) {
  const double dn = double(d.x) * n.x + double(d.y) * n.y + double(d.z) * n.z;
  if (dn == 0) return -1;
  const double s = (double(p.x) - o.x) * n.x + (double(p.y) - o.y) * n.y + (double(p.z) - o.z) * n.z;
  const double t = s / dn;
  return (t > tMin && t <= tMax) ? t : -1;
}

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
  // Embree reports problems through this callback; surface them as exceptions at build time.
  fmt::print(stderr, "conetrace: embree error {}: {}\n", static_cast<int>(code), str ? str : "");
}

}  // namespace

struct RayAccel::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  SphereGeom sphereGeom;
  std::vector<uint32_t> meshOfGeomId;  ///< Embree geometry id -> mesh index (or ~0u for the sphere geometry)
  unsigned sphereGeomId = RTC_INVALID_GEOMETRY_ID;
};

RayAccel::RayAccel(const Scene& scene) : m_scene(scene), m_impl(std::make_unique<Impl>()) {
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
  rtcCommitScene(im.scene);
  if (rtcGetDeviceError(im.device) != RTC_ERROR_NONE)
    throw std::runtime_error("Embree failed to build the scene");
}

RayAccel::~RayAccel() {
  if (m_impl->scene) rtcReleaseScene(m_impl->scene);
  if (m_impl->device) rtcReleaseDevice(m_impl->device);
}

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
      if (!mesh.normals.empty()) {
        const Vec3 ns = mesh.normals[tri[0]] * (1 - u - v) + mesh.normals[tri[1]] * u + mesh.normals[tri[2]] * v;
        const float len = length(ns);
        hit.ns = len > 0 ? ns / len : hit.ng;
      } else {
        hit.ns = hit.ng;
      }
      hit.material = mesh.material;
    }
  }
  for (uint32_t i = 0; i < m_scene.planes.size(); ++i) {
    const Plane& pl = m_scene.planes[i];
    const double t = intersectPlane(ray.origin, ray.dir, pl.point, pl.normal, ray.tMin, tBest);
    if (t < 0 || (found && t >= tBest)) continue;
    found = true;
    tBest = t;
    hit.kind = SurfaceHit::Kind::Plane;
    hit.geom = i;
    hit.prim = 0;
    hit.t = static_cast<float>(t);
    hit.p = ray.origin + ray.dir * hit.t;
    // Project onto the plane so the point is exactly as far from it as rounding allows.
    hit.p = hit.p - pl.normal * dot(hit.p - pl.point, pl.normal);
    hit.ng = hit.ns = pl.normal;
    hit.material = pl.material;
  }
  for (uint32_t i = 0; i < m_scene.lights.size(); ++i) {
    const Light& l = m_scene.lights[i];
    if (l.type != Light::Type::Sphere) continue;
    const double t = intersectSphere(ray.origin, ray.dir, l.position, l.radius, ray.tMin, tBest);
    if (t < 0 || (found && t >= tBest)) continue;
    found = true;
    tBest = t;
    hit.kind = SurfaceHit::Kind::Light;
    hit.geom = i;
    hit.prim = 0;
    hit.t = static_cast<float>(t);
    hit.p = ray.origin + ray.dir * hit.t;
    hit.ng = hit.ns = normalize(hit.p - l.position);
    hit.material = 0;
  }
  return found;
}

bool RayAccel::occluded(const Ray& ray) const {
  for (const Plane& pl : m_scene.planes)
    if (intersectPlane(ray.origin, ray.dir, pl.point, pl.normal, ray.tMin, ray.tMax) >= 0) return true;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay r;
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
  rtcOccluded1(m_impl->scene, &ctx, &r);
  return r.tfar == -INFINITY;
}

}  // namespace ct
