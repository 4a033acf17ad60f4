// Tests of the cone BVH: the conservative cone-vs-box test (randomised witness points), query completeness
// against brute force, culling, early termination, and degenerate builds.
#include <gtest/gtest.h>

#include <algorithm>
#include <thread>
#include <vector>

#include "accel/cone_bvh.h"
#include "core/rng.h"

using namespace ct;

namespace {

float uniform(Rng& rng, float a, float b) { return a + (b - a) * rng.nextFloat(); }

Vec3 randomDirection(Rng& rng) {
  const float z = uniform(rng, -1, 1), phi = uniform(rng, 0, kTwoPi);
  const float s = std::sqrt(std::max(0.0f, 1 - z * z));
  return {s * std::cos(phi), s * std::sin(phi), z};
}

/// A random cone: half-angle log-uniform in [0.2, 60] degrees, tMin = 0 or > 0, tMax finite or infinite.
Cone randomCone(Rng& rng, float extent) {
  Cone k;
  k.origin = {uniform(rng, -extent, extent), uniform(rng, -extent, extent), uniform(rng, -extent, extent)};
  k.axis = randomDirection(rng);
  if (rng.nextFloat() < 0.2f) k.axis = {0, 0, rng.nextFloat() < 0.5f ? 1.0f : -1.0f};  // axis-aligned cases
  const float deg = 0.2f * std::pow(300.0f, rng.nextFloat());
  k.spread = std::tan(deg * kPi / 180);
  k.tMin = rng.nextFloat() < 0.3f ? 0.0f : uniform(rng, 0, extent);
  k.tMax = rng.nextFloat() < 0.2f ? INFINITY : k.tMin + uniform(rng, 0.1f, 3 * extent);
  return k;
}

/// A point strictly inside the cone segment (relative margin `margin`); radial position biased to the rim.
Vec3 pointInCone(Rng& rng, const Cone& k, float margin) {
  const float tHi = std::isfinite(k.tMax) ? k.tMax : k.tMin + 50;
  const float t = k.tMin + (tHi - k.tMin) * uniform(rng, margin, 1 - margin);
  const float rho = std::sqrt(rng.nextFloat()) * (1 - margin) * k.radiusAt(t);
  const float phi = uniform(rng, 0, kTwoPi);
  const Frame f = Frame::fromZ(k.axis);
  return k.origin + k.axis * t + f.s * (rho * std::cos(phi)) + f.t * (rho * std::sin(phi));
}

bool insideCone(const Cone& k, const Vec3& x) {
  const Vec3 d = x - k.origin;
  const float t = dot(d, k.axis);
  if (t < k.tMin || t > k.tMax) return false;
  return length(d - k.axis * t) <= k.spread * t;
}

bool contains(const Bounds3& b, const Vec3& p) {
  return p.x >= b.lo.x && p.x <= b.hi.x && p.y >= b.lo.y && p.y <= b.hi.y && p.z >= b.lo.z && p.z <= b.hi.z;
}

Bounds3 boxAround(const Vec3& c, const Vec3& half) {
  Bounds3 b;
  b.lo = c - half;
  b.hi = c + half;
  return b;
}

/// Random triangle soup spread over [-extent, extent]^3 plus spheres, one mesh per `meshes`.
Scene randomSoup(Rng& rng, int triangles, int spheres, float extent, float size, int meshes = 3,
                 const Vec3& offset = {}) {
  Scene s;
  s.meshes.resize(meshes);
  for (int i = 0; i < triangles; ++i) {
    Mesh& m = s.meshes[i % meshes];
    const Vec3 c = offset + Vec3{uniform(rng, -extent, extent), uniform(rng, -extent, extent),
                                 uniform(rng, -extent, extent)};
    const auto base = static_cast<uint32_t>(m.positions.size());
    for (int v = 0; v < 3; ++v) m.positions.push_back(c + randomDirection(rng) * (size * rng.nextFloat()));
    m.triangles.push_back({base, base + 1, base + 2});
  }
  for (int i = 0; i < spheres; ++i) {
    Sphere sp;
    sp.center = offset + Vec3{uniform(rng, -extent, extent), uniform(rng, -extent, extent),
                              uniform(rng, -extent, extent)};
    sp.radius = uniform(rng, 0.05f, size);
    s.spheres.push_back(sp);
  }
  return s;
}

/// A regular grid mesh of n x n quads (2 n^2 triangles) on the plane y = 0, [0, n]^2.
Mesh gridMesh(int n) {
  Mesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.positions.push_back({float(i), 0, float(j)});
  const auto idx = [n](int i, int j) { return static_cast<uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.triangles.push_back({idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)});
      m.triangles.push_back({idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)});
    }
  return m;
}

/// Brute-force "does the primitive meet the cone": dense point sampling of the triangle (barycentric grid) or
/// of the sphere's surface. Sampled points lie on the primitive, so a sampled hit is a true hit.
bool sampledHit(const Cone& k, const ConePrimitive& p, Rng& rng) {
  if (p.kind == ConePrimitive::Kind::Sphere) {
    for (int i = 0; i < 400; ++i)
      if (insideCone(k, p.v0 + randomDirection(rng) * p.v1.x)) return true;
    return insideCone(k, p.v0);
  }
  constexpr int kSteps = 24;
  for (int i = 0; i <= kSteps; ++i)
    for (int j = 0; i + j <= kSteps; ++j) {
      const float u = float(i) / kSteps, v = float(j) / kSteps;
      if (insideCone(k, p.v0 * (1 - u - v) + p.v1 * u + p.v2 * v)) return true;
    }
  return false;
}

}  // namespace

// Witness points: a point strictly inside the cone, and a random box that contains it (often with the point near
// a corner or face), must never be rejected.
TEST(ConeOverlapsBox, NeverRejectsABoxHoldingAConePoint) {
  Rng rng(11);
  int checked = 0;
  for (int c = 0; c < 4000; ++c) {
    const Cone k = randomCone(rng, 5);
    for (int b = 0; b < 20; ++b) {
      const Vec3 p = pointInCone(rng, k, 1e-3f);
      const Vec3 half{std::pow(10.0f, uniform(rng, -3, 1)), std::pow(10.0f, uniform(rng, -3, 1)),
                      std::pow(10.0f, uniform(rng, -3, 1))};
      // Offset the box so that p sits anywhere in it, 1/3 of the time right at a corner.
      Vec3 offset;
      for (int i = 0; i < 3; ++i)
        offset[i] = half[i] * (rng.nextFloat() < 0.33f ? (rng.nextFloat() < 0.5f ? -0.999f : 0.999f)
                                                       : uniform(rng, -1, 1));
      const Bounds3 box = boxAround(p + offset, half);
      ASSERT_TRUE(contains(box, p));
      ASSERT_TRUE(coneOverlapsBox(k, box))
          << "cone o=(" << k.origin.x << "," << k.origin.y << "," << k.origin.z << ") a=(" << k.axis.x << ","
          << k.axis.y << "," << k.axis.z << ") h=" << k.spread << " t=[" << k.tMin << "," << k.tMax << "]";
      ++checked;
    }
  }
  EXPECT_EQ(checked, 80000);
}

// The brief's form: random boxes, many sample points in the cone; any contained sample needs a true answer.
TEST(ConeOverlapsBox, RandomBoxesAgainstSampledConePoints) {
  Rng rng(12);
  int overlapping = 0, rejected = 0;
  for (int c = 0; c < 3000; ++c) {
    const Cone k = randomCone(rng, 4);
    // Half the boxes anywhere, half near a cone point (so many are borderline: touching or just missing).
    const Vec3 half{uniform(rng, 0.05f, 3), uniform(rng, 0.05f, 3), uniform(rng, 0.05f, 3)};
    const Vec3 centre = c % 2 ? Vec3{uniform(rng, -8, 8), uniform(rng, -8, 8), uniform(rng, -8, 8)}
                              : pointInCone(rng, k, 0) + randomDirection(rng) * (1.5f * length(half));
    const Bounds3 box = boxAround(centre, half);
    const bool answer = coneOverlapsBox(k, box);
    bool sampled = false;
    for (int s = 0; s < 2000 && !sampled; ++s) sampled = contains(box, pointInCone(rng, k, 1e-4f));
    if (sampled) {
      ++overlapping;
      EXPECT_TRUE(answer) << "cone " << c;
    }
    rejected += !answer;
  }
  // Both outcomes occur, so the property is exercised and the test is not trivially true.
  EXPECT_GT(overlapping, 300);
  EXPECT_GT(rejected, 300);
}

// The four-wide (SSE) test used by the traversal must give exactly the scalar answers, so the witness tests above
// cover it too.
TEST(ConeOverlapsBox, FourWideMatchesScalar) {
  Rng rng(13);
  int hits = 0, misses = 0;
  for (int c = 0; c < 3000; ++c) {
    const Cone k = randomCone(rng, 4);
    const ConeBoxTester tester(k);
    alignas(16) float lo[3][4], hi[3][4], t4[4];
    for (int lane = 0; lane < 4; ++lane) {
      const Vec3 half{uniform(rng, 0.01f, 2), uniform(rng, 0.01f, 2), uniform(rng, 0.01f, 2)};
      const Vec3 centre = lane % 2 ? Vec3{uniform(rng, -8, 8), uniform(rng, -8, 8), uniform(rng, -8, 8)}
                                   : pointInCone(rng, k, 0) + randomDirection(rng) * (1.2f * length(half));
      for (int i = 0; i < 3; ++i) {
        lo[i][lane] = centre[i] - half[i];
        hi[i][lane] = centre[i] + half[i];
      }
    }
    const int mask = tester.overlaps4(lo, hi, t4);
    for (int lane = 0; lane < 4; ++lane) {
      float t = -1;
      const bool scalar = tester.overlaps({lo[0][lane], lo[1][lane], lo[2][lane]},
                                          {hi[0][lane], hi[1][lane], hi[2][lane]}, t);
      ASSERT_EQ(scalar, ((mask >> lane) & 1) != 0) << "cone " << c << " lane " << lane;
      if (scalar) {
        EXPECT_EQ(t, t4[lane]);
      }
      (scalar ? hits : misses)++;
    }
  }
  EXPECT_GT(hits, 1000);
  EXPECT_GT(misses, 1000);
}

TEST(ConeOverlapsBox, RejectsClearlySeparatedBoxes) {
  Cone k;
  k.origin = {0, 0, 0};
  k.axis = {0, 0, 1};
  k.spread = std::tan(10 * kPi / 180);  // radius 1.76 at t = 10
  k.tMin = 1;
  k.tMax = 10;
  const Vec3 unit{0.5f, 0.5f, 0.5f};
  EXPECT_TRUE(coneOverlapsBox(k, boxAround({0, 0, 5}, unit)));         // on the axis
  EXPECT_TRUE(coneOverlapsBox(k, boxAround({1.8f, 0, 9}, unit)));      // grazing the rim near tMax
  EXPECT_FALSE(coneOverlapsBox(k, boxAround({0, 0, -3}, unit)));       // behind the apex
  EXPECT_FALSE(coneOverlapsBox(k, boxAround({0, 0, 0.3f}, {0.2f, 0.2f, 0.2f})));  // before tMin
  EXPECT_FALSE(coneOverlapsBox(k, boxAround({3, 0, 5}, unit)));        // beside the cone (radius 0.88 at 5)
  EXPECT_FALSE(coneOverlapsBox(k, boxAround({2, 2, 8}, unit)));        // beside, diagonally
  EXPECT_FALSE(coneOverlapsBox(k, boxAround({0, 0, 11}, unit)));       // beyond tMax
  // Each of the two sub-tests is needed: a small box just outside the rim, in the corner of the disc's square
  // (only the bounding-sphere test rejects it), and a wide flat slab beside the cone (only the fat slabs do).
  EXPECT_FALSE(coneOverlapsBox(k, boxAround({1.2f, 1.2f, 8}, {0.05f, 0.05f, 0.05f})));
  EXPECT_TRUE(coneOverlapsBox(k, boxAround({0.95f, 0.95f, 8}, {0.05f, 0.05f, 0.05f})));
  EXPECT_FALSE(coneOverlapsBox(k, boxAround({21.5f, 0, 5}, {20, 20, 0.1f})));
  // A diagonal cone.
  Cone d;
  d.axis = normalize(Vec3{1, 1, 1});
  d.spread = std::tan(2 * kPi / 180);
  EXPECT_TRUE(coneOverlapsBox(d, boxAround({10, 10, 10}, {0.1f, 0.1f, 0.1f})));
  EXPECT_FALSE(coneOverlapsBox(d, boxAround({10, 10, 11.5f}, {0.1f, 0.1f, 0.1f})));
  EXPECT_FALSE(coneOverlapsBox(d, Bounds3{}));  // empty box
}

TEST(ConeBvh, QueryIsASupersetOfBruteForce) {
  Rng rng(21);
  const Scene scene = randomSoup(rng, 3000, 200, 10, 0.6f);
  // Brute force works on the BVH's own primitive list (PrimitivesMatchTheScene checks it against the scene).
  // Large leaves exercise the per-primitive culling path.
  for (const ConeBvhOptions options : {ConeBvhOptions{4, false}, ConeBvhOptions{16, true}}) {
  const ConeBvh bvh(scene, options);
  ASSERT_EQ(bvh.primitiveCount(), 3200u);
  int found = 0;
  for (int c = 0; c < 100; ++c) {
    const Cone k = randomCone(rng, 10);
    std::vector<char> visited(bvh.primitiveCount(), 0);
    const ConePrimitive* base = bvh.primitives().data();
    bvh.query(k, [&](const ConePrimitive& p) {
      ++visited[&p - base];
      return true;
    });
    for (size_t i = 0; i < bvh.primitiveCount(); ++i) {
      EXPECT_LE(visited[i], 1) << "visited twice";
      if (sampledHit(k, bvh.primitives()[i], rng)) {
        ++found;
        EXPECT_EQ(visited[i], 1) << "cone " << c << " missed primitive " << i;
      }
    }
  }
  EXPECT_GT(found, 1000);  // the cones do meet geometry
  }
}

// Far from the origin (coordinates ~2e4, ulp 0.002) rounding must not make the box tests reject true hits.
TEST(ConeBvh, QueryIsASupersetOfBruteForceFarFromTheOrigin) {
  Rng rng(26);
  const Vec3 offset{1e4f, -2e4f, 5e3f};
  const Scene scene = randomSoup(rng, 1500, 100, 10, 0.6f, 2, offset);
  const ConeBvh bvh(scene);
  int found = 0;
  for (int c = 0; c < 100; ++c) {
    Cone k = randomCone(rng, 10);
    k.origin += offset;
    std::vector<char> visited(bvh.primitiveCount(), 0);
    bvh.query(k, [&](const ConePrimitive& p) { return ++visited[&p - bvh.primitives().data()] > 0; });
    for (size_t i = 0; i < bvh.primitiveCount(); ++i)
      if (sampledHit(k, bvh.primitives()[i], rng)) {
        ++found;
        EXPECT_EQ(visited[i], 1) << "cone " << c << " missed primitive " << i;
      }
  }
  EXPECT_GT(found, 300);
}

// Concurrent queries on one tree give the serial answers (the query is const and keeps its state on the stack).
TEST(ConeBvh, ConcurrentQueriesMatchSerial) {
  Rng rng(27);
  const Scene scene = randomSoup(rng, 3000, 50, 10, 0.5f);
  const ConeBvh bvh(scene);
  std::vector<Cone> cones;
  for (int c = 0; c < 400; ++c) cones.push_back(randomCone(rng, 10));
  const auto run = [&](size_t begin, size_t step, std::vector<uint64_t>& out) {
    for (size_t c = begin; c < cones.size(); c += step) {
      uint64_t h = 0;
      bvh.query(cones[c], [&](const ConePrimitive& p) {
        h = h * 1000003u + static_cast<uint64_t>(&p - bvh.primitives().data()) + 1;  // order-sensitive
        return true;
      });
      out[c] = h;
    }
  };
  std::vector<uint64_t> serial(cones.size()), parallel(cones.size());
  run(0, 1, serial);
  std::vector<std::thread> threads;
  for (size_t t = 0; t < 4; ++t) threads.emplace_back(run, t, 4, std::ref(parallel));
  for (auto& t : threads) t.join();
  EXPECT_EQ(serial, parallel);
  EXPECT_GT(std::count_if(serial.begin(), serial.end(), [](uint64_t h) { return h != 0; }), 100);
}

TEST(ConeBvh, PrimitivesMatchTheScene) {
  Rng rng(22);
  const Scene scene = randomSoup(rng, 500, 20, 5, 0.5f);
  const ConeBvh bvh(scene);
  std::vector<int> seenTri(scene.triangleCount(), 0), seenSphere(scene.spheres.size(), 0);
  size_t triBase[3] = {0, scene.meshes[0].triangles.size(),
                       scene.meshes[0].triangles.size() + scene.meshes[1].triangles.size()};
  for (const ConePrimitive& p : bvh.primitives()) {
    // Objects in makeShapes order: the meshes, then the spheres.
    if (p.kind == ConePrimitive::Kind::Sphere) {
      ASSERT_GE(p.object, scene.meshes.size());
      const size_t k = p.object - scene.meshes.size();
      ASSERT_LT(k, scene.spheres.size());
      EXPECT_EQ(p.v0, scene.spheres[k].center);
      EXPECT_EQ(p.v1.x, scene.spheres[k].radius);
      EXPECT_EQ(p.prim, 0u);
      ++seenSphere[k];
    } else {
      ASSERT_EQ(p.kind, ConePrimitive::Kind::Triangle);
      ASSERT_LT(p.object, scene.meshes.size());
      EXPECT_EQ(p.object, shapeIndexOfMesh(p.object));
      const Mesh& m = scene.meshes[p.object];
      ASSERT_LT(p.prim, m.triangles.size());
      EXPECT_EQ(p.v0, m.positions[m.triangles[p.prim][0]]);
      EXPECT_EQ(p.v1, m.positions[m.triangles[p.prim][1]]);
      EXPECT_EQ(p.v2, m.positions[m.triangles[p.prim][2]]);
      ++seenTri[triBase[p.object] + p.prim];
    }
  }
  for (int n : seenTri) EXPECT_EQ(n, 1);
  for (int n : seenSphere) EXPECT_EQ(n, 1);
}

TEST(ConeBvh, WideConeOverEverythingVisitsEachPrimitiveOnce) {
  Rng rng(23);
  const Scene scene = randomSoup(rng, 2000, 50, 5, 0.5f);
  const ConeBvh bvh(scene);
  Cone k;
  k.origin = {0, 0, -100};
  k.axis = {0, 0, 1};
  k.spread = 1;  // 45 degrees: radius 90 at the scene
  std::vector<int> count(bvh.primitiveCount(), 0);
  bvh.query(k, [&](const ConePrimitive& p) {
    ++count[&p - bvh.primitives().data()];
    return true;
  });
  for (int n : count) EXPECT_EQ(n, 1);
}

TEST(ConeBvh, NarrowConesCullMostPrimitives) {
  Rng rng(24);
  const Scene scene = randomSoup(rng, 4000, 100, 20, 0.5f);
  const ConeBvh bvh(scene);
  double total = 0;
  constexpr int kCones = 200;
  for (int c = 0; c < kCones; ++c) {
    Cone k;
    k.origin = {uniform(rng, -20, 20), uniform(rng, -20, 20), uniform(rng, -20, 20)};
    k.axis = randomDirection(rng);
    k.spread = std::tan(uniform(rng, 1, 3) * kPi / 180);
    k.tMax = 40;
    size_t visited = 0;
    bvh.query(k, [&](const ConePrimitive&) {
      ++visited;
      return true;
    });
    total += double(visited) / double(bvh.primitiveCount());
  }
  EXPECT_LT(total / kCones, 0.02);  // a 2 degree cone 40 long covers well under 1% of this soup's volume
}

TEST(ConeBvh, VisitorReturningFalseStopsAfterOneCall) {
  Rng rng(25);
  const Scene scene = randomSoup(rng, 1000, 10, 5, 0.5f);
  const ConeBvh bvh(scene);
  Cone k;
  k.origin = {0, 0, -100};
  k.axis = {0, 0, 1};
  k.spread = 1;
  int calls = 0;
  bvh.query(k, [&](const ConePrimitive&) {
    ++calls;
    return false;
  });
  EXPECT_EQ(calls, 1);
  int untilThird = 0;
  bvh.query(k, [&](const ConePrimitive&) { return ++untilThird < 3; });
  EXPECT_EQ(untilThird, 3);
}

TEST(ConeBvh, FrontToBackAlongTheAxis) {
  // A row of unit triangles along +z hit by a cone along +z: the first visit should be the nearest one.
  Scene s;
  Mesh m;
  for (int i = 0; i < 64; ++i) {
    const float z = float(i) * 2;
    const auto b = static_cast<uint32_t>(m.positions.size());
    m.positions.push_back({-1, -1, z});
    m.positions.push_back({1, -1, z});
    m.positions.push_back({0, 1, z});
    m.triangles.push_back({b, b + 1, b + 2});
  }
  s.meshes.push_back(m);
  const ConeBvh bvh(s, ConeBvhOptions{1, true});
  Cone k;
  k.origin = {0, 0, -1};
  k.axis = {0, 0, 1};
  k.spread = 0.01f;
  std::vector<uint32_t> order;
  bvh.query(k, [&](const ConePrimitive& p) {
    order.push_back(p.prim);
    return true;
  });
  ASSERT_EQ(order.size(), 64u);
  for (size_t i = 0; i < order.size(); ++i) EXPECT_EQ(order[i], i);
}

TEST(ConeBvh, EmptyAndPlaneOnlyScenes) {  // planes are unbounded shapes: beside the tree
  Scene empty;
  const ConeBvh a(empty);
  EXPECT_EQ(a.primitiveCount(), 0u);
  EXPECT_EQ(a.nodeCount(), 0u);
  EXPECT_EQ(a.depth(), 0);
  Cone k;
  k.spread = 1;
  int calls = 0;
  a.query(k, [&](const ConePrimitive&) { return ++calls > 0; });
  EXPECT_EQ(calls, 0);

  Scene planes;
  planes.planes.push_back(Plane{{0, -1, 0}, {0, 1, 0}, 0, 0});
  planes.planes.push_back(Plane{{0, 0, -5}, {0, 0, 1}, 1, 1});
  planes.meshes.emplace_back();  // an empty mesh too
  const ConeBvh b(planes);
  EXPECT_EQ(b.primitiveCount(), 0u);
  b.query(k, [&](const ConePrimitive&) { return ++calls > 0; });
  EXPECT_EQ(calls, 0);
}

TEST(ConeBvh, OneTriangleAndDegenerateTriangles) {
  Scene s;
  Mesh m;
  m.positions = {{-1, -1, 5}, {1, -1, 5}, {0, 1, 5}, {3, 3, 3}};
  m.triangles = {{0, 1, 2}};
  s.meshes.push_back(m);
  const ConeBvh one(s);
  EXPECT_EQ(one.primitiveCount(), 1u);
  EXPECT_EQ(one.nodeCount(), 0u);  // a lone leaf
  EXPECT_EQ(one.depth(), 0);
  Cone hit;
  hit.axis = {0, 0, 1};
  hit.spread = 0.05f;
  Cone miss = hit;
  miss.axis = {0, 0, -1};
  int calls = 0;
  one.query(hit, [&](const ConePrimitive& p) {
    EXPECT_EQ(p.prim, 0u);
    return ++calls > 0;
  });
  EXPECT_EQ(calls, 1);
  one.query(miss, [&](const ConePrimitive&) { return ++calls > 0; });
  EXPECT_EQ(calls, 1);

  // Degenerate triangles (a point, a segment) are kept and found.
  s.meshes[0].triangles.push_back({3, 3, 3});
  s.meshes[0].triangles.push_back({0, 0, 1});
  const ConeBvh deg(s);
  EXPECT_EQ(deg.primitiveCount(), 3u);
  Cone toPoint;
  toPoint.axis = normalize(Vec3{1, 1, 1});
  toPoint.spread = 0.01f;
  calls = 0;
  deg.query(toPoint, [&](const ConePrimitive& p) {
    EXPECT_EQ(p.prim, 1u);
    return ++calls > 0;
  });
  EXPECT_EQ(calls, 1);
}

TEST(ConeBvh, GridBuildIsBalancedEnough) {
  Scene s;
  s.meshes.push_back(gridMesh(100));  // 20,000 triangles
  for (int leaf : {1, 4, 8}) {
    const ConeBvh bvh(s, ConeBvhOptions{leaf, true});
    EXPECT_EQ(bvh.primitiveCount(), 20000u);
    // A 2- to 4-ary tree with leaves of at most `leaf` primitives has at least (n / leaf - 1) / 3 inner nodes and
    // at most n - 1; a SAH tree over a uniform grid should be within a few levels of log4(n / leaf).
    EXPECT_GE(bvh.nodeCount(), (20000u / leaf - 1) / 3);
    EXPECT_LE(bvh.nodeCount(), 19999u);
    const double ideal = std::log2(20000.0 / leaf) / 2;
    EXPECT_GE(bvh.depth(), int(ideal));
    EXPECT_LE(bvh.depth(), int(ideal) + 8);
    EXPECT_LE(3 * bvh.depth() + 1, ConeBvh::kStackSize);
    EXPECT_NEAR(bvh.bounds().hi.x, 100.0f, 1e-3f);
    EXPECT_NEAR(bvh.bounds().lo.x, 0.0f, 1e-3f);
  }
}
