// Micro-benchmarks on the bunny scenes, beside bench/ray_bench.cpp's Embree shadow rays on the same ground points:
// the cone BVH query alone (ns per query, primitives visited) and a whole shadow cone (BVH + cone buffer at N = 64:
// ns per cone), from points on the ground quad to the sphere light.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "accel/cone_bvh.h"
#include "accel/ray_accel.h"
#include "cone/cone_buffer.h"
#include "core/rng.h"
#include "estimators/cone_shadow.h"
#include "scene/scene_json.h"

namespace {

using namespace ct;

/// 64 ground points in [-2.5, 2.5] x [-2, 2] (the region of the bunny's shadow in the bench scene).
std::vector<Vec3> groundPoints() {
  Rng rng(7);
  std::vector<Vec3> p;
  for (int i = 0; i < 64; ++i) p.push_back({-2.5f + 5.0f * rng.nextFloat(), 0.0f, -2.0f + 4.0f * rng.nextFloat()});
  return p;
}

Scene loadBench(const std::string& name) {
  return loadSceneFile(std::string(CONETRACE_SOURCE_DIR) + "/scenes/" + name + ".json");
}

void BM_ConeBvhQueryBunny(benchmark::State& state, const std::string& sceneName) {
  const Scene scene = loadBench(sceneName);
  const ConeBvh bvh(scene);
  const Light& light = scene.lights.at(0);
  std::vector<Cone> cones;
  for (const Vec3& p : groundPoints())
    cones.push_back(Cone::toSphere(offsetRayOrigin(p, {0, 1, 0}), light.position, light.radius));
  size_t i = 0, visited = 0;
  for (auto _ : state) {
    bvh.query(cones[i], [&](const ConePrimitive&) { ++visited; });
    i = (i + 1) & 63;
  }
  state.counters["triangles"] = static_cast<double>(scene.triangleCount());
  state.counters["visited"] = static_cast<double>(visited) / static_cast<double>(state.iterations());
  state.counters["ns/query"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                  benchmark::Counter::kIsRate | benchmark::Counter::kInvert,
                                                  benchmark::Counter::OneK::kIs1000);
}

void BM_ShadowConeBunny(benchmark::State& state, const std::string& sceneName) {
  const Scene scene = loadBench(sceneName);
  const RayAccel rays(scene);
  const ConeBvh bvh(scene);
  const SceneAccess access{scene, rays, &bvh};
  const ConeShadowEstimator estimator(access, 64);
  ConeBuffer buffer(64);
  std::vector<ShadingPoint> points;
  for (const Vec3& p : groundPoints()) {
    ShadingPoint sp;
    sp.p = p;
    sp.ng = sp.ns = sp.wo = {0, 1, 0};
    sp.spawn = offsetRayOrigin(p, sp.ng);
    points.push_back(sp);
  }
  size_t i = 0;
  double visible = 0;
  for (auto _ : state) {
    visible += estimator.traceInto(points[i], access.light(0), buffer, LightQuery{}, nullptr, nullptr).visibleCosine;
    i = (i + 1) & 63;
  }
  state.counters["triangles"] = static_cast<double>(scene.triangleCount());
  state.counters["mean_visible"] = visible / static_cast<double>(state.iterations());
  state.counters["ns/cone"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                 benchmark::Counter::kIsRate | benchmark::Counter::kInvert,
                                                 benchmark::Counter::OneK::kIs1000);
}

}  // namespace

BENCHMARK_CAPTURE(BM_ConeBvhQueryBunny, bunny, std::string("bunny"));
BENCHMARK_CAPTURE(BM_ConeBvhQueryBunny, bunny_full, std::string("bunny-full"));
BENCHMARK_CAPTURE(BM_ConeBvhQueryBunny, bunny_dense, std::string("bunny-dense"));
BENCHMARK_CAPTURE(BM_ShadowConeBunny, bunny, std::string("bunny"));
BENCHMARK_CAPTURE(BM_ShadowConeBunny, bunny_full, std::string("bunny-full"));
BENCHMARK_CAPTURE(BM_ShadowConeBunny, bunny_dense, std::string("bunny-dense"));
