#include "core/spherical.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "core/rng.h"

using namespace ct;

namespace {

constexpr double kPi64 = 3.14159265358979323846;

/// Uniform direction in the cap of half-angle a about +z (double precision, independent of core/sampling).
Vec3d capDirection(double a, double u, double v) {
  const double omc = u * (1.0 - std::cos(a));
  const double s = std::sqrt(std::max(0.0, omc * (2.0 - omc)));
  return {s * std::cos(2 * kPi64 * v), s * std::sin(2 * kPi64 * v), 1.0 - omc};
}

/// Orthonormal frame columns (s, t, w) for the unit vector w.
void frameFor(const Vec3d& w, Vec3d* s, Vec3d* t) {
  const Vec3d h = std::fabs(w.x) > 0.9 ? Vec3d{0, 1, 0} : Vec3d{1, 0, 0};
  *s = normalize(cross(h, w));
  *t = cross(w, *s);
}

/// The unit vector `angle` from w towards azimuth `azimuth` in w's frame (s, t).
Vec3d tiltedFrom(const Vec3d& w, const Vec3d& s, const Vec3d& t, double angle, double azimuth) {
  return normalize(w * std::cos(angle) + (s * std::cos(azimuth) + t * std::sin(azimuth)) * std::sin(angle));
}

Vec3d randomUnit(Rng& rng) {
  const double z = 2.0 * rng.nextDouble() - 1.0, phi = 2.0 * kPi64 * rng.nextDouble();
  const double s = std::sqrt(1.0 - z * z);
  return {s * std::cos(phi), s * std::sin(phi), z};
}

/// A random lobe axis r with its frame (s, t), the lobe's half-mass angle `width` for exponent e, and a cap axis l up
/// to `maxOff` widths from r.
struct LobeCase {
  Vec3d r, s, t, l;
  double width;
};
LobeCase randomLobeCase(Rng& rng, double e, double maxOff) {
  LobeCase c;
  c.r = randomUnit(rng);
  c.width = std::acos(std::pow(0.5, 1.0 / (e + 1.0)));
  frameFor(c.r, &c.s, &c.t);
  const double off = maxOff * c.width * rng.nextDouble(), ang = 2 * kPi64 * rng.nextDouble();
  c.l = tiltedFrom(c.r, c.s, c.t, off, ang);
  return c;
}

/// Monte Carlo estimate of the overlap of caps (a1 about +z, a2 about an axis gamma away) and its standard error.
void overlapMonteCarlo(double a1, double a2, double gamma, int n, uint64_t seed, double* est, double* se) {
  Rng rng(seed);
  const Vec3d axis2{std::sin(gamma), 0.0, std::cos(gamma)};
  const double cos2 = std::cos(a2);
  long inside = 0;
  for (int i = 0; i < n; ++i) inside += dot(capDirection(a1, rng.nextDouble(), rng.nextDouble()), axis2) >= cos2;
  const double p = static_cast<double>(inside) / n;
  *est = capSolidAngle(a1) * p;
  *se = capSolidAngle(a1) * std::sqrt(p * (1.0 - p) / n);
}

/// Nearest positive hit distance of the ray (x, d) with a sphere, or +inf.
double hitSphere(const Vec3d& x, const Vec3d& d, const Vec3d& c, double r) {
  const Vec3d oc = x - c;
  const double b = dot(oc, d), q = dot(oc, oc) - r * r, disc = b * b - q;
  if (disc < 0) return INFINITY;
  const double t = -b - std::sqrt(disc);
  return t > 0 ? t : INFINITY;
}

}  // namespace

TEST(Spherical, CapSolidAngleKnownValues) {
  EXPECT_NEAR(capSolidAngle(kPi64 / 2), 2 * kPi64, 1e-14);
  EXPECT_NEAR(capSolidAngle(kPi64), 4 * kPi64, 1e-14);
  EXPECT_NEAR(capSolidAngle(kPi64 / 3), kPi64, 1e-14);
  EXPECT_NEAR(capSolidAngle(1e-5) / (kPi64 * 1e-10), 1.0, 1e-9);  // small cap ~ pi a^2
}

TEST(Spherical, CapOverlapLimitsAndSymmetry) {
  Rng rng(17);
  for (int i = 0; i < 2000; ++i) {
    const double a1 = 0.001 + rng.nextDouble() * (kPi64 / 2 - 0.001);
    const double a2 = 0.001 + rng.nextDouble() * (kPi64 / 2 - 0.001);
    const double g = rng.nextDouble() * kPi64;
    const double v = capOverlapSolidAngle(a1, a2, g);
    EXPECT_NEAR(v, capOverlapSolidAngle(a2, a1, g), 1e-12 * capSolidAngle(std::min(a1, a2)));
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, capSolidAngle(std::min(a1, a2)) * (1 + 1e-12));
    EXPECT_DOUBLE_EQ(capOverlapSolidAngle(a1, a2, 0.0), capSolidAngle(std::min(a1, a2)));
    if (a1 + a2 < kPi64) {
      EXPECT_EQ(capOverlapSolidAngle(a1, a2, a1 + a2 + 1e-12), 0.0);
    }
    // Continuity at both ends of the partial-overlap range (the lens tends to a point / the smaller cap).
    const double eps = 1e-7;
    EXPECT_NEAR(capOverlapSolidAngle(a1, a2, a1 + a2 - eps), 0.0, 1e-9);
    EXPECT_NEAR(capOverlapSolidAngle(a1, a2, std::fabs(a1 - a2) + eps), capSolidAngle(std::min(a1, a2)),
                1e-6 * capSolidAngle(std::min(a1, a2)));
    // Monotone non-increasing in gamma.
    EXPECT_LE(capOverlapSolidAngle(a1, a2, g + 1e-3), v + 1e-12);
  }
  // Two hemispheres meet in a lune of angle pi - gamma: area 2 (pi - gamma).
  for (double g : {0.1, 1.0, 2.0, 3.0}) EXPECT_NEAR(capOverlapSolidAngle(kPi64 / 2, kPi64 / 2, g), 2 * (kPi64 - g), 1e-12);
  // A hemisphere and a cap centred on its rim take exactly half the cap.
  for (double a : {0.01, 0.3, 1.0}) EXPECT_NEAR(capOverlapSolidAngle(kPi64 / 2, a, kPi64 / 2), 0.5 * capSolidAngle(a), 1e-12);
}

// Tiny caps (distant small lights) are nearly flat: the overlap must match the planar lens of two discs, to the
// spherical correction O(a^2) ~ 1e-8 relative, which also checks the formula stays well conditioned there.
TEST(Spherical, CapOverlapOfTinyCapsMatchesPlanarLens) {
  for (double scale : {1e-2, 1e-3, 1e-4}) {
    for (double g : {0.6, 1.0, 1.7, 2.4}) {  // partial overlap: 0.5 < g < 2.5
      const double r1 = scale, r2 = 1.5 * scale, d = g * scale;
      const double lens = r1 * r1 * std::acos((d * d + r1 * r1 - r2 * r2) / (2 * d * r1)) +
                          r2 * r2 * std::acos((d * d + r2 * r2 - r1 * r1) / (2 * d * r2)) -
                          0.5 * std::sqrt((-d + r1 + r2) * (d + r1 - r2) * (d - r1 + r2) * (d + r1 + r2));
      EXPECT_NEAR(capOverlapSolidAngle(r1, r2, d) / lens, 1.0, 2.0 * scale * scale + 1e-9)
          << "scale " << scale << " gamma " << d;
    }
  }
}

TEST(Spherical, CapOverlapMatchesMonteCarlo) {
  Rng rng(23);
  const int n = 10000000;
  int checked = 0;
  for (int i = 0; i < 14; ++i) {
    double a1 = 0.02 + rng.nextDouble() * 1.5, a2 = 0.02 + rng.nextDouble() * 1.5, g;
    int samples = n;
    if (i < 8) {  // partial overlap
      g = std::fabs(a1 - a2) + (0.05 + 0.9 * rng.nextDouble()) * (std::min(a1 + a2, kPi64) - std::fabs(a1 - a2));
    } else if (i < 10) {  // disjoint
      a1 *= 0.5, a2 *= 0.5;
      g = a1 + a2 + rng.nextDouble() * (kPi64 - a1 - a2);
      samples = n / 10;
    } else if (i < 12) {  // contained
      g = rng.nextDouble() * std::fabs(a1 - a2);
      samples = n / 10;
    } else {  // caps wider than a hemisphere (complement path)
      a1 = kPi64 / 2 + 0.2 + 0.5 * rng.nextDouble();
      g = 0.5 + 2.0 * rng.nextDouble();
    }
    double est, se;
    overlapMonteCarlo(a1, a2, g, samples, 100 + i, &est, &se);
    const double exact = capOverlapSolidAngle(a1, a2, g);
    std::printf("[overlap] a1=%.4f a2=%.4f gamma=%.4f exact=%.6f mc=%.6f se=%.1e\n", a1, a2, g, exact, est, se);
    EXPECT_NEAR(exact, est, 4.0 * se + 1e-12) << "a1 " << a1 << " a2 " << a2 << " gamma " << g;
    ++checked;
  }
  EXPECT_EQ(checked, 14);
}

TEST(Spherical, VisibleFractionMatchesRayTracing) {
  Rng rng(31);
  const int n = 1000000;
  for (int i = 0; i < 10; ++i) {
    const Vec3d x{0, 0, 0};
    const Vec3d dirL = randomUnit(rng);
    const double dL = 5.0 + 5.0 * rng.nextDouble(), R = 0.5 + 1.5 * rng.nextDouble();
    const Vec3d c = dirL * dL;
    // Occluder near the line to the light, in front (i < 7) or behind the light (i >= 7).
    const double r = 0.2 + 1.0 * rng.nextDouble();
    const double along = i < 7 ? 1.5 + (dL - R - r - 2.0) * rng.nextDouble() : dL + R + r + 0.5 + 3 * rng.nextDouble();
    Vec3d s, t;
    frameFor(dirL, &s, &t);
    const double off = (rng.nextDouble() - 0.5) * 2.0 * (r + R * along / dL);
    const Vec3d o = dirL * along + s * off;
    if (length(c - o) < R + r) continue;  // the documented domain: disjoint spheres
    const double exact = visibleFractionBehindSphere(x, c, R, o, r);
    // Brute force: uniform directions over the light's cap, ray-traced against both spheres.
    const double aL = std::asin(R / dL);
    long visible = 0;
    for (int k = 0; k < n; ++k) {
      const Vec3d l = capDirection(aL, rng.nextDouble(), rng.nextDouble());
      const Vec3d d = normalize(s * l.x + t * l.y + dirL * l.z);
      const double tL = hitSphere(x, d, c, R), tO = hitSphere(x, d, o, r);
      visible += !(tO < tL);
    }
    const double p = static_cast<double>(visible) / n, se = std::sqrt(p * (1 - p) / n);
    std::printf("[visible] case %d: exact=%.6f mc=%.6f se=%.1e\n", i, exact, p, se);
    EXPECT_NEAR(exact, p, 4.0 * se + 1e-5) << "case " << i;
    if (i >= 7) {
      EXPECT_EQ(exact, 1.0);
    }
  }
  // Fully covering occluder between x and the light.
  EXPECT_EQ(visibleFractionBehindSphere({0, 0, 0}, {0, 0, 10}, 1, {0, 0, 3}, 1), 0.0);
}

TEST(Spherical, SphereLightCosineIntegralMatchesQuadrature) {
  // Reference: midpoint rule over the cap in its own polar coordinates (beta, phi), 2000 x 4000 cells.
  auto reference = [](double a, double theta) {
    const int nb = 2000, np = 4000;
    std::vector<double> cosPhi(np);
    for (int j = 0; j < np; ++j) cosPhi[j] = std::cos((j + 0.5) * 2 * kPi64 / np);
    double sum = 0;
    for (int i = 0; i < nb; ++i) {
      const double beta = (i + 0.5) * a / nb;
      const double A = std::cos(theta) * std::cos(beta), B = std::sin(theta) * std::sin(beta);
      double row = 0;
      for (int j = 0; j < np; ++j) row += std::max(0.0, A + B * cosPhi[j]);
      const double sb = std::sin(beta);
      sum += row * sb;
    }
    return sum * (a / nb) * (2 * kPi64 / np);
  };
  int above = 0, crossing = 0, below = 0;
  for (double a : {0.05, 0.3, 0.8, 1.3}) {
    for (double theta : {0.0, 0.4, 1.0, 1.4, 1.5707963267948966, 1.8, 2.2, 2.9}) {
      const double sinA = std::sin(a), ct = std::cos(theta);
      const double v = sphereLightCosineIntegral(sinA, ct);
      const double ref = reference(a, theta);
      EXPECT_NEAR(v, ref, 1e-4 * std::max(ref, 1e-3)) << "a " << a << " theta " << theta;
      if (ct >= sinA) {
        ++above;
        EXPECT_NEAR(v, kPi64 * sinA * sinA * ct, 1e-14);
      } else if (ct <= -sinA) {
        ++below;
        EXPECT_EQ(v, 0.0);
      } else {
        ++crossing;
      }
    }
  }
  EXPECT_GT(above, 4);
  EXPECT_GT(crossing, 4);
  EXPECT_GT(below, 4);
  // Cap centred on the horizon: a - sin a cos a (half-cap first moment).
  for (double a : {0.01, 0.5, 1.2}) EXPECT_NEAR(sphereLightCosineIntegral(std::sin(a), 0.0), a - std::sin(a) * std::cos(a), 1e-12);
  // Hemisphere-sized cap (sinA = 1) and continuity into it.
  EXPECT_NEAR(sphereLightCosineIntegral(1.0, 0.3), 0.5 * kPi64 * 1.3, 1e-12);
  EXPECT_NEAR(sphereLightCosineIntegral(1.0 - 1e-12, 0.3), 0.5 * kPi64 * 1.3, 1e-5);
}

TEST(Spherical, PhongLobeOverCapExactCases) {
  const double z[3] = {0, 0, 1}, xAxis[3] = {1, 0, 0};
  for (double e : {1.0, 10.0, 100.0, 1000.0}) {
    for (double a : {0.01, 0.1, 0.5, 1.2}) {
      const double exact = -std::expm1((e + 1.0) * std::log(std::cos(a)));  // 1 - cos^(e+1) a
      // Cap centred on the lobe axis, no horizon clipping.
      EXPECT_NEAR(phongLobeOverCap(z, e, z, a, z), exact, 1e-9 * exact + 1e-15) << "e " << e << " a " << a;
      // Horizon through the lobe axis takes exactly half (mirror symmetry).
      EXPECT_NEAR(phongLobeOverCap(z, e, z, a, xAxis), 0.5 * exact, 1e-9 * exact + 1e-15) << "e " << e << " a " << a;
    }
  }
  // A cap holding nearly all the lobe, slightly off axis, horizon not cutting: close to 1.
  const double l[3] = {std::sin(0.05), 0, std::cos(0.05)};
  const double v = phongLobeOverCap(z, 200.0, l, 0.5, z);
  EXPECT_GT(v, 0.999);
  EXPECT_LT(v, 1.0);
  // Cap below the horizon gives 0; cap far outside a sharp lobe gives ~0.
  const double down[3] = {0, 0, -1};
  EXPECT_EQ(phongLobeOverCap(z, 10.0, down, 0.3, z), 0.0);
}

TEST(Spherical, PhongLobeOverCapMatchesMonteCarlo) {
  Rng rng(41);
  const int n = 2000000;
  for (int i = 0; i < 12; ++i) {
    const double e = i % 4 == 0 ? 1.0 : (i % 4 == 1 ? 10.0 : (i % 4 == 2 ? 60.0 : 400.0));
    // Light axis within a few lobe widths of r, so the answer is not negligible; normal random near r.
    const auto [rv, s, t, lv, width] = randomLobeCase(rng, e, 2.0);
    const double a = (0.3 + 1.5 * rng.nextDouble()) * width;
    const double tilt = (i % 3 == 0 ? 1.4 : 0.6) * rng.nextDouble() + (i % 3 == 0 ? 0.3 : 0.0);
    const Vec3d nv = tiltedFrom(rv, s, t, tilt, 2 * kPi64 * rng.nextDouble());
    const double r3[3] = {rv.x, rv.y, rv.z}, l3[3] = {lv.x, lv.y, lv.z}, n3[3] = {nv.x, nv.y, nv.z};
    const double exact = phongLobeOverCap(r3, e, l3, a, n3);
    // Monte Carlo: sample the lobe exactly (cos theta = u^(1/(e+1))) and count hits of cap and hemisphere.
    const double cosA = std::cos(a);
    long hits = 0;
    for (int k = 0; k < n; ++k) {
      const double ct = std::pow(rng.nextDouble(), 1.0 / (e + 1.0));
      const double st = std::sqrt(std::max(0.0, 1 - ct * ct)), phi = 2 * kPi64 * rng.nextDouble();
      const Vec3d w = s * (st * std::cos(phi)) + t * (st * std::sin(phi)) + rv * ct;
      hits += dot(w, lv) >= cosA && dot(w, nv) > 0;
    }
    const double p = static_cast<double>(hits) / n, se = std::sqrt(p * (1 - p) / n);
    // Exact identities in this general configuration: the horizons n and -n split the unclipped mass; the cap and
    // its complement (about -l, half-angle pi - a) split the mass above the horizon (the cap of pi/2 about n).
    const double mn3[3] = {-n3[0], -n3[1], -n3[2]}, ml3[3] = {-l3[0], -l3[1], -l3[2]};
    EXPECT_NEAR(exact + phongLobeOverCap(r3, e, l3, a, mn3), phongLobeOverCap(r3, e, l3, a, r3), 1e-9);
    EXPECT_NEAR(exact + phongLobeOverCap(r3, e, ml3, kPi64 - a, n3), phongLobeOverCap(r3, e, n3, kPi64 / 2, r3), 1e-9);
    std::printf("[phong/cap] e=%5.0f a=%.4f tilt=%.3f exact=%.6f mc=%.6f se=%.1e\n", e, a, tilt, exact, p, se);
    EXPECT_NEAR(exact, p, 4.0 * se + 1e-9) << "case " << i;
    EXPECT_NEAR(phongLobeOverCapGauss(r3, e, l3, a, n3), p, 4.0 * se + 2e-5) << "case " << i << " (order 8)";
  }
}

/// Configurations of PhongLobeOverCapMatchesMonteCarlo's kind, plus caps around the lobe axis and caps the horizon
/// cuts: the fixed-order rule against the adaptive reference, error falling with the order.
TEST(Spherical, PhongLobeOverCapGaussConvergesToAdaptive) {
  Rng rng(7);
  const int orders[] = {2, 4, 6, 8, 16, 32};
  double worst[6] = {0, 0, 0, 0, 0, 0};
  int cut = 0;
  for (int i = 0; i < 400; ++i) {
    const double e = std::pow(10.0, 3.0 * rng.nextDouble());  // 1 to 1000
    const auto [rv, s, t, lv, width] = randomLobeCase(rng, e, 3.0);
    const double a = std::min(1.5, (0.05 + 3.0 * rng.nextDouble()) * width);
    const double tilt = 1.6 * rng.nextDouble();
    const Vec3d nv = tiltedFrom(rv, s, t, tilt, 2 * kPi64 * rng.nextDouble());
    cut += angleBetween(lv, nv) + a > 0.5 * kPi64;
    const double r3[3] = {rv.x, rv.y, rv.z}, l3[3] = {lv.x, lv.y, lv.z}, n3[3] = {nv.x, nv.y, nv.z};
    const double ref = phongLobeOverCap(r3, e, l3, a, n3);  // ~1e-9 relative
    for (int k = 0; k < 6; ++k)
      worst[k] = std::max(worst[k], std::fabs(phongLobeOverCapGauss(r3, e, l3, a, n3, orders[k]) - ref));
  }
  for (int k = 0; k < 6; ++k) std::printf("[phong/cap gauss] order %2d: worst error %.2e\n", orders[k], worst[k]);
  EXPECT_GT(cut, 50);  // the horizon cuts the cap in a good share of the cases
  for (int k = 1; k < 6; ++k) EXPECT_LE(worst[k], worst[k - 1] + 1e-12) << "order " << orders[k];
  // Measured: 1.7e-3, 6.2e-5, 2.9e-6, 2.1e-7 at orders 6, 8, 16, 32 (worst cases: a cap boundary passing close to
  // the lobe axis, where the share's pole at theta = 0 lies near the piece).
  EXPECT_LT(worst[2], 4e-3);  // order 6
  EXPECT_LT(worst[3], 1.5e-4);  // order 8, the renderer's
  EXPECT_LT(worst[4], 1e-5);  // order 16
  EXPECT_LT(worst[5], 1e-6);  // order 32
  EXPECT_GT(worst[0], 10 * worst[4]);  // the low orders do err: the test can tell orders apart
}

TEST(Spherical, PhongLobeOverCapGaussExactCases) {
  const double z[3] = {0, 0, 1}, xAxis[3] = {1, 0, 0};
  for (double e : {1.0, 10.0, 100.0, 1000.0})
    for (double a : {0.01, 0.1, 0.5, 1.2}) {
      const double exact = -std::expm1((e + 1.0) * std::log(std::cos(a)));  // 1 - cos^(e+1) a
      EXPECT_NEAR(phongLobeOverCapGauss(z, e, z, a, z), exact, 1e-12) << "e " << e << " a " << a;
      // The horizon halves the cap: its arc's arccos comes from the 2e-8 rad polynomial (a share error < 1e-8).
      EXPECT_NEAR(phongLobeOverCapGauss(z, e, z, a, xAxis), 0.5 * exact, 1e-8 * exact) << "e " << e << " a " << a;
    }
  const double down[3] = {0, 0, -1};
  EXPECT_EQ(phongLobeOverCapGauss(z, 10.0, down, 0.3, z), 0.0);
}
