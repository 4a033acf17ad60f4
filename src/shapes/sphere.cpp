#include "shapes/sphere.h"

#include <embree3/rtcore.h>
#include <fmt/core.h>

#include <cmath>

#include "accel/ray_accel.h"

namespace ct {
namespace {

void sphereBounds(const RTCBoundsFunctionArguments* args) {
  const Sphere& s = *static_cast<const Sphere*>(args->geometryUserPtr);
  RTCBounds* b = args->bounds_o;
  b->lower_x = s.center.x - s.radius;
  b->lower_y = s.center.y - s.radius;
  b->lower_z = s.center.z - s.radius;
  b->upper_x = s.center.x + s.radius;
  b->upper_y = s.center.y + s.radius;
  b->upper_z = s.center.z + s.radius;
}

Vec3 rayOrigin(RTCRayN* rays, unsigned n, unsigned i) {
  return {RTCRayN_org_x(rays, n, i), RTCRayN_org_y(rays, n, i), RTCRayN_org_z(rays, n, i)};
}
Vec3 rayDirection(RTCRayN* rays, unsigned n, unsigned i) {
  return {RTCRayN_dir_x(rays, n, i), RTCRayN_dir_y(rays, n, i), RTCRayN_dir_z(rays, n, i)};
}

void sphereIntersect(const RTCIntersectFunctionNArguments* args) {
  const Sphere& s = *static_cast<const Sphere*>(args->geometryUserPtr);
  RTCRayN* rays = RTCRayHitN_RayN(args->rayhit, args->N);
  RTCHitN* hits = RTCRayHitN_HitN(args->rayhit, args->N);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const Vec3 o = rayOrigin(rays, args->N, i), d = rayDirection(rays, args->N, i);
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
  const Sphere& s = *static_cast<const Sphere*>(args->geometryUserPtr);
  RTCRayN* rays = args->ray;
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    if (intersectSphere(rayOrigin(rays, args->N, i), rayDirection(rays, args->N, i), s.center, s.radius,
                        RTCRayN_tnear(rays, args->N, i), RTCRayN_tfar(rays, args->N, i)) >= 0)
      RTCRayN_tfar(rays, args->N, i) = -INFINITY;
  }
}

/// A secondary cone of a sphere seen from inside, its start disc shrunk to lie inside the sphere: the disc is
/// perpendicular to the mean mirror direction, so for grazing reflections it would poke through the wall and its
/// outer rays see what is outside. Disc centre c, d = c - centre (d_a along the axis, d_p across it): the disc's
/// farthest point is at distance sqrt(d_a^2 + (d_p + r0)^2), so r0 <= sqrt(R^2 - d_a^2) - d_p keeps it inside.
Cone discInsideSphere(const Cone& cone, const Sphere& sphere) {
  const Vec3 c = cone.origin + cone.axis * cone.tMin;
  const Vec3 d = c - sphere.center;
  const float da = dot(d, cone.axis);
  const float dp = length(d - cone.axis * da);
  const float room = std::sqrt(std::max(0.0f, sphere.radius * sphere.radius - da * da)) - dp;
  const float r0 = cone.tMin * cone.spread;
  const float fit = std::max(0.999f * room, 0.25f * spawnOffset(c));
  return r0 <= fit ? cone : Cone::fromDisc(c, cone.axis, cone.spread, fit, INFINITY);
}

}  // namespace

Bounds3 SphereShape::bounds() const { return primitive().bounds(); }

unsigned SphereShape::attachEmbree(RTCDeviceTy* device, RTCSceneTy* scene) const {
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
  rtcSetGeometryUserPrimitiveCount(g, 1);
  rtcSetGeometryUserData(g, const_cast<Sphere*>(&m_sphere));
  rtcSetGeometryBoundsFunction(g, sphereBounds, nullptr);
  rtcSetGeometryIntersectFunction(g, sphereIntersect);
  rtcSetGeometryOccludedFunction(g, sphereOccluded);
  rtcCommitGeometry(g);
  const unsigned id = rtcAttachGeometry(scene, g);
  rtcReleaseGeometry(g);
  return id;
}

void SphereShape::pointHit(const Vec3& p, uint32_t /*prim*/, SurfaceHit& hit) const {
  hit.prim = 0;
  hit.ng = hit.ns = normalize(p - m_sphere.center);
  hit.p = m_sphere.center + hit.ng * m_sphere.radius;  // on the surface, not wherever rounding put the point
  hit.material = m_sphere.material;
}

ConePrimitive SphereShape::primitive() const {
  ConePrimitive p;
  p.kind = ConePrimitive::Kind::Sphere;
  p.v0 = m_sphere.center;
  p.v1 = {std::fabs(m_sphere.radius), 0, 0};
  return p;
}

void SphereShape::appendConePrimitives(uint32_t object, std::vector<ConePrimitive>& out) const {
  ConePrimitive p = primitive();
  p.object = object;
  out.push_back(p);
}

std::optional<bool> SphereShape::drawShadow(uint32_t /*prim*/, const Cone& cone, ConeBuffer& buffer) const {
  return drawPrimitiveShadow(primitive(), cone, buffer);
}

bool SphereShape::drawSurface(uint32_t /*prim*/, const Cone& cone, SurfaceBuffer& buffer, const SurfaceItem& item,
                              int /*ownSide*/) const {
  return drawPrimitiveSurface(primitive(), cone, buffer, item);
}

std::string SphereShape::describe(uint32_t /*prim*/) const {
  return fmt::format("objects[{}] sphere", m_sphere.objectIndex);
}

bool SphereShape::seesItself(const Vec3& viewer) const {
  // Seen from inside (the viewer within it) a sphere is concave there and sees itself.
  return lengthSquared(viewer - m_sphere.center) < m_sphere.radius * m_sphere.radius;
}

Cone SphereShape::fitStartDisc(const Cone& cone, const Vec3& /*regionNormal*/) const {
  return discInsideSphere(cone, m_sphere);
}

std::unique_ptr<Shape> makeSphereShape(const Sphere& sphere) { return std::make_unique<SphereShape>(sphere); }

}  // namespace ct
