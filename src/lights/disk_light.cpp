// "disk": a disc (center, unit normal, radius) of uniform radiance L_e emitting on the side its normal points to.
// Rays sample its area uniformly (pdf converted to solid angle); the cone mode bounds it with the cone of its
// circumscribed octagon, masks its exact elliptical outline per row and takes the unoccluded term from the
// boundary form of Lambert's law (Stokes) on the rim, clipped by the horizon.
#include <algorithm>

#include "cone/cone_buffer.h"
#include "cone/cone_hit.h"
#include "cone/surface_buffer.h"
#include "core/sampling.h"
#include "lights/light.h"
#include "render/camera.h"
#include "lights/planar_lobe.h"
#include "lights/polygon_cosine.h"

namespace ct {
namespace {

Vec3d toD(const Vec3& v) { return {v.x, v.y, v.z}; }
Vec3 toF(const Vec3d& v) { return {float(v.x), float(v.y), float(v.z)}; }

/// Panels of the rim quadrature (8 Gauss points each).
constexpr int kRimPanels = 24;
/// Sides of the polygon a reflection buffer draws the disc as (of the disc's area).
constexpr int kDrawSides = 64;

class DiskLight final : public LightSource {
 public:
  explicit DiskLight(const Light& l)
      : m_center(toD(l.position)), m_normal(normalize(toD(l.direction))), m_radius(l.radius), m_radiance(l.power) {
    const Frame f = Frame::fromZ(toF(m_normal));
    m_u = toD(f.s);
    m_w = toD(f.t);
    const double outer = m_radius / std::cos(kPiD / 8);  // the octagon around the disc
    for (int i = 0; i < 8; ++i) m_octagon[i] = rim(2 * kPiD * i / 8, outer);
  }
  Color radiance() const override { return m_radiance; }
  std::optional<Cone> boundingCone(const Vec3& p) const override {
    if (!facing(p)) return std::nullopt;
    return cornerCone(toD(p), m_octagon, 8);
  }
  double unoccludedCosine(const Vec3& p, const Vec3& n) const override {
    return facing(p) ? rimCosineIntegral(toD(p), toD(n)) : 0.0;
  }
  std::optional<LightSample> sample(const Vec3& p, Vec2 u) const override {
    if (!facing(p)) return std::nullopt;
    const Vec2 d = sampleConcentricDisc(u);
    const Vec3d v = m_center + (m_u * d.x + m_w * d.y) * m_radius - toD(p);
    const double dist = length(v), cosL = -dot(v, m_normal) / dist;
    if (!(cosL > 0)) return std::nullopt;
    return LightSample{toF(v * (1 / dist)), float(dist), dist * dist / (kPiD * m_radius * m_radius * cosL), 1.0};
  }
  double pdf(const Vec3& p, const Vec3& w) const override {
    if (!facing(p)) return 0;
    const double t = hitDistance(toD(p), toD(w), 0, INFINITY);
    if (t < 0) return 0;
    return t * t / (kPiD * m_radius * m_radius * -dot(toD(w), m_normal));
  }
  std::optional<LightSample> towardsCentre(const Vec3& p) const override {
    if (!facing(p)) return std::nullopt;
    const Vec3d v = m_center - toD(p);
    const double dist = length(v);
    return LightSample{toF(v * (1 / dist)), float(dist), 1.0, 1.0};
  }
  double intersect(const Ray& ray) const override {
    return hitDistance(toD(ray.origin), toD(ray.dir), ray.tMin, ray.tMax);
  }
  bool maskOutside(ConeBuffer& buffer) const override;
  bool hasOutline() const override { return true; }
  void drawEmitter(const Cone& cone, SurfaceBuffer& buffer, const SurfaceItem& item) const override {
    if (!facing(cone.origin)) return;
    forEachDrawnTriangle([&](const Vec3& a, const Vec3& b, const Vec3& c) { buffer.drawTriangle(a, b, c, item); });
  }
  bool mayOcclude(const Cone& cone) const override {
    // The drawn polygon reaches a little beyond the disc (its area is the disc's).
    return facing(cone.origin) && coneIntersectsSphere(cone, toF(m_center), float(m_radius) * 1.01f);
  }
  void drawOccluder(const Cone& cone, ConeBuffer& buffer) const override {
    if (!mayOcclude(cone)) return;
    forEachDrawnTriangle([&](const Vec3& a, const Vec3& b, const Vec3& c) { buffer.drawTriangle(a, b, c); });
  }
  double lobeMass(const Vec3& p, const Vec3& r, const Vec3& ng, double e) const override {
    const std::optional<Cone> bound = boundingCone(p);
    if (!bound || lobeNegligible(r, e, bound->axis, bound->sinHalfAngle())) return 0;
    return planarLobeMass(toD(p), normalize(toD(r)), toD(ng), e, m_center, m_normal,
                          [&](const Vec3d& x0, const Vec3d& d, double& lo, double& hi) {
                            // |x0 + lambda d - centre|^2 <= R^2
                            const Vec3d q = x0 - m_center;
                            const double a = dot(d, d), b = dot(q, d), c = dot(q, q) - m_radius * m_radius;
                            const double disc = b * b - a * c;
                            if (!(disc > 0) || !(a > 0)) {
                              hi = -INFINITY;
                              return;
                            }
                            const double s = std::sqrt(disc);
                            lo = std::max(lo, (-b - s) / a);
                            hi = std::min(hi, (-b + s) / a);
                          },
                          [&](const Vec3d& r0, Vec3d* dirs) {
                            // The rim's tangent nearest r0, and towards the points of tangency seen from r0.
                            const Vec3d q = r0 - m_center;
                            dirs[0] = cross(m_normal, q);
                            const double d = length(q);
                            if (!(d > m_radius)) return 1;
                            const double c = m_radius / d, s = std::sqrt(1 - c * c);
                            const Vec3d u = q * (1 / d), v = cross(m_normal, u);
                            dirs[1] = m_center + (u * c + v * s) * m_radius - r0;
                            dirs[2] = m_center + (u * c - v * s) * m_radius - r0;
                            return 3;
                          });
  }

 private:
  bool facing(const Vec3& p) const { return dot(toD(p) - m_center, m_normal) > 0; }
  Vec3d rim(double phi, double radius) const {
    return m_center + (m_u * std::cos(phi) + m_w * std::sin(phi)) * radius;
  }
  /// draw(a, b, c) for the fan of triangles a buffer draws the disc as: a polygon of the disc's own area, so the
  /// light's share of the buffer converges to the disc's.
  template <class Draw>
  void forEachDrawnTriangle(Draw&& draw) const {
    const double r = m_radius * std::sqrt(2 * kPiD / (kDrawSides * std::sin(2 * kPiD / kDrawSides)));
    for (int i = 0; i < kDrawSides; ++i)
      draw(toF(m_center), toF(rim(2 * kPiD * i / kDrawSides, r)), toF(rim(2 * kPiD * (i + 1) / kDrawSides, r)));
  }
  double hitDistance(const Vec3d& o, const Vec3d& d, double tMin, double tMax) const {
    const double t = frontPlaneDistance(o, d, m_center, m_normal, tMin, tMax);
    if (t < 0) return -1;
    const Vec3d q = o + d * t - m_center;
    return dot(q, q) <= m_radius * m_radius ? t : -1;
  }
  double rimCosineIntegral(const Vec3d& p, const Vec3d& n) const;

  Vec3d m_center, m_normal, m_u, m_w;
  double m_radius;
  Color m_radiance;
  Vec3d m_octagon[8];
};

// Stokes' form of Lambert's law: the integral of n.w over the directions of a region is 1/2 |the contour integral
// of n.(v x dv) / |v|^2| around its boundary. The rim part of the boundary above the horizon is integrated by
// Gauss-Legendre panels; where the horizon cuts the disc the chord between the cut points (in the horizon plane)
// closes the contour as a polygon edge does.
double DiskLight::rimCosineIntegral(const Vec3d& p, const Vec3d& n) const {
  const Vec3d c = m_center - p;
  // n.v(phi) = A + B cos(phi) + C sin(phi) on the rim.
  const double A = dot(n, c), B = m_radius * dot(n, m_u), C = m_radius * dot(n, m_w);
  const double rho = std::hypot(B, C);
  if (A + rho <= 0) return 0;  // wholly below the horizon
  double phi0 = 0, phi1 = 2 * kPiD;
  const bool cut = A - rho < 0;
  if (cut) {
    const double mid = std::atan2(C, B), half = std::acos(std::clamp(-A / rho, -1.0, 1.0));
    phi0 = mid - half;
    phi1 = mid + half;
  }
  auto v = [&](double phi) { return c + (m_u * std::cos(phi) + m_w * std::sin(phi)) * m_radius; };
  const auto edgeTerm = [&](double phi) {
    const Vec3d q = v(phi), dq = (m_u * -std::sin(phi) + m_w * std::cos(phi)) * m_radius;
    return dot(n, cross(q, dq)) / dot(q, q);
  };
  double sum = 0;
  const double h = (phi1 - phi0) / kRimPanels;
  for (int k = 0; k < kRimPanels; ++k) sum += gaussLegendre8(edgeTerm, phi0 + k * h, phi0 + (k + 1) * h);
  if (cut) {
    const Vec3d a = v(phi1), b = v(phi0);
    const Vec3d ab = cross(a, b);
    const double s = length(ab);
    if (s > 0) sum += std::atan2(s, dot(a, b)) * dot(ab, n) / s;
  }
  return 0.5 * std::fabs(sum);
}

// The outline is the conic where the ray t w (w = (2hX, 2hY, 1), cone-local) meets the disc's plane on its rim:
// |k w - (w.n) c|^2 = R^2 (w.n)^2 with k = c.n, a quadratic A X^2 + B X + C in each row (an ellipse: the disc lies
// inside the cone).
bool DiskLight::maskOutside(ConeBuffer& buffer) const {
  const ConeView& view = buffer.view();
  const Vec3d c = view.toLocal(toF(m_center)), nl = view.dirToLocal(toF(m_normal));
  const double k = dot(c, nl), s = 2 * view.spread(), R2 = m_radius * m_radius;
  const Vec3d e{s, 0, 0};
  const double alpha = dot(e, nl);
  const Vec3d P = e * k - c * alpha;
  return buffer.coverOutside([&](double Y, double& xlo, double& xhi) {
    const Vec3d b{0, s * Y, 1};
    const double beta = dot(b, nl);
    const Vec3d Q = b * k - c * beta;
    const double qa = dot(P, P) - R2 * alpha * alpha, qb = 2 * (dot(P, Q) - R2 * alpha * beta),
                 qc = dot(Q, Q) - R2 * beta * beta;
    const double D = qb * qb - 4 * qa * qc;
    if (!(qa > 0) || D < 0) return false;
    const double sq = std::sqrt(D);
    xlo = (-qb - sq) / (2 * qa);
    xhi = (-qb + sq) / (2 * qa);
    return true;
  });
}

}  // namespace

std::unique_ptr<LightSource> makeDiskLight(const Light& light) { return std::make_unique<DiskLight>(light); }

}  // namespace ct
