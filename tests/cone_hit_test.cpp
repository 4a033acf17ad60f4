// Cone–object predicates against brute force: many rays from the apex inside the cone, each clipped to the
// cone's axial range. The brute force only proves hits, so each configuration is judged against a cone 4%
// narrower (its hits must be predicate hits) and a cone 4% wider (its misses must be predicate misses).
#include <gtest/gtest.h>

#include <functional>
#include <vector>

#include "cone/cone_hit.h"
#include "core/rng.h"

using namespace ct;

namespace {

struct D3 {
  double x, y, z;
};
D3 d3(const Vec3& v) { return {v.x, v.y, v.z}; }
D3 operator-(const D3& a, const D3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
D3 operator+(const D3& a, const D3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
D3 operator*(const D3& a, double s) { return {a.x * s, a.y * s, a.z * s}; }
double dotd(const D3& a, const D3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
D3 crossd(const D3& a, const D3& b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }

Vec3 randomUnit(Rng& rng) {
  for (;;) {
    const Vec3 v{2 * rng.nextFloat() - 1, 2 * rng.nextFloat() - 1, 2 * rng.nextFloat() - 1};
    const float l = length(v);
    if (l > 0.1f && l <= 1) return v / l;
  }
}

/// Segment test: does the ray origin + t dir (unit dir), for t in [t0, t1], hit the primitive?
using SegmentHit = std::function<bool(const D3& o, const D3& d, double t0, double t1)>;
/// Optional second brute force: points of the primitive inside the cone with spread h, axial range [z0, z1].
using PointHit = std::function<bool(double h, double z0, double z1)>;

/// Brute force over directions of a cone with spread h and axial range [z0, z1]: a quarter on the rim.
bool bruteForce(const Cone& cone, double h, double z0, double z1, const SegmentHit& hit, Rng& rng) {
  const Frame f = Frame::fromZ(cone.axis);
  const D3 o = d3(cone.origin), s = d3(f.s), t = d3(f.t), a = d3(cone.axis);
  for (int k = 0; k < 6000; ++k) {
    const double phi = 2 * kPiD * rng.nextDouble();
    const double rad = k % 4 == 0 ? h : h * std::sqrt(rng.nextDouble());
    D3 w = a + s * (rad * std::cos(phi)) + t * (rad * std::sin(phi));
    const double len = std::sqrt(dotd(w, w));
    w = w * (1 / len);
    const double cz = 1 / len;  // axial component of the unit direction
    const double far = std::isfinite(z1) ? z1 / cz : 1e9;
    if (hit(o, w, z0 / cz, far)) return true;
  }
  return false;
}

/// Runs the predicate against the brute force on random configurations; returns (narrow hits, wide misses).
void checkPredicate(
    const std::function<void(Rng&, const Cone&, std::function<bool()>&, SegmentHit&, PointHit&)>& make,
    const char* name) {
  Rng rng(17);
  int narrowHits = 0, wideMisses = 0, trials = 300;
  for (int trial = 0; trial < trials; ++trial) {
    Cone cone;
    cone.origin = {4 * rng.nextFloat() - 2, 4 * rng.nextFloat() - 2, 4 * rng.nextFloat() - 2};
    cone.axis = randomUnit(rng);
    cone.spread = 0.05f + 1.2f * rng.nextFloat();
    cone.tMin = trial % 3 == 0 ? 0.0f : 0.5f * rng.nextFloat();
    cone.tMax = trial % 4 == 0 ? INFINITY : cone.tMin + 0.5f + 3 * rng.nextFloat();
    std::function<bool()> predicate;
    SegmentHit hit;
    PointHit points = [](double, double, double) { return false; };
    make(rng, cone, predicate, hit, points);
    const double e = 0.04;
    const double zn0 = cone.tMin * (1 + e), zn1 = cone.tMax * (1 - e);
    const double zw0 = cone.tMin * (1 - e), zw1 = cone.tMax * (1 + e);
    const bool narrow = bruteForce(cone, cone.spread * (1 - e), zn0, zn1, hit, rng) ||
                        points(cone.spread * (1 - e), zn0, zn1);
    const bool wide = bruteForce(cone, cone.spread * (1 + e), zw0, zw1, hit, rng) ||
                      points(cone.spread * (1 + e), zw0, zw1);
    const bool got = predicate();
    if (narrow) {
      ++narrowHits;
      EXPECT_TRUE(got) << name << " trial " << trial << ": a ray of the narrower cone hits";
    }
    if (!wide) {
      ++wideMisses;
      EXPECT_FALSE(got) << name << " trial " << trial << ": no ray of the wider cone hits";
    }
  }
  // The configurations must exercise both answers.
  EXPECT_GT(narrowHits, trials / 8) << name;
  EXPECT_GT(wideMisses, trials / 8) << name;
}

/// A random point near the cone: on the axis range, offset sideways by up to ~2 cone radii.
Vec3 nearCone(Rng& rng, const Cone& cone) {
  const float tEnd = std::isfinite(cone.tMax) ? cone.tMax : cone.tMin + 4;
  const float t = -0.5f + (tEnd + 1) * rng.nextFloat();
  const Frame f = Frame::fromZ(cone.axis);
  const float rad = 2.2f * cone.spread * std::max(std::fabs(t), 0.3f) * rng.nextFloat();
  const float phi = kTwoPi * rng.nextFloat();
  return cone.origin + cone.axis * t + (f.s * std::cos(phi) + f.t * std::sin(phi)) * rad;
}

}  // namespace

TEST(ConeHit, SphereAgreesWithBruteForce) {
  checkPredicate(
      [](Rng& rng, const Cone& cone, std::function<bool()>& pred, SegmentHit& hit, PointHit&) {
        const Vec3 c = nearCone(rng, cone);
        const float r = 0.05f + 0.6f * rng.nextFloat();
        pred = [=] { return coneIntersectsSphere(cone, c, r); };
        const D3 cd = d3(c);
        hit = [=](const D3& o, const D3& d, double t0, double t1) {
          const D3 m = cd - o;
          const double b = dotd(m, d), disc = b * b - (dotd(m, m) - double(r) * r);
          if (disc < 0) return false;
          const double sq = std::sqrt(disc);
          return b + sq >= t0 && b - sq <= t1;  // [b - sq, b + sq] overlaps [t0, t1]
        };
      },
      "sphere");
}

TEST(ConeHit, TriangleAgreesWithBruteForce) {
  checkPredicate(
      [](Rng& rng, const Cone& cone, std::function<bool()>& pred, SegmentHit& hit, PointHit& points) {
        const Vec3 p = nearCone(rng, cone);
        const float size = 0.1f + 1.5f * rng.nextFloat();
        const Vec3 a = p + randomUnit(rng) * size, b = p + randomUnit(rng) * size, c = p + randomUnit(rng) * size;
        pred = [=] { return coneIntersectsTriangle(cone, a, b, c); };
        const D3 A = d3(a), B = d3(b), C = d3(c);
        hit = [=](const D3& o, const D3& d, double t0, double t1) {
          // Möller–Trumbore in double.
          const D3 e1 = B - A, e2 = C - A, pv = crossd(d, e2);
          const double det = dotd(e1, pv);
          if (std::fabs(det) < 1e-14) return false;
          const D3 tv = o - A;
          const double u = dotd(tv, pv) / det;
          if (u < 0 || u > 1) return false;
          const D3 qv = crossd(tv, e1);
          const double v = dotd(d, qv) / det;
          if (v < 0 || u + v > 1) return false;
          const double t = dotd(e2, qv) / det;
          return t >= t0 && t <= t1;
        };
        // Rays from the apex miss slivers; also sample the triangle itself densely.
        const D3 O = d3(cone.origin), X = d3(cone.axis);
        points = [=](double h, double z0, double z1) {
          const int m = 300;
          for (int i = 0; i <= m; ++i)
            for (int j = 0; i + j <= m; ++j) {
              const D3 q = A + (B - A) * (double(i) / m) + (C - A) * (double(j) / m) - O;
              const double z = dotd(q, X), rho2 = dotd(q, q) - z * z;
              if (z >= z0 && z <= z1 && rho2 <= h * h * z * z) return true;
            }
          return false;
        };
      },
      "triangle");
}

TEST(ConeHit, PlaneAgreesWithBruteForce) {
  checkPredicate(
      [](Rng& rng, const Cone& cone, std::function<bool()>& pred, SegmentHit& hit, PointHit&) {
        const Vec3 p = nearCone(rng, cone);
        const Vec3 n = randomUnit(rng);
        pred = [=] { return coneIntersectsPlane(cone, p, n); };
        const D3 P = d3(p), N = d3(n);
        hit = [=](const D3& o, const D3& d, double t0, double t1) {
          const double f0 = dotd(o - P, N), f1 = dotd(o + d * t1 - P, N), fa = dotd(o + d * t0 - P, N);
          return (fa <= 0) != (f1 <= 0) || f0 == 0;
        };
      },
      "plane");
}

TEST(ConeHit, KnownCases) {
  Cone cone;
  cone.axis = {0, 0, 1};
  cone.spread = 0.5f;  // radius 0.5 t
  cone.tMax = 10;
  EXPECT_TRUE(coneIntersectsSphere(cone, {0, 0, 5}, 0.1f));
  EXPECT_TRUE(coneIntersectsSphere(cone, {2.6f, 0, 5}, 0.2f));   // rim radius 2.5 at z = 5
  EXPECT_FALSE(coneIntersectsSphere(cone, {3.2f, 0, 5}, 0.2f));  // distance to the side ~0.27
  EXPECT_FALSE(coneIntersectsSphere(cone, {0, 0, 10.5f}, 0.4f));  // beyond tMax
  EXPECT_TRUE(coneIntersectsSphere(cone, {0, 0, -0.3f}, 0.4f));   // contains the apex
  EXPECT_FALSE(coneIntersectsSphere(cone, {0, 0, -0.5f}, 0.4f));  // behind the apex
  // A triangle around the axis at z = 3, one wholly outside the rim, one crossing the rim.
  EXPECT_TRUE(coneIntersectsTriangle(cone, {-5, -5, 3}, {5, -5, 3}, {0, 5, 3}));
  EXPECT_FALSE(coneIntersectsTriangle(cone, {2, 2, 3}, {4, 2, 3}, {2, 4, 3}));
  EXPECT_TRUE(coneIntersectsTriangle(cone, {1, 0, 3}, {4, 0, 3}, {1, 1, 3}));
  EXPECT_FALSE(coneIntersectsTriangle(cone, {-5, -5, -3}, {5, -5, -3}, {0, 5, -3}));  // behind the apex
  EXPECT_FALSE(coneIntersectsTriangle(cone, {-5, -5, 11}, {5, -5, 11}, {0, 5, 11}));  // beyond tMax
  // Straddling the apex plane: the part in front crosses the cone.
  EXPECT_TRUE(coneIntersectsTriangle(cone, {-1, 0.5f, -2}, {1, 0.5f, -2}, {0, 0.5f, 4}));
  // Degenerate triangles behave as points / segments, without NaN.
  EXPECT_TRUE(coneIntersectsTriangle(cone, {0, 0, 3}, {0, 0, 3}, {0, 0, 3}));
  EXPECT_FALSE(coneIntersectsTriangle(cone, {3, 3, 3}, {3, 3, 3}, {3, 3, 3}));
  EXPECT_TRUE(coneIntersectsTriangle(cone, {-5, 0, 3}, {5, 0, 3}, {0, 0, 3}));  // collinear, through the axis
  EXPECT_FALSE(coneIntersectsTriangle(cone, {NAN, 0, 3}, {1, 0, 3}, {0, 1, 3}));
  EXPECT_TRUE(coneIntersectsPlane(cone, {0, 0, 4}, {0, 0, 1}));
  EXPECT_FALSE(coneIntersectsPlane(cone, {0, 0, 12}, {0, 0, 1}));
  EXPECT_TRUE(coneIntersectsPlane(cone, {3, 0, 0}, {1, 0, 0}));   // x = 3: the rim reaches it at z = 6
  EXPECT_TRUE(coneIntersectsPlane(cone, {3, 0, 0}, {-1, 0, 0}));  // either orientation
  EXPECT_FALSE(coneIntersectsPlane(cone, {6, 0, 0}, {1, 0, 0}));  // rim radius at tMax is 5
  cone.tMax = INFINITY;
  EXPECT_TRUE(coneIntersectsPlane(cone, {6, 0, 0}, {1, 0, 0}));
  EXPECT_FALSE(coneIntersectsPlane(cone, {0, 0, -1}, {0, 0, 1}));  // behind the apex
}
