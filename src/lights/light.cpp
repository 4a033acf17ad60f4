#include "lights/light.h"

#include <algorithm>
#include <stdexcept>

#include "cone/cone_buffer.h"
#include "core/spherical.h"

namespace ct {

std::unique_ptr<LightSource> makeLight(const Light& light) {
  switch (light.type) {
    case Light::Type::Point: return makePointLight(light);
    case Light::Type::Sphere: return makeSphereLight(light);
    case Light::Type::Sun: return makeSunLight(light);
    case Light::Type::Quad: return makeQuadLight(light);
    case Light::Type::Disk: return makeDiskLight(light);
    case Light::Type::Spot: return makeSpotLight(light);
  }
  throw std::invalid_argument("unknown light type");
}

double frontPlaneDistance(const Vec3d& o, const Vec3d& d, const Vec3d& point, const Vec3d& normal, double tMin,
                          double tMax) {
  const double denom = dot(d, normal);
  if (!(denom < 0)) return -1;
  const double t = dot(point - o, normal) / denom;
  return t > tMin && t <= tMax ? t : -1;
}

bool lobeNegligible(const Vec3& r, double e, const Vec3& axis, double sinA, double tolerance) {
  constexpr double kLn2 = 0.69314718055994531;
  // The cone lies at angles >= gap = angle(r, axis) - a from r, where the lobe's density (e+1)/(2 pi) cos^e is at
  // most cos^e(gap). So its mass there is at most (1) that density times the cone's solid angle 2 pi (1 - cos a),
  // and (2) the lobe beyond gap, cos^(e+1) gap, times the share of azimuths about r the cone spans, asin(sin a /
  // sin c) / pi for the angle c = angle(r, axis) (when the cone holds neither r nor -r; else 1). Negligible when
  // the smaller is below `tolerance` times a lower bound, y / (1 + y) with y = (e+1)(1 - cos a), of the largest
  // mass such a cone receives (centred on r): 1 - cos^(e+1) a >= 1 - exp(-y). cos(gap) by cos(c - a) = cos c cos a
  // + sin c sin a.
  const double cosA = std::sqrt(std::max(0.0, 1 - sinA * sinA));
  const double cosC = std::clamp(double(dot(r, axis)), -1.0, 1.0), sinC = std::sqrt(1 - cosC * cosC);
  if (cosC >= cosA) return false;  // r inside the cone
  const double cosGap = cosC * cosA + sinC * sinA;
  if (!(cosGap > 0)) return true;
  const double y = (e + 1) * sinA * sinA / (1 + cosA);
  // Without exp or log: cos^e(gap) <= exp(-e (1 - cos gap)), ln(1 + y) <= y and ln(1/tolerance) <=
  // -ilogb(tolerance) ln 2, so e (1 - cos gap) > y - ilogb(tolerance) ln 2 implies the first test below
  // (min(cos gap, y) <= y): most directions far from the cone end here.
  if (y > 0 && e * (1 - cosGap) > y - std::ilogb(tolerance) * kLn2) return true;
  const double limit = tolerance * y / (1 + y);
  const double cosPowE = std::exp(e * std::log(cosGap));
  if (cosPowE * std::min(cosGap, y) < limit) return true;
  // The azimuth share is at most 1/2; the arcsine only where it can decide.
  if (!(sinA < sinC) || 0.5 * cosPowE * cosGap >= limit) return false;
  return cosPowE * cosGap * std::asin(sinA / sinC) / kPiD < limit;
}

double lobeOverCap(const Vec3& r, const Vec3& ng, double e, const Vec3& toCap, double sinA) {
  // Below the fixed-order rule's own worst error (6e-5 of the unit mass; core/spherical.h).
  constexpr double kCapCull = 1e-5;
  if (lobeNegligible(r, e, toCap / length(toCap), sinA, kCapCull)) return 0;
  const double r3[3] = {r.x, r.y, r.z}, l3[3] = {toCap.x, toCap.y, toCap.z}, n3[3] = {ng.x, ng.y, ng.z};
  // The fixed-order rule holds its 7e-5 only for caps up to half-angle 0.5 rad (sin 0.479); wider caps, where the
  // horizon and a cap boundary near the lobe axis make it err by up to 0.26, take the adaptive rule.
  constexpr double kSinWidestGaussCap = 0.479;
  if (sinA > kSinWidestGaussCap) return phongLobeOverCap(r3, e, l3, std::asin(sinA), n3, 1e-7);
  return phongLobeOverCapGauss(r3, e, l3, std::asin(sinA), n3);
}

std::optional<Cone> cornerCone(const Vec3d& p, const Vec3d* corners, int count) {
  Vec3d dirs[8], sum;
  double nearest = INFINITY, farthest = 0;
  for (int i = 0; i < count; ++i) {
    dirs[i] = normalize(corners[i] - p);
    sum = sum + dirs[i];
  }
  const Vec3d axis = normalize(sum);
  double cosHalf = 1;
  for (int i = 0; i < count; ++i) {
    cosHalf = std::min(cosHalf, dot(axis, dirs[i]));
    nearest = std::min(nearest, dot(corners[i] - p, axis));
    farthest = std::max(farthest, dot(corners[i] - p, axis));
  }
  if (!(cosHalf > std::cos(kMaxLightConeHalfAngle)) || !(nearest > 0)) return std::nullopt;
  Cone k;
  k.origin = {float(p.x), float(p.y), float(p.z)};
  k.axis = {float(axis.x), float(axis.y), float(axis.z)};
  // A little wider than the farthest corner, so that float rounding leaves every corner inside the disc.
  k.spread = float(std::sqrt(1 - cosHalf * cosHalf) / cosHalf * (1 + 1e-5) + 1e-7);
  k.tMin = 0;
  // Inside the cone a point counts iff it lies on p's side of the polygon's plane (the shadow rays end there): the
  // plane is the far bound, and no direction through the polygon meets it beyond the farthest corner's depth.
  k.tMax = float(farthest * (1 + 1e-6));
  Vec3d n = normalize(cross(corners[1] - corners[0], corners[2] - corners[0]));
  if (dot(n, corners[0] - p) < 0) n = n * -1.0;
  // Moved towards p by 1e-5 of its distance, as the shadow rays stop short: geometry in the light's plane (a
  // ceiling round a ceiling light) does not count.
  const Vec3d onPlane = corners[0] - n * (1e-5 * dot(n, corners[0] - p));
  k.farNormal = {float(n.x), float(n.y), float(n.z)};
  k.farPoint = {float(onPlane.x), float(onPlane.y), float(onPlane.z)};
  return k;
}

bool maskOutsidePolygon(ConeBuffer& buffer, const Vec3d* corners, int count) {
  const ConeView& view = buffer.view();
  double X[8], Y[8];
  for (int i = 0; i < count; ++i) {
    const Vec3d q = view.toLocal({float(corners[i].x), float(corners[i].y), float(corners[i].z)});
    X[i] = view.projectX(q);
    Y[i] = view.projectY(q);
  }
  return buffer.coverOutside([&](double y, double& xlo, double& xhi) {
    xlo = INFINITY;
    xhi = -INFINITY;
    for (int i = 0; i < count; ++i) {
      const int k = (i + 1) % count;
      if ((Y[i] <= y) == (Y[k] <= y)) continue;  // the edge does not cross the row
      const double x = X[i] + (X[k] - X[i]) * (y - Y[i]) / (Y[k] - Y[i]);
      xlo = std::min(xlo, x);
      xhi = std::max(xhi, x);
    }
    return xlo <= xhi;
  });
}

LightList makeLights(const Scene& scene) {
  LightList out;
  out.reserve(scene.lights.size());
  for (const Light& l : scene.lights) out.push_back(makeLight(l));
  return out;
}

}  // namespace ct
