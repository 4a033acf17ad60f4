#include <gtest/gtest.h>

#include <vector>

#include "cone/cone_buffer.h"
#include "core/rng.h"
#include "scene/procedural.h"
#include "cap_reference.h"

using namespace ct;
using namespace ct::test;

namespace {

// ---------------------------------------------------------------------------------------------------------
// Exact references.

// ---------------------------------------------------------------------------------------------------------
// Meshes with shared vertices.

struct TriMesh {
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> tri;
};

/// The library's icosphere (shared vertices, every vertex on the sphere) in the test's mesh form.
TriMesh icosphere(const Vec3& centre, float radius, int levels) {
  const ct::Mesh ico = makeIcosphere(centre, radius, levels);
  TriMesh m;
  m.v = ico.positions;
  for (const auto& t : ico.triangles) m.tri.push_back({int(t[0]), int(t[1]), int(t[2])});
  return m;
}

void drawMesh(ConeBuffer& buf, const TriMesh& m, int skip = -1) {
  for (size_t k = 0; k < m.tri.size(); ++k)
    if (int(k) != skip) buf.drawTriangle(m.v[m.tri[k][0]], m.v[m.tri[k][1]], m.v[m.tri[k][2]]);
}

// ---------------------------------------------------------------------------------------------------------
// Per-pixel ray casting in the cone frame: the ray through a pixel centre is lambda * w, w = (2hX, 2hY, 1),
// so lambda is the axial depth.

bool rayHitsTriangle(const Vec3d& w, const Vec3d& a, const Vec3d& b, const Vec3d& c, double zNear, double zFar) {
  auto sub = [](const Vec3d& p, const Vec3d& q) { return Vec3d{p.x - q.x, p.y - q.y, p.z - q.z}; };
  auto crs = [](const Vec3d& p, const Vec3d& q) {
    return Vec3d{p.y * q.z - p.z * q.y, p.z * q.x - p.x * q.z, p.x * q.y - p.y * q.x};
  };
  const Vec3d e1 = sub(b, a), e2 = sub(c, a), pv = crs(w, e2);
  const double det = dot(e1, pv);
  if (det == 0) return false;
  const Vec3d tv{-a.x, -a.y, -a.z};
  const double u = dot(tv, pv) / det;
  if (u < 0 || u > 1) return false;
  const Vec3d qv = crs(tv, e1);
  const double v = dot(w, qv) / det;
  if (v < 0 || u + v > 1) return false;
  const double t = dot(e2, qv) / det;
  return t >= zNear && t <= zFar;
}

int countMismatches(const ConeBuffer& buf, const std::function<bool(const Vec3d& w)>& reference) {
  int bad = 0;
  const int n = buf.resolution();
  for (int j = 0; j < n; ++j)
    for (int i = buf.discBegin(j); i < buf.discEnd(j); ++i)
      bad += buf.isCovered(i, j) != reference(buf.view().pixelDirection(i, j));
  return bad;
}

Vec3 randomUnit(Rng& rng) {
  for (;;) {
    const Vec3 v{2 * rng.nextFloat() - 1, 2 * rng.nextFloat() - 1, 2 * rng.nextFloat() - 1};
    const float l = length(v);
    if (l > 0.1f && l <= 1) return v / l;
  }
}

Cone randomCone(Rng& rng) {
  Cone k;
  k.origin = {4 * rng.nextFloat() - 2, 4 * rng.nextFloat() - 2, 4 * rng.nextFloat() - 2};
  k.axis = randomUnit(rng);
  k.spread = 0.05f + 0.9f * rng.nextFloat();
  k.tMax = 1 + 4 * rng.nextFloat();
  return k;
}

// Scene of the sphere-occluder tests: light (0, 4, 0) radius 1, occluder (0, 1.6, 0) radius 0.65, shading
// points on y = 0 over [-2, 2]^2 (lit at the corners, penumbra, umbra at the centre).
const Vec3 kLight{0, 4, 0};
constexpr float kLightR = 1.0f;
const Vec3 kOcc{0, 1.6f, 0};
constexpr float kOccR = 0.65f;

std::vector<Vec3> gridPoints(int n) {
  std::vector<Vec3> pts;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) pts.push_back({-2.0f + 4.0f * a / (n - 1), 0, -2.0f + 4.0f * b / (n - 1)});
  return pts;
}

struct ErrorStats {
  double mean = 0, max = 0;
};

ErrorStats sphereOccluderErrors(int resolution, const std::vector<Vec3>& pts, const std::vector<double>& exact,
                                const TriMesh* mesh = nullptr) {
  ConeBuffer buf(resolution);
  ErrorStats e;
  for (size_t k = 0; k < pts.size(); ++k) {
    buf.reset(Cone::toSphere(pts[k], kLight, kLightR));
    if (mesh) drawMesh(buf, *mesh);
    else buf.drawSphere(kOcc, kOccR);
    const double err = std::fabs(buf.visibleFraction() - exact[k]);
    e.mean += err / pts.size();
    e.max = std::max(e.max, err);
  }
  return e;
}

std::vector<double> exactGrid(const std::vector<Vec3>& pts) {
  std::vector<double> ex;
  for (const Vec3& p : pts) ex.push_back(exactVisible(p, kLight, kLightR, {{kOcc, kOccR}}));
  return ex;
}

}  // namespace

TEST(ConeBuffer, CapOverlapReferenceIsRight) {
  // Concentric caps: the smaller cap; disjoint caps: zero; a half-plane-like check by symmetry.
  EXPECT_NEAR(capOverlapReference(0.3, 0.2, 0), capSolidAngle(0.2), 1e-5);  // a step: midpoint error
  EXPECT_NEAR(capOverlapReference(0.3, 0.2, 0.51), 0, 1e-12);
  EXPECT_NEAR(capOverlapReference(0.3, kPiD / 2, kPiD / 2), capSolidAngle(0.3) / 2, 1e-5);
}

TEST(ConeBuffer, EmptyIsExactlyZeroAndFullIsExactlyOne) {
  ConeBuffer buf(64);
  buf.reset(Cone::toSphere({0, 0, 0}, {0, 0, 5}, 1));
  EXPECT_EQ(buf.blockedFraction(), 0.0);
  EXPECT_EQ(buf.visibleFraction(), 1.0);
  EXPECT_FALSE(buf.isFull());
  EXPECT_TRUE(buf.drawTriangle({-100, -100, 2}, {100, -100, 2}, {0, 100, 2}));
  EXPECT_TRUE(buf.isFull());
  EXPECT_EQ(buf.blockedFraction(), 1.0);
  EXPECT_EQ(buf.visibleFraction(), 0.0);
  EXPECT_EQ(buf.coveredPixels(), buf.lightPixels());
  EXPECT_FALSE(buf.drawSphere({0, 0, 3}, 0.5f));  // full: nothing changes
  buf.reset(Cone::toSphere({0, 0, 0}, {0, 0, 5}, 1));
  EXPECT_EQ(buf.coveredPixels(), 0);
  EXPECT_EQ(buf.blockedFraction(), 0.0);
}

TEST(ConeBuffer, SphereOccluderMatchesExactCapOverlap) {
  const auto pts = gridPoints(11);
  const auto exact = exactGrid(pts);
  int lit = 0, umbra = 0;
  for (double v : exact) {
    lit += v > 0.999;
    umbra += v < 0.001;
  }
  ASSERT_GT(lit, 3);  // the grid spans lit, penumbra and umbra
  ASSERT_GT(umbra, 3);
  const ErrorStats e64 = sphereOccluderErrors(64, pts, exact), e128 = sphereOccluderErrors(128, pts, exact);
  std::printf("sphere occluder |visible - exact|: N=64 mean %.5f max %.5f, N=128 mean %.5f max %.5f\n", e64.mean,
              e64.max, e128.mean, e128.max);
  // Tolerances (measured: N=64 mean 4.9e-4 max 2.0e-3; N=128 mean 1.7e-4 max 6.5e-4).
  EXPECT_LT(e64.mean, 0.0012);
  EXPECT_LT(e64.max, 0.004);
  EXPECT_LT(e128.mean, 0.0005);
  EXPECT_LT(e128.max, 0.0015);
}

TEST(ConeBuffer, ErrorFallsAsTheBufferGrows) {
  const auto pts = gridPoints(15);
  const auto exact = exactGrid(pts);
  double prev = 1;
  for (int n : {16, 32, 64, 128}) {
    const ErrorStats e = sphereOccluderErrors(n, pts, exact);
    std::printf("N=%3d mean abs error %.5f max %.5f\n", n, e.mean, e.max);
    EXPECT_LT(e.mean, 0.75 * prev) << "N = " << n;
    prev = e.mean;
  }
}

TEST(ConeBuffer, TessellatedSphereMatchesExact) {
  const TriMesh ico = icosphere(kOcc, kOccR, 4);
  ASSERT_GE(ico.tri.size(), 5000u);
  const auto pts = gridPoints(7);
  const auto exact = exactGrid(pts);
  const ErrorStats e = sphereOccluderErrors(64, pts, exact, &ico);
  std::printf("icosphere (%zu triangles) N=64: mean %.5f max %.5f\n", ico.tri.size(), e.mean, e.max);
  EXPECT_LT(e.mean, 0.0012);  // measured 4.5e-4
  EXPECT_LT(e.max, 0.004);    // measured 2.1e-3
}

TEST(ConeBuffer, TwoDisjointOccludersAddUp) {
  const Vec3 x{0, 0, 0}, light{0, 5, 0};
  const float R = 1.2f;
  const std::vector<std::pair<Vec3, float>> occ = {{{-0.35f, 2, 0.05f}, 0.25f}, {{0.3f, 2.5f, -0.1f}, 0.2f}};
  const double exact = exactVisible(x, light, R, occ);
  ASSERT_LT(exact, 0.8);
  const TriMesh m0 = icosphere(occ[0].first, occ[0].second, 3), m1 = icosphere(occ[1].first, occ[1].second, 3);
  for (int n : {64, 128}) {
    ConeBuffer buf(n);
    buf.reset(Cone::toSphere(x, light, R));
    buf.drawSphere(occ[0].first, occ[0].second);
    buf.drawSphere(occ[1].first, occ[1].second);
    EXPECT_NEAR(buf.visibleFraction(), exact, n == 64 ? 0.006 : 0.003) << "spheres, N = " << n;
    buf.reset(Cone::toSphere(x, light, R));
    drawMesh(buf, m0);
    drawMesh(buf, m1);
    EXPECT_NEAR(buf.visibleFraction(), exact, n == 64 ? 0.008 : 0.004) << "meshes, N = " << n;
  }
}

TEST(ConeBuffer, WatertightMeshCoversEveryLightPixelExactlyOnce) {
  // A cone with an exactly representable projection: apex 0, axis +z, h = 1/4, mesh near z = 2, where the
  // normalised image coordinate is X = x / (2 h z) = x; vertices on pixel centres land exactly on them.
  const int n = 64;
  Cone cone;
  cone.axis = {0, 0, 1};
  cone.spread = 0.25f;
  cone.tMax = 10;
  for (int variant = 0; variant < 2; ++variant) {
    Rng rng(100 + variant);
    const int cells = 24;
    TriMesh mesh;
    for (int b = 0; b <= cells; ++b)
      for (int a = 0; a <= cells; ++a) {
        // Grid on the centres of every third pixel from -4 to 68; the interior jittered by up to half a
        // pixel in half of the vertices, the others stay exactly on pixel centres.
        float x = ((-4 + 3 * a) + 0.5f) / n - 0.5f, y = ((-4 + 3 * b) + 0.5f) / n - 0.5f, z = 2;
        const bool border = a == 0 || b == 0 || a == cells || b == cells;
        if (!border && rng.nextU32() % 2) {
          x += (rng.nextFloat() - 0.5f) / n;
          y += (rng.nextFloat() - 0.5f) / n;
        }
        if (variant == 1) {  // tilted and wavy in depth: general perspective, same image-space grid
          const float zz = 2 + 0.5f * x + 0.3f * y + 0.05f * std::sin(17 * x);
          x *= zz / 2;
          y *= zz / 2;
          z = zz;
        }
        mesh.v.push_back({x, y, z});
      }
    for (int b = 0; b < cells; ++b)
      for (int a = 0; a < cells; ++a) {
        const int i00 = b * (cells + 1) + a, i10 = i00 + 1, i01 = i00 + cells + 1, i11 = i01 + 1;
        if ((a + b) % 2) {
          mesh.tri.push_back({i00, i10, i11});
          mesh.tri.push_back({i00, i11, i01});
        } else {
          mesh.tri.push_back({i10, i01, i00});  // the other diagonal, clockwise
          mesh.tri.push_back({i10, i11, i01});
        }
      }
    ASSERT_GE(mesh.tri.size(), 1000u);

    // Each triangle alone, counting per pixel.
    ConeBuffer buf(n);
    std::vector<int> count(n * n, 0);
    std::vector<int> own(mesh.tri.size(), 0);
    for (size_t k = 0; k < mesh.tri.size(); ++k) {
      buf.reset(cone);
      drawMesh(buf, {mesh.v, {mesh.tri[k]}});
      own[k] = buf.coveredPixels();
      for (int j = 0; j < n; ++j)
        for (int i = buf.discBegin(j); i < buf.discEnd(j); ++i) count[j * n + i] += buf.isCovered(i, j);
    }
    for (int j = 0; j < n; ++j)
      for (int i = buf.discBegin(j); i < buf.discEnd(j); ++i)
        ASSERT_EQ(count[j * n + i], 1) << "variant " << variant << " pixel " << i << "," << j;

    // All together: exactly zero visible.
    buf.reset(cone);
    drawMesh(buf, mesh);
    EXPECT_TRUE(buf.isFull());
    EXPECT_EQ(buf.visibleFraction(), 0.0);

    // One triangle removed: exactly its own share.
    const int removed = 2 * ((cells / 2) * cells + cells / 2) + 1;  // a triangle near the light's centre
    ASSERT_GT(own[removed], 0);
    buf.reset(cone);
    drawMesh(buf, {mesh.v, {mesh.tri[removed]}});
    const double share = buf.blockedFraction();
    const int sharePixels = buf.coveredPixels();
    buf.reset(cone);
    drawMesh(buf, mesh, removed);
    EXPECT_EQ(buf.coveredPixels(), buf.lightPixels() - sharePixels);
    EXPECT_NEAR(buf.visibleFraction(), share, 1e-12);
  }
}

TEST(ConeBuffer, GroundQuadMatchesInfinitePlaneIncludingThroughTheApex) {
  // Figure 11: a shading point just above a ground quad that extends behind it, the light low on the
  // horizon; the quad passes under and behind the apex and must give the half-plane's coverage.
  const Vec3 light{5, 0.3f, 1};
  for (float height : {0.01f, 0.2f, 1e-3f}) {
    for (int n : {32, 64}) {
      const Vec3 x{0.3f, height, -0.2f};
      ConeBuffer quad(n), plane(n);
      const Cone cone = Cone::toSphere(x, light, 1);
      quad.reset(cone);
      plane.reset(cone);
      const Vec3 q00{-100, 0, -100}, q10{100, 0, -100}, q11{100, 0, 100}, q01{-100, 0, 100};
      quad.drawTriangle(q00, q10, q11);
      quad.drawTriangle(q00, q11, q01);
      plane.drawPlane({0, 0, 0}, {0, 1, 0});
      int differ = 0;
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) differ += quad.isCovered(i, j) != plane.isCovered(i, j);
      EXPECT_LE(differ, 1) << "height " << height << " N " << n;
      EXPECT_NEAR(quad.visibleFraction(), plane.visibleFraction(), 1.5 / plane.lightPixels());
      // Roughly the part of the light below the horizon is blocked (the light's centre is 3.4 degrees up,
      // its radius 11.3 degrees).
      EXPECT_GT(plane.blockedFraction(), 0.15);
      EXPECT_LT(plane.blockedFraction(), 0.45);
      // And both agree with per-pixel ray casting against the quad.
      const ConeView& v = quad.view();
      const Vec3d a = v.toLocal(q00), b = v.toLocal(q10), c = v.toLocal(q11), d = v.toLocal(q01);
      EXPECT_LE(countMismatches(quad, [&](const Vec3d& w) {
                  return rayHitsTriangle(w, a, b, c, v.zNear(), v.zFar()) ||
                         rayHitsTriangle(w, a, c, d, v.zNear(), v.zFar());
                }),
                1);
    }
  }
  // Exactly through the apex: the plane projects to a line and covers (next to) nothing.
  ConeBuffer quad(64), plane(64);
  const Cone cone = Cone::toSphere({0, 0, 0}, light, 1);
  quad.reset(cone);
  plane.reset(cone);
  quad.drawTriangle({-100, 0, -100}, {100, 0, -100}, {100, 0, 100});
  quad.drawTriangle({-100, 0, -100}, {100, 0, 100}, {-100, 0, 100});
  EXPECT_FALSE(plane.drawPlane({0, 0, 0}, {0, 1, 0}));
  EXPECT_LE(quad.coveredPixels(), 64);
  EXPECT_LT(quad.blockedFraction(), 0.02);
}

TEST(ConeBuffer, RandomTrianglesMatchPerPixelRayCasting) {
  Rng rng(21);
  int mismatches = 0, covered = 0, crossingNear = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Cone cone = randomCone(rng);
    ConeBuffer buf(trial % 2 ? 64 : 100);  // 100: two words per row
    buf.reset(cone);
    const Frame f = Frame::fromZ(cone.axis);
    // Triangles around the cone, some straddling the apex plane, some huge, some beyond tMax.
    const float scale = trial % 10 == 0 ? 1000.0f : 1.5f;
    Vec3 p[3];
    for (auto& q : p) {
      const float t = -1 + (cone.tMax + 2) * rng.nextFloat();
      q = cone.origin + cone.axis * t +
          (f.s * (2 * rng.nextFloat() - 1) + f.t * (2 * rng.nextFloat() - 1)) * (scale * cone.spread * (0.3f + t));
    }
    buf.drawTriangle(p[0], p[1], p[2]);
    const ConeView& v = buf.view();
    const Vec3d a = v.toLocal(p[0]), b = v.toLocal(p[1]), c = v.toLocal(p[2]);
    crossingNear += (a.z < 0) + (b.z < 0) + (c.z < 0) == 1 || (a.z < 0) + (b.z < 0) + (c.z < 0) == 2;
    mismatches += countMismatches(buf, [&](const Vec3d& w) { return rayHitsTriangle(w, a, b, c, v.zNear(), v.zFar()); });
    covered += buf.coveredPixels();
  }
  EXPECT_GT(crossingNear, 50);
  EXPECT_GT(covered, 100000);
  EXPECT_LE(mismatches, 3);  // only pixel centres within 2^-16 pixel of an edge may differ
}

TEST(ConeBuffer, RandomSpheresMatchPerPixelRayCasting) {
  Rng rng(23);
  int mismatches = 0, covered = 0, wide = 0;
  for (int trial = 0; trial < 400; ++trial) {
    Cone cone = randomCone(rng);
    cone.tMax = 1000;
    ConeBuffer buf(64);
    buf.reset(cone);
    const Frame f = Frame::fromZ(cone.axis);
    // Centres near the cone, radii up to close to the apex distance (hyperbolic outlines when the sphere
    // reaches behind the apex plane).
    const float t = -0.5f + 3 * rng.nextFloat();
    const Vec3 c = cone.origin + cone.axis * t +
                   (f.s * (2 * rng.nextFloat() - 1) + f.t * (2 * rng.nextFloat() - 1)) * (2 * cone.spread * std::fabs(t));
    const float dist = length(c - cone.origin);
    const float r = dist * (trial % 4 == 0 ? 0.9f + 0.099f * rng.nextFloat() : 0.8f * rng.nextFloat());
    buf.drawSphere(c, r);
    const Vec3d m = buf.view().toLocal(c);
    wide += m.z < r;
    mismatches += countMismatches(buf, [&](const Vec3d& w) {
      const double b = dot(w, m), ww = dot(w, w), k = dot(m, m) - double(r) * r;
      return b > 0 && b * b - k * ww >= 0;
    });
    covered += buf.coveredPixels();
  }
  EXPECT_GT(wide, 20);
  EXPECT_GT(covered, 50000);
  EXPECT_LE(mismatches, 2);
}

// Issue 12: a sphere round the apex blocks only the directions whose exit from it lies before the cone's end
// (a sky dome round the receiver and the light blocks nothing; before the fix the whole light was covered).
TEST(ConeBuffer, EnclosingSpheresBlockOnlyWallsBeforeTheLight) {
  Rng rng(37);
  int mismatches = 0, covered = 0, partial = 0, empty = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Cone cone = randomCone(rng);
    cone.tMax = 0.5f + 4 * rng.nextFloat();
    ConeBuffer buf(64);
    buf.reset(cone);
    const Frame f = Frame::fromZ(cone.axis);
    // Centres around the apex; radii from just enclosing it to far beyond the cone's end.
    const Vec3 c = cone.origin + (f.s * (2 * rng.nextFloat() - 1) + f.t * (2 * rng.nextFloat() - 1) +
                                  cone.axis * (2 * rng.nextFloat() - 1)) * cone.tMax;
    const float dist = length(c - cone.origin);
    const float r = dist * 1.001f + (0.05f + 2 * rng.nextFloat()) * cone.tMax;
    buf.drawSphere(c, r);
    const ConeView& v = buf.view();
    const Vec3d m = v.toLocal(c);
    mismatches += countMismatches(buf, [&](const Vec3d& w) {
      const double b = dot(w, m), ww = dot(w, w), k = dot(m, m) - double(r) * r;
      const double exitDepth = (b + std::sqrt(b * b - k * ww)) / ww;  // w.z = 1: the ray parameter is the depth
      return exitDepth >= v.zNear() && exitDepth <= v.zFar();
    });
    const int n = buf.coveredPixels();
    covered += n;
    partial += n > 0 && !buf.isFull();
    empty += n == 0;
  }
  EXPECT_GT(partial, 20);
  EXPECT_GT(empty, 20);
  EXPECT_GT(covered, 20000);
  EXPECT_LE(mismatches, 2);
}

TEST(ConeBuffer, RandomPlanesMatchPerPixelRayCasting) {
  Rng rng(29);
  int mismatches = 0, covered = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Cone cone = randomCone(rng);
    ConeBuffer buf(64);
    buf.reset(cone);
    const Vec3 p = cone.origin + cone.axis * (cone.tMax * (1.2f * rng.nextFloat() - 0.1f)) + randomUnit(rng) * 0.3f;
    const Vec3 nrm = randomUnit(rng);
    buf.drawPlane(p, nrm);
    const ConeView& v = buf.view();
    const Vec3d pl = v.toLocal(p), nl = v.dirToLocal(nrm);
    mismatches += countMismatches(buf, [&](const Vec3d& w) {
      const double lambda = dot(nl, pl) / dot(nl, w);
      return lambda >= v.zNear() && lambda <= v.zFar();
    });
    covered += buf.coveredPixels();
  }
  EXPECT_GT(covered, 50000);
  EXPECT_LE(mismatches, 2);
}

TEST(ConeBuffer, TrianglesThatMustDrawNothing) {
  ConeBuffer buf(64);
  Cone cone;
  cone.axis = {0, 0, 1};
  cone.spread = 0.3f;
  cone.tMax = 5;
  buf.reset(cone);
  EXPECT_FALSE(buf.drawTriangle({-10, -10, -1}, {10, -10, -1}, {0, 10, -1}));    // wholly behind the apex
  EXPECT_FALSE(buf.drawTriangle({-10, -10, 6}, {10, -10, 6}, {0, 10, 7}));       // beyond tMax
  EXPECT_FALSE(buf.drawTriangle({-1, -1, 2}, {1, 1, 2}, {2, 2, 2}));             // collinear
  EXPECT_FALSE(buf.drawTriangle({0.1f, 0, 2}, {0.1f, 0, 2}, {0.1f, 0, 2}));      // a point
  EXPECT_FALSE(buf.drawTriangle({0, 0, 1}, {0, 0, 3}, {0, 0.0f, 4}));           // along the axis: a point
  EXPECT_FALSE(buf.drawTriangle({NAN, 0, 2}, {1, 0, 2}, {0, 1, 2}));             // NaN input
  EXPECT_FALSE(buf.drawTriangle({INFINITY, 0, 2}, {1, 0, 2}, {0, 1, 2}));
  EXPECT_FALSE(buf.drawTriangle({5, 5, 2}, {6, 5, 2}, {5, 6, 2}));               // outside the view
  EXPECT_EQ(buf.coveredPixels(), 0);
  EXPECT_EQ(buf.blockedFraction(), 0.0);
  // Huge triangle through the apex region, partly behind: covers the upper half-plane y > 0 at z >= zNear.
  EXPECT_TRUE(buf.drawTriangle({-1e6f, 1e-3f, -1e6f}, {1e6f, 1e-3f, -1e6f}, {0, 1e-3f, 1e6f}));
  EXPECT_GT(buf.blockedFraction(), 0.3);
  EXPECT_LT(buf.blockedFraction(), 0.7);
  // Crossing the far plane: only the part nearer than tMax.
  buf.reset(cone);
  EXPECT_TRUE(buf.drawTriangle({-10, -1, 4}, {10, -1, 4}, {0, 1, 6}));
  EXPECT_FALSE(buf.isFull());
  EXPECT_TRUE(std::isfinite(buf.blockedFraction()));
}

// A triangle with two corners at one place has no area: it draws nothing wherever it lies, also when a clip plane
// (near, far, a side) cuts it, since both of its edges to the third corner are cut at the same points. The mesh
// topology leaves such triangles out on that ground.
TEST(ConeBuffer, TrianglesWithTwoCornersAtOnePlaceDrawNothingEvenWhenClipped) {
  Rng rng(17);
  ConeBuffer buf(64);
  int clipped = 0;
  for (int k = 0; k < 4000; ++k) {
    Cone cone;
    cone.axis = {0, 0, 1};
    cone.spread = 0.2f + rng.nextFloat();
    cone.tMin = 0.1f;
    cone.tMax = 3;
    buf.reset(cone);
    const auto point = [&] {
      return Vec3{4 * rng.nextFloat() - 2, 4 * rng.nextFloat() - 2, 4 * rng.nextFloat() - 0.5f};
    };
    const Vec3 a = point(), b = point();
    const uint32_t codes = buf.clipVolume().outcode(buf.view().toLocal(a)) |
                           buf.clipVolume().outcode(buf.view().toLocal(b));
    clipped += codes != 0;
    // The repeated corner first, second or third; every other time at x = -0 once and x = +0 once.
    const Vec3 a0 = k % 2 ? Vec3{-0.0f, a.y, a.z} : a, twin = k % 2 ? Vec3{0.0f, a.y, a.z} : a;
    const int order = k % 3;
    const bool drew = order == 0 ? buf.drawTriangle(a0, twin, b) : order == 1 ? buf.drawTriangle(b, a0, twin)
                                                                              : buf.drawTriangle(twin, b, a0);
    EXPECT_FALSE(drew) << k;
    EXPECT_EQ(buf.coveredPixels(), 0) << k;
  }
  EXPECT_GT(clipped, 2000);  // most of them cut by some plane
}

TEST(ConeBuffer, SpheresNearAndFar) {
  ConeBuffer buf(64);
  Cone cone;
  cone.axis = {0, 0, 1};
  cone.spread = 0.3f;
  cone.tMax = 5;
  buf.reset(cone);
  EXPECT_TRUE(buf.drawSphere({0.2f, 0, 0}, 0.5f));  // apex inside
  EXPECT_TRUE(buf.isFull());
  buf.reset(cone);
  EXPECT_FALSE(buf.drawSphere({0, 0, 6}, 0.5f));   // wholly beyond tMax
  EXPECT_FALSE(buf.drawSphere({0, 0, -2}, 0.5f));  // behind the apex
  EXPECT_FALSE(buf.drawSphere({3, 0, 2}, 0.5f));   // beside the cone
  EXPECT_FALSE(buf.drawSphere({0, 0, 2}, 0));      // zero radius
  EXPECT_FALSE(buf.drawSphere({0, 0, 2}, NAN));
  EXPECT_EQ(buf.coveredPixels(), 0);
  // A sphere on the axis at distance d with radius r covers the cap of half-angle asin(r / d).
  EXPECT_TRUE(buf.drawSphere({0, 0, 2}, 0.3f));
  EXPECT_FALSE(buf.drawSphere({0, 0, 2}, 0.3f));  // drawing it again adds nothing
  const double a = std::asin(0.3 / 2), alpha = std::atan(0.3);
  EXPECT_NEAR(buf.blockedFraction(), capSolidAngle(a) / capSolidAngle(alpha), 0.01);
}

TEST(ConeBuffer, PolynomialWeightsMatchExactWeights) {
  Rng rng(31);
  for (float h : {0.02f, 0.3f, 0.7f, 1.0f}) {
    ConeBuffer buf(64);
    double worst = 0;
    for (int trial = 0; trial < 50; ++trial) {
      Cone cone;
      cone.axis = {0, 0, 1};
      cone.spread = h;
      cone.tMax = 10;
      buf.reset(cone);
      for (int s = 0; s < 3; ++s)
        buf.drawSphere({(2 * rng.nextFloat() - 1) * 2 * h, (2 * rng.nextFloat() - 1) * 2 * h, 2}, 2 * h * rng.nextFloat());
      worst = std::max(worst, std::fabs(buf.blockedFraction() - buf.blockedFractionExact()));
    }
    std::printf("h = %.2f: max |polynomial - exact weights| = %.2e\n", h, worst);
    EXPECT_LT(worst, 1e-4) << "h = " << h;
  }
}

// ---------------------------------------------------------------------------------------------------------
// The fast paths (bounding-box and already-covered pre-tests, stepped spans, one-word masks, per-row weight
// tables) against the straightforward reference path, pixel by pixel.

/// Every pixel of a and b agrees; counts differing pixels.
int pixelDifferences(const ConeBuffer& a, const ConeBuffer& b) {
  int diff = 0;
  for (int j = 0; j < a.resolution(); ++j)
    for (int i = 0; i < a.resolution(); ++i) diff += a.isCovered(i, j) != b.isCovered(i, j);
  return diff;
}

TEST(ConeBuffer, FastTrianglePathMatchesReferencePixelForPixel) {
  Rng rng(41);
  int drawn = 0, changedDraws = 0, unchangedDraws = 0, fullBuffers = 0, differences = 0, returnMismatches = 0;
  double worstFraction = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const Cone cone = randomCone(rng);
    const int n = trial % 3 == 0 ? 100 : (trial % 3 == 1 ? 64 : 17);  // two words, one full word, one partial
    ConeBuffer fast(n), ref(n);
    fast.reset(cone);
    ref.reset(cone);
    const Frame f = Frame::fromZ(cone.axis);
    // Many triangles per cone, from sub-pixel slivers to ones far wider than the light, some straddling the apex
    // plane and the far plane, so the buffer fills up in stages and the covered pre-test is exercised.
    const int count = 5 + int(rng.nextFloat() * 60);
    for (int k = 0; k < count; ++k) {
      const float size = std::pow(10.0f, -2.5f + 3.5f * rng.nextFloat());
      const float t = -0.5f + (cone.tMax + 1) * rng.nextFloat();
      const Vec3 centre = cone.origin + cone.axis * t +
                          (f.s * (2 * rng.nextFloat() - 1) + f.t * (2 * rng.nextFloat() - 1)) * (1.2f * cone.spread * std::fabs(t));
      Vec3 p[3];
      for (auto& q : p)
        q = centre + (f.s * (2 * rng.nextFloat() - 1) + f.t * (2 * rng.nextFloat() - 1) +
                      cone.axis * (rng.nextFloat() - 0.5f)) * (size * cone.spread * (0.2f + std::fabs(t)));
      const bool a = fast.drawTriangle(p[0], p[1], p[2]);
      const bool b = ref.drawTriangleReference(p[0], p[1], p[2]);
      returnMismatches += a != b;
      (a ? changedDraws : unchangedDraws) += 1;
      ++drawn;
    }
    differences += pixelDifferences(fast, ref);
    EXPECT_EQ(fast.coveredPixels(), ref.coveredPixels());
    EXPECT_EQ(fast.isFull(), ref.isFull());
    fullBuffers += fast.isFull();
    worstFraction = std::max(worstFraction, std::fabs(fast.blockedFraction() - ref.blockedFractionReference()));
  }
  EXPECT_EQ(differences, 0);
  EXPECT_EQ(returnMismatches, 0);
  EXPECT_GT(changedDraws, 2000);
  EXPECT_GT(unchangedDraws, 2000);
  EXPECT_GT(fullBuffers, 5);
  EXPECT_LT(worstFraction, 1e-13);
}

TEST(ConeBuffer, FastSphereAndPlanePathsMatchReferenceFraction) {
  // Spheres and planes share the one-word span writer and the per-row weight tables with triangles; the
  // reference fraction (no tables) must agree, and the exact per-pixel sum within the polynomial's error.
  Rng rng(43);
  double worst = 0;
  int partial = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Cone cone = randomCone(rng);
    ConeBuffer buf(trial % 2 ? 64 : 100);
    buf.reset(cone);
    const Frame f = Frame::fromZ(cone.axis);
    for (int k = 0; k < 3; ++k) {
      const float t = cone.tMax * (0.1f + 0.8f * rng.nextFloat());
      const Vec3 c = cone.origin + cone.axis * t + (f.s * (2 * rng.nextFloat() - 1) + f.t * (2 * rng.nextFloat() - 1)) * (cone.spread * t);
      if (k == 2 && trial % 2) buf.drawPlane(c, normalize(f.s * (2 * rng.nextFloat() - 1) + cone.axis * rng.nextFloat()));
      else buf.drawSphere(c, cone.spread * t * 0.6f * rng.nextFloat());
    }
    partial += !buf.isEmpty() && !buf.isFull();
    worst = std::max(worst, std::fabs(buf.blockedFraction() - buf.blockedFractionReference()));
  }
  EXPECT_GT(partial, 100);
  EXPECT_LT(worst, 1e-13);
}

// The cosine-weighted visible share: the moment (polynomial) path against the exact per-pixel sum, over random
// coverage and normals, many with their horizon across the light; and its limits.
TEST(ConeBuffer, CosineWeightedShareMomentsMatchExactSum) {
  Rng rng(47);
  double worst = 0;
  int partial = 0, horizonCrossing = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Cone cone = randomCone(rng);
    ConeBuffer buf(trial % 3 == 0 ? 100 : 64);
    buf.reset(cone);
    const Frame f = Frame::fromZ(cone.axis);
    for (int k = 0; k < 3; ++k) {
      const float t = cone.tMax * (0.1f + 0.8f * rng.nextFloat());
      const Vec3 c = cone.origin + cone.axis * t +
                     (f.s * (2 * rng.nextFloat() - 1) + f.t * (2 * rng.nextFloat() - 1)) * (cone.spread * t);
      buf.drawSphere(c, cone.spread * t * 0.6f * rng.nextFloat());
    }
    // A normal up to 100 degrees from the axis (local coordinates): its horizon often crosses the light.
    const float th = 1.75f * rng.nextFloat(), ph = 6.283f * rng.nextFloat();
    const Vec3d n{std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)};
    const double exact = buf.visibleCosineFractionExact(n), fast = buf.visibleCosineFraction(n);
    if (!buf.isEmpty() && !buf.isFull()) ++partial;
    if (cone.spread <= ConeBuffer::kPolynomialMaxSpread && n.z - std::hypot(n.x * cone.spread, n.y * cone.spread) < 0)
      ++horizonCrossing;
    worst = std::max(worst, std::fabs(exact - fast));
    ASSERT_GE(fast, 0.0);
    ASSERT_LE(fast, 1.0);
  }
  EXPECT_GT(partial, 100);
  EXPECT_GT(horizonCrossing, 50);
  EXPECT_LT(worst, 2e-5);  // the degree-5 fit of (1 + h^2 u)^-2 at h <= 1

  // Limits: nothing covered is exactly 1, everything exactly 0; with a normal along the axis and a narrow cone the
  // cosine is nearly constant, so the share is the plain visible fraction.
  ConeBuffer buf(64);
  Cone narrow;
  narrow.spread = 0.01f;
  narrow.tMax = 10;
  buf.reset(narrow);
  EXPECT_EQ(buf.visibleCosineFraction({0, 0, 1}), 1.0);
  buf.drawSphere({0.02f, 0, 5}, 0.03f);
  EXPECT_NEAR(buf.visibleCosineFraction({0, 0, 1}), buf.visibleFraction(), 1e-4);
  buf.drawSphere({0, 0, 5}, 1.0f);
  EXPECT_EQ(buf.visibleCosineFraction({0, 0, 1}), 0.0);
}

// Issue "farplane": against a far plane f.q <= c (the plane z = tMax, or an oblique one as a planar light's cone has)
// a triangle, a sphere straddling it and an infinite plane cover exactly the pixels whose ray meets them before it.
TEST(ConeBuffer, OccludersCutByTheFarPlaneMatchPerPixelRayCasting) {
  Rng rng(41);
  int mismatches[3] = {0, 0, 0}, covered[3] = {0, 0, 0}, straddling = 0;
  for (int trial = 0; trial < 600; ++trial) {
    Cone cone = randomCone(rng);
    const bool oblique = trial % 2 == 1;
    const float depth = cone.tMax;
    if (oblique) {  // a plane through the axis at `depth`, tilted up to ~60 degrees from facing the apex
      Vec3 n = cone.axis + randomUnit(rng) * 0.9f;
      if (dot(n, cone.axis) < 0.3f) n = cone.axis;
      cone.farNormal = normalize(n);
      cone.farPoint = cone.origin + cone.axis * depth;
      cone.tMax = 1000;
    }
    ConeBuffer buf(64);
    buf.reset(cone);
    const ConeView& v = buf.view();
    const Vec3d& f = v.farNormal();
    const double c = v.farOffset();
    const auto before = [&](const Vec3d& w, double t) { return t >= v.zNear() && t <= v.zFar() && f.x * w.x * t + f.y * w.y * t + f.z * t <= c; };
    const Frame fr = Frame::fromZ(cone.axis);
    const auto near = [&](float t, float spreadScale) {
      return cone.origin + cone.axis * t +
             (fr.s * (2 * rng.nextFloat() - 1) + fr.t * (2 * rng.nextFloat() - 1)) * (spreadScale * cone.spread * t);
    };
    const int kind = trial % 3;
    if (kind == 0) {  // a triangle around the far plane's depth
      const Vec3 p0 = near(depth * (0.5f + rng.nextFloat()), 1.5f), p1 = near(depth * (0.5f + rng.nextFloat()), 1.5f),
                 p2 = near(depth * (0.5f + rng.nextFloat()), 1.5f);
      buf.drawTriangle(p0, p1, p2);
      const Vec3d a = v.toLocal(p0), b = v.toLocal(p1), d = v.toLocal(p2);
      mismatches[0] += countMismatches(buf, [&](const Vec3d& w) {
        if (!rayHitsTriangle(w, a, b, d, v.zNear(), v.zFar())) return false;
        const Vec3d nt{(b.y - a.y) * (d.z - a.z) - (b.z - a.z) * (d.y - a.y), (b.z - a.z) * (d.x - a.x) - (b.x - a.x) * (d.z - a.z),
                       (b.x - a.x) * (d.y - a.y) - (b.y - a.y) * (d.x - a.x)};
        return before(w, dot(nt, a) / dot(nt, w));
      });
    } else if (kind == 1) {  // a sphere straddling the far plane
      const Vec3 centre = near(depth * (0.8f + 0.4f * rng.nextFloat()), 1.2f);
      const float r = depth * (0.05f + 0.3f * rng.nextFloat());
      buf.drawSphere(centre, r);
      const Vec3d m = v.toLocal(centre);
      straddling += std::fabs(dot(f, m) - c) < r;
      mismatches[1] += countMismatches(buf, [&](const Vec3d& w) {
        const double b = dot(w, m), ww = dot(w, w), k = dot(m, m) - double(r) * r, disc = b * b - k * ww;
        return b > 0 && disc >= 0 && before(w, (b - std::sqrt(disc)) / ww);
      });
    } else {  // an infinite plane
      const Vec3 p = near(depth * (0.3f + 1.2f * rng.nextFloat()), 0.5f), nrm = randomUnit(rng);
      buf.drawPlane(p, nrm);
      const Vec3d pl = v.toLocal(p), nl = v.dirToLocal(nrm);
      mismatches[2] += countMismatches(buf, [&](const Vec3d& w) { return before(w, dot(nl, pl) / dot(nl, w)); });
    }
    covered[kind] += buf.coveredPixels();
  }
  EXPECT_GT(straddling, 100);
  for (int kind = 0; kind < 3; ++kind) {
    EXPECT_GT(covered[kind], 20000) << kind;
    EXPECT_LE(mismatches[kind], 3) << kind;  // pixel centres within rounding of an outline may differ
  }
}
