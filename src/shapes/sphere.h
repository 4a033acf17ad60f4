// The sphere: a user geometry of Embree's, one circle in the cone buffers (paper §3.1, §4).
#pragma once

#include "cone/cone_buffer.h"
#include "cone/cone_hit.h"
#include "cone/surface_buffer.h"
#include "shapes/shape.h"

namespace ct {

class SphereShape final : public Shape {
 public:
  explicit SphereShape(const Sphere& sphere) : m_sphere(sphere) {}

  Bounds3 bounds() const override;
  unsigned attachEmbree(RTCDeviceTy* device, RTCSceneTy* scene) const override;
  void pointHit(const Vec3& p, uint32_t prim, SurfaceHit& hit) const override;
  uint32_t material() const override { return m_sphere.material; }
  void appendConePrimitives(uint32_t object, std::vector<ConePrimitive>& out) const override;
  std::optional<bool> drawShadow(uint32_t prim, const Cone& cone, ConeBuffer& buffer) const override;
  bool drawSurface(uint32_t prim, const Cone& cone, SurfaceBuffer& buffer, const SurfaceItem& item,
                   int ownSide) const override;
  std::string describe(uint32_t prim) const override;
  bool seesItself(const Vec3& viewer) const override;
  Cone fitStartDisc(const Cone& cone, const Vec3& regionNormal) const override;

  /// The fast paths of ConePrimitive::Kind::Sphere (centre p.v0, radius p.v1.x), inlined by the primitive
  /// dispatch. §3.1 the exact cone-sphere test first: spheres whose box merely touched the cone cost no buffer pass.
  static std::optional<bool> drawPrimitiveShadow(const ConePrimitive& p, const Cone& cone, ConeBuffer& buffer) {
    if (!coneIntersectsSphere(cone, p.v0, p.v1.x)) return std::nullopt;
    return buffer.drawSphere(p.v0, p.v1.x);
  }
  static bool drawPrimitiveSurface(const ConePrimitive& p, const Cone& cone, SurfaceBuffer& buffer,
                                   const SurfaceItem& item) {
    if (!coneIntersectsSphere(cone, p.v0, p.v1.x)) return false;
    buffer.drawSphere(p.v0, p.v1.x, item);
    return true;
  }

 private:
  ConePrimitive primitive() const;
  const Sphere& m_sphere;
};

}  // namespace ct
