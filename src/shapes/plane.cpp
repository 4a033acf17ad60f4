// The infinite plane: traced beside Embree and drawn beside the cone BVH, a half-plane in a cone's-eye view
// (paper §3.3).
#include <fmt/core.h>

#include "accel/ray_accel.h"
#include "cone/cone_buffer.h"
#include "cone/cone_hit.h"
#include "cone/surface_buffer.h"
#include "shapes/shape.h"

namespace ct {
namespace {

class PlaneShape final : public Shape {
 public:
  explicit PlaneShape(const Plane& plane) : m_plane(plane) {}

  Bounds3 bounds() const override { return {{-INFINITY, -INFINITY, -INFINITY}, {INFINITY, INFINITY, INFINITY}}; }
  bool unbounded() const override { return true; }
  unsigned attachEmbree(RTCDeviceTy*, RTCSceneTy*) const override { return kNoEmbreeGeometry; }
  double intersect(const Vec3& origin, const Vec3& dir, double tMin, double tMax) const override {
    return intersectPlane(origin, dir, m_plane.point, m_plane.normal, tMin, tMax);
  }
  void occludeN(const Ray* rays, int n, bool* blocked) const override {
    for (int i = 0; i < n; ++i)
      blocked[i] = blocked[i] || intersectPlane(rays[i].origin, rays[i].dir, m_plane.point, m_plane.normal,
                                                rays[i].tMin, rays[i].tMax) >= 0;
  }
  void pointHit(const Vec3& p, uint32_t /*prim*/, SurfaceHit& hit) const override {
    // Projected onto the plane so the point is exactly as far from it as rounding allows.
    hit.prim = 0;
    hit.p = p - m_plane.normal * dot(p - m_plane.point, m_plane.normal);
    hit.ng = hit.ns = m_plane.normal;
    hit.material = m_plane.material;
  }
  uint32_t material() const override { return m_plane.material; }
  void appendConePrimitives(uint32_t, std::vector<ConePrimitive>&) const override {}
  std::optional<bool> drawShadow(uint32_t /*prim*/, const Cone& cone, ConeBuffer& buffer) const override {
    // §3.3 first: a plane that misses the cone solid (the receiving floor under a light above it) costs ~10 ns
    // instead of a strip scan.
    if (!coneIntersectsPlane(cone, m_plane.point, m_plane.normal)) return std::nullopt;
    return buffer.drawPlane(m_plane.point, m_plane.normal);
  }
  bool drawSurface(uint32_t /*prim*/, const Cone& /*cone*/, SurfaceBuffer& buffer, const SurfaceItem& item,
                   int /*ownSide*/) const override {
    buffer.drawPlane(m_plane.point, m_plane.normal, item);
    return true;
  }
  std::string describe(uint32_t /*prim*/) const override { return fmt::format("objects[{}] plane", m_plane.objectIndex); }
  /// A plane never sees itself: its own secondary cones leave it out.
  bool seesItself(const Vec3& /*viewer*/) const override { return false; }

 private:
  const Plane& m_plane;
};

}  // namespace

std::unique_ptr<Shape> makePlaneShape(const Plane& plane) { return std::make_unique<PlaneShape>(plane); }

}  // namespace ct
