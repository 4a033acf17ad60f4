// The colour cone buffer (issue 5): depth test (nearer wins, in either drawing order, also across intersecting
// triangles), exact per-pixel depth of triangles, spheres and planes, watertight shared edges, and the Phong-lobe
// weights (they sum to the lobe's mass inside the aperture and follow the lobe's shape).
#include <gtest/gtest.h>

#include "accel/ray_accel.h"
#include "cone/surface_buffer.h"
#include "core/rng.h"

using namespace ct;

namespace {

/// A cone from the origin looking down -z with half-angle 30 degrees.
Cone downCone() {
  Cone c;
  c.origin = {0, 0, 0};
  c.axis = {0, 0, -1};
  c.spread = std::tan(30.0f * kPi / 180.0f);
  c.tMin = 1e-4f;
  return c;
}

/// Unit world direction of pixel (i, j) and the distance along it of the triangle's plane (or -1).
double rayTriangleT(const Vec3& o, const Vec3& d, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = cross(b - a, c - a);
  const double den = dot(n, d);
  if (den == 0) return -1;
  return dot(n, a - o) / den;
}

constexpr SurfaceItem kTri{0, 0};

}  // namespace

TEST(SurfaceBuffer, NearerQuadWinsInEitherOrder) {
  for (int order = 0; order < 2; ++order) {
    SurfaceBuffer b(32);
    b.reset(downCone());
    // Two large quads (two triangles each) at z = -2 (near, id 0/1) and z = -5 (far), covering the whole view.
    auto drawQuad = [&](float z, uint32_t geom) {
      const Vec3 p0{-10, -10, z}, p1{10, -10, z}, p2{10, 10, z}, p3{-10, 10, z};
      b.drawTriangle(p0, p1, p2, {geom, 0});
      b.drawTriangle(p0, p2, p3, {geom, 1});
    };
    if (order == 0) {
      drawQuad(-2, 7);
      drawQuad(-5, 9);
    } else {
      drawQuad(-5, 9);
      drawQuad(-2, 7);
    }
    for (int j = 0; j < 32; ++j)
      for (int i = b.discBegin(j); i < b.discEnd(j); ++i) {
        ASSERT_NE(b.itemAt(i, j), SurfaceBuffer::kBackground) << "gap at " << i << "," << j;  // watertight
        EXPECT_EQ(b.item(b.itemAt(i, j)).object, 7u);
        EXPECT_NEAR(b.depthAt(i, j), 2.0f, 2e-6f);  // axial depth of the plane z = -2
        const Vec3 p = b.pointAt(i, j);
        EXPECT_NEAR(p.z, -2.0f, 2e-6f);
      }
    // Outside the disc nothing is drawn.
    EXPECT_EQ(b.itemAt(0, 0), SurfaceBuffer::kBackground);
    EXPECT_EQ(b.coveredPixels(), b.discPixels());
  }
}

// Two triangles that cross each other in depth: each pixel shows the one whose plane is nearer along that
// pixel's ray; both are seen (the intersection line runs through the view).
TEST(SurfaceBuffer, IntersectingTrianglesResolvePerPixel) {
  SurfaceBuffer b(64);
  const Cone cone = downCone();
  b.reset(cone);
  const Vec3 a0{-6, -6, -2}, a1{6, -6, -6}, a2{0, 8, -4};  // tilted along x
  const Vec3 b0{-6, -6, -6}, b1{6, -6, -2}, b2{0, 8, -4};  // tilted the other way
  b.drawTriangle(a0, a1, a2, {1, 0});
  b.drawTriangle(b0, b1, b2, {2, 0});
  int seen1 = 0, seen2 = 0, checked = 0;
  for (int j = 0; j < 64; ++j)
    for (int i = b.discBegin(j); i < b.discEnd(j); ++i) {
      if (b.itemAt(i, j) == SurfaceBuffer::kBackground) continue;
      const Vec3 d = b.view().pixelDirectionWorld(i, j);
      const double ta = rayTriangleT(cone.origin, d, a0, a1, a2), tb = rayTriangleT(cone.origin, d, b0, b1, b2);
      if (std::fabs(ta - tb) < 1e-3 * ta) continue;  // on the intersection line
      const uint32_t g = b.item(b.itemAt(i, j)).object;
      EXPECT_EQ(g, ta < tb ? 1u : 2u) << i << "," << j;
      const double t = g == 1 ? ta : tb;
      EXPECT_NEAR(length(b.pointAt(i, j) - cone.origin), t, 1e-5 * t);
      ++checked;
      (g == 1 ? seen1 : seen2)++;
    }
  EXPECT_GT(seen1, 200);
  EXPECT_GT(seen2, 200);
  EXPECT_GT(checked, 1000);
}

// A sphere in front of a plane: its pixels carry the exact near root, the plane the rest, at its exact depth.
TEST(SurfaceBuffer, SphereInFrontOfPlaneWithExactDepths) {
  SurfaceBuffer b(48);
  const Cone cone = downCone();
  b.reset(cone);
  const Vec3 c{0.3f, -0.2f, -3};
  const float r = 0.6f;
  b.drawPlane({0, 0, -6}, normalize(Vec3{0, 0.3f, 1}), {0, 0});
  b.drawSphere(c, r, {1, 0});
  int sphere = 0, plane = 0;
  for (int j = 0; j < 48; ++j)
    for (int i = b.discBegin(j); i < b.discEnd(j); ++i) {
      const Vec3 d = b.view().pixelDirectionWorld(i, j);
      const double ts = intersectSphere(cone.origin, d, c, r, 0, INFINITY);
      ASSERT_NE(b.itemAt(i, j), SurfaceBuffer::kBackground);
      const SurfaceItem& it = b.item(b.itemAt(i, j));
      if (ts > 0) {
        EXPECT_EQ(it.object, 1u) << i << "," << j;
        EXPECT_NEAR(length(b.pointAt(i, j) - c), r, 1e-5);
        ++sphere;
      } else {
        EXPECT_EQ(it.object, 0u) << i << "," << j;
        ++plane;
      }
    }
  EXPECT_GT(sphere, 100);
  EXPECT_GT(plane, 500);
}

// Lobe weights sum to the exact mass inside the aperture, 1 - cos^(e+1)(a), and follow the lobe's shape: the
// scale applied to the point-sampled weights (pixel solid angle times the lobe's density) is close to 1.
TEST(SurfaceBuffer, LobeWeightsSumToTheMassInsideTheAperture) {
  for (double e : {3.0, 40.0, 1000.0})
    for (int n : {16, 64}) {
      const double a = std::min(std::acos(std::pow(0.01, 1.0 / (e + 1))), 65.0 * kPiD / 180.0);
      const double h = std::tan(a);
      std::vector<float> w(size_t(n) * n);
      const double mass = phongLobeWeights(n, h, e, w.data());
      EXPECT_NEAR(mass, 1 - std::pow(std::cos(a), e + 1), 1e-9);
      double sum = 0;
      for (float x : w) sum += x;
      EXPECT_NEAR(sum, mass, 1e-5) << "e " << e << " N " << n;
      // Shape: the centre-pixel weight against the lobe's density times its solid angle.
      Cone c;
      c.spread = float(h);
      const ConeView v(c, n);
      const int k = n / 2;
      const double x = v.pixelCenter(k), y = v.pixelCenter(k);
      const double cosT = 1 / std::sqrt(1 + 4 * h * h * (x * x + y * y));
      const double raw = v.pixelSolidAngle(k, k) * (e + 1) / (2 * kPiD) * std::pow(cosT, e);
      EXPECT_NEAR(w[size_t(k) * n + k] / raw, 1.0, n == 64 ? 0.01 : 0.05) << "e " << e << " N " << n;
      EXPECT_EQ(w[0], 0.0f);  // corner: outside the disc
    }
}

// The per-distance layout gives every disc pixel the direct formula's weight (pixel solid angle times the lobe's
// density, scaled to the exact mass), for even and odd N and the spreads and exponents secondary cones use.
TEST(SurfaceBuffer, LobeLayoutMatchesThePerPixelFormula) {
  for (int n : {8, 15, 16, 32})
    for (double e : {2.5, 37.3, 800.0}) {
      const double h = std::tan(std::min(std::acos(std::pow(0.01, 1.0 / (e + 1))), 65.0 * kPiD / 180.0));
      PhongLobeLayout layout(n);
      std::vector<float> w(size_t(n) * n, -1.0f);
      const double mass = layout.fill(h, e, w.data());
      Cone c;
      c.spread = float(h);
      const ConeView v(c, n);
      std::vector<double> raw(size_t(n) * n, 0.0);
      double sum = 0;
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          if (!v.inDisc(i, j)) continue;
          // Direct: (2h/N)^2 / (1 + r2)^(3/2) (the pixel's solid angle at its centre) x (e+1)/(2 pi) cos^e.
          const double x = v.pixelCenter(i), y = v.pixelCenter(j);
          const double r2 = 4 * h * h * (x * x + y * y);
          const double sa = std::pow(2 * h / n, 2) / std::pow(1 + r2, 1.5);
          raw[size_t(j) * n + i] = sa * (e + 1) / (2 * kPiD) * std::pow(1 + r2, -0.5 * e);
          sum += raw[size_t(j) * n + i];
        }
      EXPECT_NEAR(mass, -std::expm1(-0.5 * (e + 1) * std::log1p(h * h)), 1e-12);
      for (int p = 0; p < n * n; ++p) {
        const double expect = raw[p] * mass / sum;
        EXPECT_NEAR(w[p], expect, 2e-6 * expect + 1e-12) << "N " << n << " e " << e << " pixel " << p;
      }
    }
}

// Every pixel that shows an item lies in its row's covered span (the reflection tracer visits only those spans and
// gives the rest to the background); rows that show nothing have an empty span.
TEST(SurfaceBuffer, CoveredSpansHoldEveryCoveredPixel) {
  SurfaceBuffer b(32);
  Cone cone;
  cone.origin = {0, 0, 0};
  cone.axis = {0, 0, -1};
  cone.spread = 0.6f;
  b.reset(cone);
  b.drawSphere({0.4f, 0.3f, -4}, 0.5f, {0, 0});
  b.drawTriangle({-1, -1.2f, -3}, {0.2f, -1.5f, -3.5f}, {-0.5f, -0.4f, -2.5f}, {1, 0});
  int covered = 0, emptyRows = 0;
  for (int j = 0; j < 32; ++j) {
    emptyRows += b.coveredBegin(j) >= b.coveredEnd(j);
    for (int i = 0; i < 32; ++i) {
      if (b.itemAt(i, j) == SurfaceBuffer::kBackground) continue;
      ++covered;
      EXPECT_GE(i, b.coveredBegin(j)) << i << "," << j;
      EXPECT_LT(i, b.coveredEnd(j)) << i << "," << j;
    }
  }
  EXPECT_GT(covered, 50);
  EXPECT_GT(emptyRows, 2);
  b.reset(cone);
  for (int j = 0; j < 32; ++j) EXPECT_GE(b.coveredBegin(j), b.coveredEnd(j));
}

// A light's outline gets area shares: the covered solid angle (full pixels plus the partial shares) matches the
// cap's 2 pi (1 - cos a) for lights from 0.6 to 4 pixels in radius at any sub-pixel position, where point sampling
// the outline errs by up to a pixel ring. Tolerances (the ramp is exact on average, not per position: a cap of a
// pixel or two is no straight edge across each pixel): 12 % at 0.6 px, 5 % at 1.3, 2 % at 2, 1 % at 4 (measured
// means 3.8, 1.4, 0.7, 0.12 %; point sampling 19, 12, 6, 1.3 %, checked to be worse on average).
TEST(SurfaceBuffer, LightOutlineSharesMatchTheCapSolidAngle) {
  const int n = 32;
  Cone cone;
  cone.origin = {0, 0, 0};
  cone.axis = {0, 0, -1};
  cone.spread = 0.5f;
  SurfaceBuffer b(n);
  const double pixelAngle = 2 * 0.5 / n;  // near the axis
  for (double radiusPx : {0.6, 1.3, 2.0, 4.0}) {
    double sumAA = 0, sumPoint = 0;
    int cases = 0;
    for (int s = 0; s < 9; ++s) {
      const float d = 10;
      const float ox = float((s % 3) * 0.37 * pixelAngle * d), oy = float((s / 3) * 0.29 * pixelAngle * d);
      const Vec3 c{0.1f + ox, -0.05f + oy, -d};
      const float r = float(radiusPx * pixelAngle * length(c));
      const double cap = 2 * kPiD * (1 - std::sqrt(1 - double(r) * r / dot(c, c)));
      double aa = 0, point = 0;
      b.reset(cone);
      b.drawLight(c, r, SurfaceItem::ofLight(0));
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          if (b.itemAt(i, j) != SurfaceBuffer::kBackground) aa += b.view().pixelSolidAngle(i, j);
      for (const SurfaceBuffer::Partial& p : b.partials()) {
        EXPECT_GT(p.share, 0.0f);
        EXPECT_LT(p.share, 1.0f);
        EXPECT_EQ(b.itemAt(int(p.pixel % n), int(p.pixel / n)), SurfaceBuffer::kBackground);
        aa += p.share * b.view().pixelSolidAngle(int(p.pixel % n), int(p.pixel / n));
      }
      b.reset(cone);
      b.drawSphere(c, r, SurfaceItem::ofLight(0));
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          if (b.itemAt(i, j) != SurfaceBuffer::kBackground) point += b.view().pixelSolidAngle(i, j);
      const double tol = radiusPx < 1 ? 0.12 : radiusPx < 2 ? 0.05 : radiusPx < 4 ? 0.02 : 0.01;
      EXPECT_NEAR(aa / cap, 1.0, tol) << "radius " << radiusPx << " px, case " << s;
      sumAA += std::fabs(aa / cap - 1);
      sumPoint += std::fabs(point / cap - 1);
      ++cases;
    }
    std::printf("light of %.1f px: mean |rel error| area shares %.4f, point sampled %.4f\n", radiusPx,
                sumAA / cases, sumPoint / cases);
    EXPECT_LT(sumAA, sumPoint) << "radius " << radiusPx;
  }
}
