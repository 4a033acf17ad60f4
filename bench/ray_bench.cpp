// Micro-benchmark: Embree shadow rays on the bunny scenes, ns per ray, one at a time (RayAccel::occluded) and
// batched (RayAccel::occludedN, packets and stream). The rays run from points on the ground quad to points on
// the sphere light, 64 per ground point as the distributed-ray estimator casts them, so a realistic share of
// them is blocked by the bunny (the penumbra and umbra of the bench scene).
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "accel/ray_accel.h"
#include "core/rng.h"
#include "scene/scene_json.h"

namespace {

using namespace ct;

constexpr int kBundle = 64;  ///< rays per ground point, as --shadow-samples 64

/// 4096 fixed shadow rays of the scene: 64 ground points in [-2.5, 2.5] x [-2, 2], each with 64 rays towards
/// random light points.
std::vector<Ray> shadowRays(const Scene& scene) {
  const Light& light = scene.lights.at(0);
  Rng rng(7);
  std::vector<Ray> rays;
  Vec3 p;
  for (int i = 0; i < 4096; ++i) {
    if (i % kBundle == 0) p = {-2.5f + 5.0f * rng.nextFloat(), 0.0f, -2.0f + 4.0f * rng.nextFloat()};
    // A random point inside the light's sphere (rejection sampling in the unit ball).
    Vec3 q;
    do q = {2 * rng.nextFloat() - 1, 2 * rng.nextFloat() - 1, 2 * rng.nextFloat() - 1};
    while (lengthSquared(q) > 1);
    const Vec3 target = light.position + q * light.radius;
    const Vec3 origin = offsetRayOrigin(p, Vec3{0, 1, 0});
    const Vec3 d = target - origin;
    const float len = length(d);
    rays.push_back(Ray{origin, d / len, 0.0f, len * (1.0f - 1e-5f)});
  }
  return rays;
}

void BM_EmbreeShadowRay(benchmark::State& state, const std::string& sceneName) {
  const Scene scene = loadSceneFile(std::string(CONETRACE_SOURCE_DIR) + "/scenes/" + sceneName + ".json");
  const RayAccel accel(scene);
  const std::vector<Ray> rays = shadowRays(scene);
  size_t i = 0, blocked = 0;
  for (auto _ : state) {
    const bool b = accel.occluded(rays[i]);
    benchmark::DoNotOptimize(b);
    blocked += b;
    i = (i + 1) & (rays.size() - 1);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["triangles"] = static_cast<double>(scene.triangleCount());
  state.counters["blocked"] = benchmark::Counter(static_cast<double>(blocked) / std::max<int64_t>(1, state.iterations()));
  state.counters["ns/ray"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                benchmark::Counter::kIsRate | benchmark::Counter::kInvert,
                                                benchmark::Counter::OneK::kIs1000);
}

/// The same rays, 64 per occludedN call (one ground point's bundle).
void BM_EmbreeShadowRayBatch(benchmark::State& state, const std::string& sceneName, OcclusionBatching how) {
  const Scene scene = loadSceneFile(std::string(CONETRACE_SOURCE_DIR) + "/scenes/" + sceneName + ".json");
  const RayAccel accel(scene);
  const std::vector<Ray> rays = shadowRays(scene);
  bool out[kBundle];
  size_t i = 0, blocked = 0;
  for (auto _ : state) {
    accel.occludedN(rays.data() + i, kBundle, out, how);
    benchmark::DoNotOptimize(out);
    for (bool b : out) blocked += b;
    i = (i + kBundle) & (rays.size() - 1);
  }
  const double n = static_cast<double>(state.iterations()) * kBundle;
  state.SetItemsProcessed(static_cast<int64_t>(n));
  state.counters["triangles"] = static_cast<double>(scene.triangleCount());
  state.counters["blocked"] = benchmark::Counter(static_cast<double>(blocked) / std::max(1.0, n));
  state.counters["ns/ray"] = benchmark::Counter(n, benchmark::Counter::kIsRate | benchmark::Counter::kInvert,
                                                benchmark::Counter::OneK::kIs1000);
}

BENCHMARK_CAPTURE(BM_EmbreeShadowRay, bunny, std::string("bunny"));
BENCHMARK_CAPTURE(BM_EmbreeShadowRay, bunny_full, std::string("bunny-full"));
BENCHMARK_CAPTURE(BM_EmbreeShadowRay, bunny_dense, std::string("bunny-dense"));
BENCHMARK_CAPTURE(BM_EmbreeShadowRayBatch, bunny_packets, std::string("bunny"), OcclusionBatching::Packets);
BENCHMARK_CAPTURE(BM_EmbreeShadowRayBatch, bunny_full_packets, std::string("bunny-full"), OcclusionBatching::Packets);
BENCHMARK_CAPTURE(BM_EmbreeShadowRayBatch, bunny_dense_packets, std::string("bunny-dense"), OcclusionBatching::Packets);
BENCHMARK_CAPTURE(BM_EmbreeShadowRayBatch, bunny_stream, std::string("bunny"), OcclusionBatching::Stream);
BENCHMARK_CAPTURE(BM_EmbreeShadowRayBatch, bunny_full_stream, std::string("bunny-full"), OcclusionBatching::Stream);
BENCHMARK_CAPTURE(BM_EmbreeShadowRayBatch, bunny_dense_stream, std::string("bunny-dense"), OcclusionBatching::Stream);

}  // namespace
