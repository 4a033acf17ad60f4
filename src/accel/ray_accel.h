// Rays against the scene: Embree 3 for triangles and spheres, infinite planes and sphere lights beside it.
// The only place that includes Embree's rtcore for rays.
#pragma once

#include <cstdint>
#include <memory>

#include "render/camera.h"
#include "scene/scene.h"

namespace ct {

struct SurfaceHit {
  enum class Kind : uint8_t { Triangle, Sphere, Plane, Light };
  Kind kind = Kind::Triangle;
  uint32_t geom = 0;  ///< mesh, sphere, plane or light index
  uint32_t prim = 0;  ///< triangle index within the mesh
  float t = 0;
  Vec3 p;             ///< hit position (world)
  Vec3 ng;            ///< unit geometric normal, as the surface defines it (not yet facing the ray)
  Vec3 ns;            ///< unit shading normal (interpolated for meshes with vertex normals)
  uint32_t material = 0;
};

/// Distance a secondary ray's origin is pushed off a surface at p, along the geometric normal on the side it
/// leaves from. Scaled to the magnitude of p so that float rounding of the hit point (relative error ~1e-7)
/// is always covered.
inline float spawnOffset(const Vec3& p) { return 2e-5f * (1.0f + maxAbsComponent(p)); }
/// Origin for a ray leaving a surface at p towards the side of `sideNormal` (a unit normal facing that side).
inline Vec3 offsetRayOrigin(const Vec3& p, const Vec3& sideNormal) { return p + sideNormal * spawnOffset(p); }

class RayAccel {
 public:
  explicit RayAccel(const Scene& scene);
  ~RayAccel();
  RayAccel(const RayAccel&) = delete;
  RayAccel& operator=(const RayAccel&) = delete;

  /// Closest hit with t in (ray.tMin, ray.tMax], sphere lights included (as emitters). Thread-safe.
  bool intersect(const Ray& ray, SurfaceHit& hit) const;
  /// True when any surface blocks the ray within (ray.tMin, ray.tMax). Sphere lights never block. Thread-safe.
  bool occluded(const Ray& ray) const;

  const Scene& scene() const { return m_scene; }

 private:
  struct Impl;
  const Scene& m_scene;
  std::unique_ptr<Impl> m_impl;
};

/// Ray-sphere intersection in double precision: the smallest t in (tMin, tMax], or a negative value for none.
/// Handles origins inside the sphere (the exit point) and grazing rays (a tangent ray touches once).
double intersectSphere(const Vec3& origin, const Vec3& dir, const Vec3& center, float radius, double tMin,
                       double tMax);
/// Ray-plane intersection: t in (tMin, tMax] or negative; a ray parallel to the plane misses.
double intersectPlane(const Vec3& origin, const Vec3& dir, const Vec3& point, const Vec3& normal, double tMin,
                      double tMax);

}  // namespace ct
