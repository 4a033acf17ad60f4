#include "cone/cone_hit.h"

#include "cone/clip.h"
#include "cone/cone_view.h"

namespace ct {
namespace {

Vec3d toD(const Vec3& v) { return {v.x, v.y, v.z}; }
Vec3d sub(const Vec3d& a, const Vec3d& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }

/// Squared distance from point (px, py) to the segment (ax, ay)-(bx, by) in a plane.
double segmentDistance2(double px, double py, double ax, double ay, double bx, double by) {
  const double ex = bx - ax, ey = by - ay;
  const double len2 = ex * ex + ey * ey;
  double t = len2 > 0 ? ((px - ax) * ex + (py - ay) * ey) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double dx = ax + t * ex - px, dy = ay + t * ey - py;
  return dx * dx + dy * dy;
}

}  // namespace

bool coneIntersectsSphere(const Cone& cone, const Vec3& c, float r) {
  if (!isFinite(c) || !(r >= 0)) return false;
  const double h = cone.spread;
  const double z0 = std::max(0.0, double(cone.tMin));
  const double z1 = cone.tMax;
  if (!(z1 >= z0)) return false;
  // §3.1 Reduce to the meridian half-plane (rho, z) through the centre.
  const Vec3d a = toD(cone.axis);
  const double alen = std::sqrt(dot(a, a));
  const Vec3d d = sub(toD(c), toD(cone.origin));
  const double z = dot(d, a) / alen;
  const double rho = std::sqrt(std::max(0.0, dot(d, d) - z * z));
  // Inside the trapezoid {0 <= rho <= h z, z0 <= z <= z1}?
  if (z >= z0 && z <= z1 && rho <= h * z) return true;
  // Otherwise the distance to its boundary: bottom edge, slanted side and top edge.
  const double rr = double(r) * double(r);
  double best = segmentDistance2(rho, z, 0, z0, h * z0, z0);
  if (std::isfinite(z1)) {
    best = std::min(best, segmentDistance2(rho, z, h * z0, z0, h * z1, z1));
    best = std::min(best, segmentDistance2(rho, z, 0, z1, h * z1, z1));
  } else {
    // Slanted side is a ray from (h z0, z0) along (h, 1).
    const double n = std::sqrt(h * h + 1);
    const double ex = h / n, ey = 1 / n;
    const double t = std::max(0.0, (rho - h * z0) * ex + (z - z0) * ey);
    const double dx = h * z0 + t * ex - rho, dy = z0 + t * ey - z;
    best = std::min(best, dx * dx + dy * dy);
  }
  return best <= rr;
}

bool coneIntersectsTriangle(const Cone& cone, const Vec3& a, const Vec3& b, const Vec3& c) {
  if (!isFinite(a) || !isFinite(b) || !isFinite(c)) return false;
  const ConeView view(cone, 1);
  ClipPolygon poly;
  poly.v[0] = view.toLocal(a);
  poly.v[1] = view.toLocal(b);
  poly.v[2] = view.toLocal(c);
  poly.count = 3;
  // §3.2 Clip to the slab between the near and far ends of the cone (in 3D, before projecting).
  double scale = 0;
  for (int i = 0; i < 3; ++i)
    scale = std::max({scale, std::fabs(poly.v[i].x), std::fabs(poly.v[i].y), std::fabs(poly.v[i].z)});
  const double zLo = std::max(double(cone.tMin), 1e-9 * scale);
  if (clipAgainstPlane(poly, {0, 0, 1, -zLo}) == 0) return false;
  if (std::isfinite(cone.tMax) && clipAgainstPlane(poly, {0, 0, -1, double(cone.tMax)}) == 0) return false;

  // Cone's-eye view: (x/z, y/z); the cone is the disc of radius h.
  const int n = poly.count;
  double px[ClipPolygon::kMaxVertices], py[ClipPolygon::kMaxVertices];
  for (int i = 0; i < n; ++i) {
    px[i] = poly.v[i].x / poly.v[i].z;
    py[i] = poly.v[i].y / poly.v[i].z;
  }
  const double h = cone.spread, h2 = h * h;
  // An edge (or a vertex: a degenerate edge) within distance h of the centre.
  for (int i = 0; i < n; ++i) {
    const int k = i + 1 == n ? 0 : i + 1;
    if (segmentDistance2(0, 0, px[i], py[i], px[k], py[k]) <= h2) return true;
  }
  // Otherwise the rim circle is wholly inside or wholly outside: test the centre against the polygon.
  bool pos = false, neg = false;
  for (int i = 0; i < n; ++i) {
    const int k = i + 1 == n ? 0 : i + 1;
    const double cr = px[i] * py[k] - py[i] * px[k];  // (P_k - P_i) x (0 - P_i)
    pos |= cr > 0;
    neg |= cr < 0;
  }
  return pos != neg;  // strictly one side: inside a non-degenerate polygon
}

bool coneIntersectsPlane(const Cone& cone, const Vec3& p, const Vec3& n) {
  if (!isFinite(p) || !isFinite(n)) return false;
  const double h = cone.spread;
  const double z0 = std::max(0.0, double(cone.tMin));
  const double z1 = cone.tMax;
  if (!(z1 >= z0)) return false;
  const Vec3d nd = toD(n), a = toD(cone.axis);
  const double alen = std::sqrt(dot(a, a));
  const double na = dot(nd, a) / alen;
  const double nPerp = std::sqrt(std::max(0.0, dot(nd, nd) - na * na));
  const double f0 = dot(nd, sub(toD(cone.origin), toD(p)));  // signed distance (times |n|) of the apex
  // §3.3 On the disc at depth z the signed distance spans f0 + z na -+ h z |n_perp|.
  const double slopeLo = na - h * nPerp, slopeHi = na + h * nPerp;
  double lo = f0 + z0 * slopeLo, hi = f0 + z0 * slopeHi;
  if (std::isfinite(z1)) {
    lo = std::min(lo, f0 + z1 * slopeLo);
    hi = std::max(hi, f0 + z1 * slopeHi);
  } else {
    if (slopeLo < 0) lo = -INFINITY;
    if (slopeHi > 0) hi = INFINITY;
  }
  return lo <= 0 && hi >= 0;
}

}  // namespace ct
