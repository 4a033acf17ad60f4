// "quad": a rectangle origin + s edge1 + t edge2 (s, t in [0, 1], edges perpendicular) of uniform radiance L_e,
// emitting on the side cross(edge1, edge2) points to. Rays sample its spherical rectangle uniformly (Urena et al.
// 2013); the cone mode bounds it with a cone, masks its true outline and takes the unoccluded term from Lambert's
// edge formula clipped by the horizon.
#include <algorithm>

#include "cone/cone_buffer.h"
#include "cone/cone_hit.h"
#include "cone/surface_buffer.h"
#include "lights/light.h"
#include "render/camera.h"
#include "lights/planar_lobe.h"
#include "lights/polygon_cosine.h"
#include "lights/spherical_rectangle.h"

namespace ct {
namespace {

Vec3d toD(const Vec3& v) { return {v.x, v.y, v.z}; }
Vec3 toF(const Vec3d& v) { return {float(v.x), float(v.y), float(v.z)}; }

class QuadLight final : public LightSource {
 public:
  explicit QuadLight(const Light& l)
      : m_origin(toD(l.position)), m_e1(toD(l.edge1)), m_e2(toD(l.edge2)), m_normal(normalize(cross(m_e1, m_e2))),
        m_radiance(l.power) {
    m_corners[0] = m_origin;
    m_corners[1] = m_origin + m_e1;
    m_corners[2] = m_origin + m_e1 + m_e2;
    m_corners[3] = m_origin + m_e2;
    m_centre = toF(m_origin + (m_e1 + m_e2) * 0.5);
    // Half the longer diagonal, widened for the float centre and radius.
    m_reach = float(0.5 * std::max(length(m_e1 + m_e2), length(m_e1 - m_e2))) * 1.001f;
  }
  Color radiance() const override { return m_radiance; }
  std::optional<Cone> boundingCone(const Vec3& p) const override {
    if (!facing(p)) return std::nullopt;
    return cornerCone(toD(p), m_corners, 4);
  }
  double unoccludedCosine(const Vec3& p, const Vec3& n) const override {
    if (!facing(p)) return 0;
    Vec3d v[4];
    for (int i = 0; i < 4; ++i) v[i] = m_corners[i] - toD(p);
    return polygonCosineIntegral(v, 4, toD(n));
  }
  std::optional<LightSample> sample(const Vec3& p, Vec2 u) const override {
    if (!facing(p)) return std::nullopt;
    const Vec3d pd = toD(p);
    const SphericalRectangle rect(pd, m_origin, m_e1, m_e2);
    if (!(rect.solidAngle() > 0)) return std::nullopt;
    const Vec3d d = rect.sample(u.x, u.y) - pd;
    const double dist = length(d);
    return LightSample{toF(d * (1 / dist)), float(dist), 1 / rect.solidAngle(), 1.0};
  }
  double pdf(const Vec3& p, const Vec3& w) const override {
    if (!facing(p) || hitDistance(toD(p), toD(w), 0, INFINITY) < 0) return 0;
    const double S = SphericalRectangle(toD(p), m_origin, m_e1, m_e2).solidAngle();
    return S > 0 ? 1 / S : 0;
  }
  std::optional<LightSample> towardsCentre(const Vec3& p) const override {
    if (!facing(p)) return std::nullopt;
    const Vec3d d = m_origin + (m_e1 + m_e2) * 0.5 - toD(p);
    const double dist = length(d);
    return LightSample{toF(d * (1 / dist)), float(dist), 1.0, 1.0};
  }
  double intersect(const Ray& ray) const override {
    return hitDistance(toD(ray.origin), toD(ray.dir), ray.tMin, ray.tMax);
  }
  bool maskOutside(ConeBuffer& buffer) const override { return maskOutsidePolygon(buffer, m_corners, 4); }
  bool hasOutline() const override { return true; }
  void drawEmitter(const Cone& cone, SurfaceBuffer& buffer, const SurfaceItem& item) const override {
    if (!facing(cone.origin)) return;
    forEachDrawnTriangle([&](const Vec3& a, const Vec3& b, const Vec3& c) { buffer.drawTriangle(a, b, c, item); });
  }
  bool mayOcclude(const Cone& cone) const override {
    return facing(cone.origin) && coneIntersectsSphere(cone, m_centre, m_reach);
  }
  void drawOccluder(const Cone& cone, ConeBuffer& buffer) const override {
    if (!mayOcclude(cone)) return;
    forEachDrawnTriangle([&](const Vec3& a, const Vec3& b, const Vec3& c) { buffer.drawTriangle(a, b, c); });
  }
  double lobeMass(const Vec3& p, const Vec3& r, const Vec3& ng, double e) const override {
    if (!facing(p)) return 0;
    const std::optional<Cone> bound = boundingCone(p);
    if (bound && lobeNegligible(r, e, bound->axis, bound->sinHalfAngle())) return 0;
    return planarLobeMass(toD(p), normalize(toD(r)), toD(ng), e, m_origin, m_normal,
                          [&](const Vec3d& x0, const Vec3d& d, double& lo, double& hi) {
                            for (int i = 0; i < 4; ++i) {  // inside every edge (corners counter-clockwise about the normal)
                              const Vec3d inward = cross(m_normal, m_corners[(i + 1) % 4] - m_corners[i]);
                              clipHalfLine(dot(x0 - m_corners[i], inward), dot(d, inward), lo, hi);
                            }
                          },
                          [&](const Vec3d& r0, Vec3d* dirs) {  // the edges, and towards the corners
                            dirs[0] = m_e1;
                            dirs[1] = m_e2;
                            for (int i = 0; i < 4; ++i) dirs[2 + i] = m_corners[i] - r0;
                            return 6;
                          });
  }

 private:
  /// draw(a, b, c) for the two triangles a buffer draws the rectangle as.
  template <class Draw>
  void forEachDrawnTriangle(Draw&& draw) const {
    draw(toF(m_corners[0]), toF(m_corners[1]), toF(m_corners[2]));
    draw(toF(m_corners[0]), toF(m_corners[2]), toF(m_corners[3]));
  }
  /// p is strictly on the emitting side.
  bool facing(const Vec3& p) const { return dot(toD(p) - m_origin, m_normal) > 0; }
  /// The front-side hit of the ray (unit d) with the rectangle within (tMin, tMax], or -1.
  double hitDistance(const Vec3d& o, const Vec3d& d, double tMin, double tMax) const {
    const double t = frontPlaneDistance(o, d, m_origin, m_normal, tMin, tMax);
    if (t < 0) return -1;
    const Vec3d q = o + d * t - m_origin;
    const double s = dot(q, m_e1) / dot(m_e1, m_e1), u = dot(q, m_e2) / dot(m_e2, m_e2);
    return s >= 0 && s <= 1 && u >= 0 && u <= 1 ? t : -1;
  }

  Vec3d m_origin, m_e1, m_e2, m_normal;
  Vec3d m_corners[4];
  Vec3 m_centre;        ///< bounding sphere of the rectangle (mayOcclude)
  float m_reach = 0;
  Color m_radiance;
};

}  // namespace

std::unique_ptr<LightSource> makeQuadLight(const Light& light) { return std::make_unique<QuadLight>(light); }

}  // namespace ct
