// Rays against the scene: Embree 3 for the bounded shapes (each attaches its own geometry), the unbounded shapes
// (infinite planes) and the lights beside it. With the shapes' own files, the only place that includes rtcore.
#pragma once

#include <cmath>
#include <cstdint>
#include <utility>
#include <memory>
#include <vector>

#include "lights/light.h"
#include "render/camera.h"
#include "scene/scene.h"
#include "shapes/shape.h"

namespace ct {

class MaterialModel;

/// Distance a secondary ray's origin is pushed off a surface at p, along the geometric normal on the side it
/// leaves from. Scaled to the magnitude of p so that float rounding of the hit point (relative error ~1e-7)
/// is always covered.
inline float spawnOffset(const Vec3& p) { return 2e-5f * (1.0f + maxAbsComponent(p)); }
/// Origin for a ray leaving a surface at p towards the side of `sideNormal` (a unit normal facing that side).
inline Vec3 offsetRayOrigin(const Vec3& p, const Vec3& sideNormal) { return p + sideNormal * spawnOffset(p); }

/// How RayAccel::occludedN hands a batch to Embree.
enum class OcclusionBatching : uint8_t {
  Auto,     ///< Packets below 1024 triangles, Stream above (the faster of the two, as measured on the bunnies)
  Packets,  ///< rtcOccluded16 packets with the coherent flag: best when rays share an origin and few triangles
  Stream,   ///< rtcOccluded1M incoherent stream (Embree's stream traversal): best on dense meshes
};

class RayAccel {
 public:
  explicit RayAccel(const Scene& scene);
  ~RayAccel();
  RayAccel(const RayAccel&) = delete;
  RayAccel& operator=(const RayAccel&) = delete;

  /// Closest hit with t in (ray.tMin, ray.tMax], lights included (as emitters: hit.light, LightSource::intersect).
  /// Thread-safe.
  bool intersect(const Ray& ray, SurfaceHit& hit) const;
  /// True when any surface blocks the ray within (ray.tMin, ray.tMax]. Lights never block. Thread-safe.
  bool occluded(const Ray& ray) const;
  /// Batched occlusion: out[i] = occluded(rays[i]) for i in [0, n), the same answers, any n >= 0. Meant for
  /// the shadow rays of one shading point (one origin, directions in one cap). Thread-safe; allocates nothing.
  void occludedN(const Ray* rays, int n, bool* out, OcclusionBatching how = OcclusionBatching::Auto) const;

  const Scene& scene() const { return m_scene; }
  /// The scene's lights as objects (made from scene().lights when the accelerator is built), in scene order.
  const LightSource& light(uint32_t i) const { return *m_lights[i]; }
  /// The scene's materials as objects (made from scene().materials beside the lights), in scene order.
  const MaterialModel& material(uint32_t i) const { return *m_materials[i]; }
  /// The scene's objects as shapes (makeShapes), made when the accelerator is built: hit.geom indexes them.
  const ShapeList& shapes() const { return m_shapes; }
  const Shape& shape(uint32_t i) const { return *m_shapes[i]; }
  /// Indices of the unbounded shapes (Shape::unbounded: traced and drawn beside the accelerators), ascending.
  const std::vector<uint32_t>& unboundedShapes() const { return m_unboundedIndex; }

 private:
  struct Impl;
  const Scene& m_scene;
  LightList m_lights;
  std::vector<std::unique_ptr<MaterialModel>> m_materials;
  ShapeList m_shapes;
  std::vector<const Shape*> m_unbounded;  ///< the shapes traced beside Embree (planes), in shape order
  std::vector<uint32_t> m_unboundedIndex;  ///< their shape indices
  std::unique_ptr<Impl> m_impl;
};

/// Ray-sphere intersection in double precision: the smallest t in (tMin, tMax], or a negative value for none.
/// Handles origins inside the sphere (the exit point) and grazing rays (a tangent ray touches once).
/// Inline: it sits in the shadow-ray inner loops.
inline double intersectSphere(const Vec3& o, const Vec3& d, const Vec3& c, float radius, double tMin,
                              double tMax) {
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

/// Ray-plane intersection: t in (tMin, tMax] or negative; a ray parallel to the plane misses.
inline double intersectPlane(const Vec3& o, const Vec3& d, const Vec3& p, const Vec3& n, double tMin,
                             double tMax) {
  const double dn = double(d.x) * n.x + double(d.y) * n.y + double(d.z) * n.z;
  if (dn == 0) return -1;
  const double s = (double(p.x) - o.x) * n.x + (double(p.y) - o.y) * n.y + (double(p.z) - o.z) * n.z;
  const double t = s / dn;
  return (t > tMin && t <= tMax) ? t : -1;
}

}  // namespace ct
