// The glossy lobe mass of rectangle and disc lights (LightSource::lobeMass) against a brute-force area integral,
// at exponents 1..1000, light sizes from a tenth to one and a half times their distance, lobes centred on the
// light, on its edge and beside it, with and without the horizon cutting the light. (The 16 x 16 quadrature this
// replaced erred by up to 95 % for the rectangle and 16 % for the disc here; now below 2e-5.)
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>

#include "core/spherical.h"
#include "lights/light.h"

using namespace ct;

namespace {

/// Gauss-Legendre on [0, 1], 8 points.
constexpr std::array<double, 8> kX = {0.0198550717512319, 0.1016667612931866, 0.2372337950418355, 0.4082826787521751,
                                      0.5917173212478249, 0.7627662049581645, 0.8983332387068134, 0.9801449282487681};
constexpr std::array<double, 8> kW = {0.0506142681451881, 0.1111905172266872, 0.1568533229389436, 0.1813418916891810,
                                      0.1813418916891810, 0.1568533229389436, 0.1111905172266872, 0.0506142681451881};

/// Integral over [0, 1]^2 of f by `panels` x `panels` cells of 8 x 8 Gauss points (f smooth on every cell).
double cubature(int panels, const std::function<double(double, double)>& f) {
  double sum = 0;
  for (int j = 0; j < panels; ++j)
    for (int i = 0; i < panels; ++i)
      for (int b = 0; b < 8; ++b)
        for (int a = 0; a < 8; ++a) sum += kW[a] * kW[b] * f((i + kX[a]) / panels, (j + kX[b]) / panels);
  return sum / (double(panels) * panels);
}

/// The normalized Phong lobe's density at the emitter point x seen from p, per unit area of the emitter (normal nl).
double lobeDensityPerArea(const Vec3d& p, const Vec3d& x, const Vec3d& nl, const Vec3d& r, const Vec3d& ng, double e) {
  const Vec3d d = x - p;
  const double dist2 = dot(d, d), dist = std::sqrt(dist2);
  const Vec3d w = d * (1 / dist);
  const double c = dot(w, r), cosL = -dot(w, nl);
  if (!(c > 0) || !(dot(w, ng) > 0) || !(cosL > 0)) return 0;
  return (e + 1) / (2 * kPiD) * std::pow(c, e) * cosL / dist2;
}

struct Case {
  double size;     ///< quad side, disc diameter
  Vec3d target;    ///< where the lobe's axis meets the light's plane, in units of size from the centre
  bool cut;        ///< the horizon cuts the light through its centre
  double e;
};

constexpr double kHeight = 4;  // lights in the plane y = 4, emitting down; the receiver near the origin
const Vec3d kP{0.3, 0, 0.2};

/// The lobe axis and the geometric normal of a case; for `cut`, the horizon plane holds the light's line x = 0.
void frame(const Case& k, Vec3d& r, Vec3d& ng) {
  r = normalize(Vec3d{k.target.x * k.size, kHeight, k.target.z * k.size} - kP);
  if (!k.cut) {
    ng = {0, 1, 0};
    return;
  }
  ng = normalize(cross(Vec3d{0, 0, 1}, Vec3d{0, kHeight, 0} - kP));  // contains the line x = 0 of the light plane
  if (dot(ng, Vec3d{1, 0, 0}) < 0) ng = ng * -1;                     // the x > 0 half is above the horizon
}

double quadReference(const Case& k, const Vec3d& r, const Vec3d& ng) {
  // The two halves x < 0 and x > 0 separately, so the horizon's cut at x = 0 is a cell boundary.
  double sum = 0;
  for (int half = 0; half < 2; ++half)
    sum += 0.5 * k.size * k.size * cubature(24, [&](double s, double t) {
             const Vec3d x{(half - 1 + s) * 0.5 * k.size, kHeight, (t - 0.5) * k.size};
             return lobeDensityPerArea(kP, x, {0, -1, 0}, r, ng, k.e);
           });
  return sum;
}

double diskReference(const Case& k, const Vec3d& r, const Vec3d& ng) {
  // Polar: rho in [0, R], angle in two halves split along the cut x = 0 (angle pi/2 and 3 pi/2).
  const double R = 0.5 * k.size;
  double sum = 0;
  for (int half = 0; half < 2; ++half)
    sum += kPiD * R * cubature(24, [&](double s, double t) {
             const double rho = s * R, a = kPiD * (half + t) - kPiD / 2;
             const Vec3d x{rho * std::cos(a), kHeight, rho * std::sin(a)};
             return rho * lobeDensityPerArea(kP, x, {0, -1, 0}, r, ng, k.e);
           });
  return sum;
}

std::vector<Case> cases() {
  std::vector<Case> out;
  for (double size : {0.4, 1.6, 6.0})
    for (const Vec3d target : {Vec3d{0.05, 0, -0.1}, Vec3d{0.5, 0, 0.1}, Vec3d{0.62, 0, 0.3}})
      for (bool cut : {false, true})
        for (double e : {1.0, 10.0, 100.0, 1000.0}) out.push_back({size, target, cut, e});
  return out;
}

Light quadOfSize(double s) {
  Light l;
  l.type = Light::Type::Quad;
  l.position = {float(-s / 2), float(kHeight), float(-s / 2)};
  l.edge1 = {float(s), 0, 0};
  l.edge2 = {0, 0, float(s)};  // cross(edge1, edge2) = -y: emits down
  l.power = Color(1);
  return l;
}

Light diskOfSize(double s) {
  Light l;
  l.type = Light::Type::Disk;
  l.position = {0, float(kHeight), 0};
  l.direction = {0, -1, 0};
  l.radius = float(s / 2);
  l.power = Color(1);
  return l;
}

using Reference = double (*)(const Case&, const Vec3d&, const Vec3d&);

/// Largest relative error (against max(reference, 1e-4): absolute below that) of lobeMass over the cases.
double worstError(Light (*make)(double), Reference reference, std::string& where) {
  double worst = 0;
  for (const Case& k : cases()) {
    const auto light = makeLight(make(k.size));
    Vec3d r, ng;
    frame(k, r, ng);
    const double want = reference(k, r, ng);
    const Vec3 rf{float(r.x), float(r.y), float(r.z)}, nf{float(ng.x), float(ng.y), float(ng.z)};
    const double got = light->lobeMass({float(kP.x), float(kP.y), float(kP.z)}, rf, nf, k.e);
    const double err = std::fabs(got - want) / std::max(want, 1e-4);
    if (err > worst) {
      worst = err;
      where = "size " + std::to_string(k.size) + ", lobe towards (" + std::to_string(k.target.x) + ", " +
              std::to_string(k.target.z) + "), cut " + std::to_string(k.cut) + ", e " + std::to_string(k.e) +
              ": got " + std::to_string(got) + ", want " + std::to_string(want);
    }
  }
  return worst;
}

}  // namespace

TEST(LobeMass, QuadMatchesTheAreaIntegral) {
  std::string where;
  const double err = worstError(quadOfSize, quadReference, where);
  EXPECT_LT(err, 1e-4) << where;
}

TEST(LobeMass, DiskMatchesTheAreaIntegral) {
  std::string where;
  const double err = worstError(diskOfSize, diskReference, where);
  EXPECT_LT(err, 1e-4) << where;
}

// Sphere lights and the sun: lobeOverCap against the adaptive rule (core/spherical.h), on caps of every width with
// the horizon cutting them and the lobe axis near their rim, where a fixed-order rule alone erred by up to 0.26 for
// half-angles above 0.5 rad.
TEST(LobeMass, CapOfAnyWidthMatchesTheAdaptiveRule) {
  uint32_t state = 12345;
  const auto uniform = [&state] {
    state = state * 1664525u + 1013904223u;
    return double(state >> 8) / double(1u << 24);
  };
  const auto direction = [&](const Vec3& around, double spread) {
    const Vec3 d{float(uniform() - 0.5), float(uniform() - 0.5), float(uniform() - 0.5)};
    return normalize(around + d * float(2 * spread));
  };
  double worst = 0;
  for (int k = 0; k < 6000; ++k) {
    const Vec3 r = direction({0, 0, 1}, 0.2);
    const double a = 0.02 + 1.48 * uniform(), e = std::exp(std::log(2000.0) * uniform());
    const Vec3 toCap = direction(r, a), ng = direction(r, 0.8);
    const double r3[3] = {r.x, r.y, r.z}, l3[3] = {toCap.x, toCap.y, toCap.z}, n3[3] = {ng.x, ng.y, ng.z};
    const double exact = phongLobeOverCap(r3, e, l3, a, n3);
    worst = std::max(worst, std::fabs(lobeOverCap(r, ng, e, toCap, std::sin(a)) - exact));
  }
  std::printf("worst absolute error over 6000 caps: %.2e\n", worst);
  EXPECT_LT(worst, 2e-4);
}
