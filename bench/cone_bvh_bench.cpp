// Cone BVH micro-benchmarks: build time and the cost of shadow-like cone queries (half-angle 1-5 degrees) on a
// 20,480-triangle subdivided sphere (cones from the floor beneath it) and on a 69,938-triangle terrain grid. Counters: `visited` =
// primitives handed to the visitor per query, `frac` = visited / primitives.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <vector>

#include "accel/cone_bvh.h"
#include "scene/procedural.h"
#include "core/rng.h"

using namespace ct;

namespace {

float terrainHeight(float x, float z) { return 1.5f * std::sin(0.31f * x) * std::cos(0.23f * z) + 0.4f * std::sin(1.7f * x + z); }

/// n x n quads of a rolling heightfield over [0, size]^2.
Mesh terrain(int n, float size) {
  Mesh m;
  const float step = size / float(n);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.positions.push_back({i * step, terrainHeight(i * step, j * step), j * step});
  const auto idx = [n](int i, int j) { return static_cast<uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.triangles.push_back({idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)});
      m.triangles.push_back({idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)});
    }
  return m;
}

struct Workload {
  Scene scene;
  std::vector<Cone> cones[6];  ///< indexed by half-angle in degrees (1..5)
};

/// Shadow cone from x toward a sphere light at `light` whose radius makes the half-angle `deg`.
Cone shadowCone(const Vec3& x, const Vec3& light, float deg) {
  const float d = length(light - x);
  return Cone::toSphere(x, light, d * std::sin(deg * kPi / 180));
}

/// 20,480-triangle sphere (radius 1 at height 1.5); cones from points of the floor y = 0 in [-3, 3]^2
/// toward a light at (2, 6, 1).
const Workload& sphereWorkload() {
  static const Workload w = [] {
    Workload r;
    r.scene.meshes.push_back(makeIcosphere({0, 1.5f, 0}, 1, 5));
    Rng rng(1);
    for (int deg = 1; deg <= 5; ++deg)
      for (int i = 0; i < 4096; ++i) {
        const Vec3 x{-3 + 6 * rng.nextFloat(), 0, -3 + 6 * rng.nextFloat()};
        r.cones[deg].push_back(shadowCone(x, {2, 6, 1}, float(deg)));
      }
    return r;
  }();
  return w;
}

/// 69,938-triangle terrain (187 x 187 quads over 50 m); cones from points 1 cm above the surface toward a low
/// sun (elevation ~17 degrees, so cones graze the hills) 100 m away.
const Workload& gridWorkload() {
  static const Workload w = [] {
    Workload r;
    r.scene.meshes.push_back(terrain(187, 50));
    Rng rng(2);
    const Vec3 sunDir = normalize(Vec3{1, 0.3f, 0.2f});
    for (int deg = 1; deg <= 5; ++deg)
      for (int i = 0; i < 4096; ++i) {
        const float x = 50 * rng.nextFloat(), z = 50 * rng.nextFloat();
        const Vec3 p{x, terrainHeight(x, z) + 0.01f, z};
        r.cones[deg].push_back(shadowCone(p, p + sunDir * 100, float(deg)));
      }
    return r;
  }();
  return w;
}

void runQueries(benchmark::State& state, const Workload& w) {
  const int deg = static_cast<int>(state.range(0));
  const ConeBvh bvh(w.scene, ConeBvhOptions{static_cast<int>(state.range(1)), state.range(2) != 0});
  const std::vector<Cone>& cones = w.cones[deg];
  size_t i = 0, visited = 0, queries = 0;
  for (auto _ : state) {
    float sink = 0;
    bvh.query(cones[i], [&](const ConePrimitive& p) {
      ++visited;
      sink += p.v0.x;
      return true;
    });
    benchmark::DoNotOptimize(sink);
    i = (i + 1) % cones.size();
    ++queries;
  }
  state.counters["visited"] = double(visited) / double(queries);
  state.counters["frac"] = double(visited) / double(queries) / double(bvh.primitiveCount());
  state.counters["nodes"] = double(bvh.nodeCount());
  state.counters["depth"] = bvh.depth();
}

void BM_QuerySphere20k(benchmark::State& state) { runQueries(state, sphereWorkload()); }
void BM_QueryGrid70k(benchmark::State& state) { runQueries(state, gridWorkload()); }

/// Baseline without the tree (the paper's cost model: every primitive is examined): one box test per primitive,
/// a lower bound on what an exact per-polygon test costs.
void runBruteForce(benchmark::State& state, const Workload& w) {
  const int deg = static_cast<int>(state.range(0));
  const ConeBvh bvh(w.scene);
  const std::vector<Cone>& cones = w.cones[deg];
  size_t i = 0, visited = 0, queries = 0;
  for (auto _ : state) {
    const ConeBoxTester tester(cones[i]);
    for (const ConePrimitive& p : bvh.primitives()) {
      const Bounds3 b = p.bounds();
      float t;
      visited += tester.overlaps(b.lo, b.hi, t);
    }
    i = (i + 1) % cones.size();
    ++queries;
  }
  state.counters["visited"] = double(visited) / double(queries);
}

void BM_BruteForceSphere20k(benchmark::State& state) { runBruteForce(state, sphereWorkload()); }
void BM_BruteForceGrid70k(benchmark::State& state) { runBruteForce(state, gridWorkload()); }

void runBuild(benchmark::State& state, const Workload& w) {
  for (auto _ : state) {
    const ConeBvh bvh(w.scene, ConeBvhOptions{static_cast<int>(state.range(0)), true});
    benchmark::DoNotOptimize(bvh.nodeCount());
  }
  state.counters["tris"] = double(w.scene.triangleCount());
}

void BM_BuildSphere20k(benchmark::State& state) { runBuild(state, sphereWorkload()); }
void BM_BuildGrid70k(benchmark::State& state) { runBuild(state, gridWorkload()); }

// Arguments: {half-angle degrees, maxLeafSize, cullPrimitives}.
void queryArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"deg", "leaf", "cull"});
  for (int deg : {1, 5})
    for (int leaf : {2, 4, 8})
      for (int cull : {0, 1}) b->Args({deg, leaf, cull});
}

}  // namespace

BENCHMARK(BM_QuerySphere20k)->Apply(queryArgs);
BENCHMARK(BM_QueryGrid70k)->Apply(queryArgs);
BENCHMARK(BM_BruteForceSphere20k)->ArgName("deg")->Arg(1)->Arg(5)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BruteForceGrid70k)->ArgName("deg")->Arg(1)->Arg(5)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BuildSphere20k)->ArgName("leaf")->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BuildGrid70k)->ArgName("leaf")->Arg(4)->Unit(benchmark::kMillisecond);
