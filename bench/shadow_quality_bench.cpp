// Issue 4's speed claim: behind a 20,480-triangle occluder, cone shadows (buffer 64) against N shadow rays, both
// judged by the RMSE of the visible fraction against the exact answer (the overlap of two spherical caps).
// Run: ./build/release/bench/conetrace_microbench --benchmark_filter=ShadowQuality
#include <benchmark/benchmark.h>

#include "core/spherical.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "scene/procedural.h"

using namespace ct;

namespace {

constexpr Vec3 kLight{0, 6, 0};
constexpr float kLightRadius = 1.0f;
constexpr Vec3 kOccluder{0.3f, 2.0f, 0.1f};
constexpr float kOccluderRadius = 0.6f;
constexpr int kSize = 128;

/// A floor seen from below the occluder (every pixel is a floor point), a 20,480-triangle sphere, a sphere light.
Scene occluderScene() {
  Scene s;
  s.camera = Camera{{0, 1.2f, 0}, {0, 0, 0}, {0, 0, -1}, 2.0f * std::atan(3.0f / 1.2f) * 180.0f / kPi};
  s.render.width = s.render.height = kSize;
  s.render.spp = 1;
  s.materials.push_back(Material{"white", Color(1), Color(0), std::nullopt, Color(0), std::nullopt});
  s.planes.push_back(Plane{{0, 0, 0}, {0, 1, 0}, 0, 0});
  s.meshes.push_back(makeIcosphere(kOccluder, kOccluderRadius, 5));
  Light l;
  l.type = Light::Type::Sphere;
  l.position = kLight;
  l.radius = kLightRadius;
  l.power = Color(1);
  s.lights.push_back(l);
  return s;
}

double rmseAgainstExact(const Scene& s, const Image& img) {
  const PinholeCamera cam(s.camera, kSize, kSize);
  double se = 0;
  for (int j = 0; j < kSize; ++j)
    for (int i = 0; i < kSize; ++i) {
      const Ray r = cam.generateRay(i + 0.5f, j + 0.5f);
      const Vec3 p = r.origin + r.dir * (-r.origin.y / r.dir.y);
      const double exact = visibleFractionBehindSphere({p.x, p.y, p.z}, {kLight.x, kLight.y, kLight.z}, kLightRadius,
                                                       {kOccluder.x, kOccluder.y, kOccluder.z}, kOccluderRadius);
      const double d = img.at(i, j).r - exact;
      se += d * d;
    }
  return std::sqrt(se / (kSize * kSize));
}

void run(benchmark::State& state, ShadowMode mode) {
  Scene s = occluderScene();
  s.render.shadows = mode;
  s.render.coneBuffer = static_cast<int>(state.range(0));
  s.render.shadowSamples = static_cast<int>(state.range(0));
  RenderOptions o;
  o.aov = Aov::Visibility;
  o.threads = 1;
  double seconds = 0, rmse = 0;
  for (auto _ : state) {
    const RenderResult r = renderScene(s, o);
    seconds += r.renderSeconds;
    state.SetIterationTime(r.renderSeconds);
    rmse = rmseAgainstExact(s, r.image);
  }
  state.counters["rmse"] = rmse;
  state.counters["ms_per_image"] = 1e3 * seconds / static_cast<double>(state.iterations());
  state.counters["us_per_pixel"] = 1e6 * seconds / static_cast<double>(state.iterations()) / (kSize * kSize);
}

void BM_ShadowQualityCone(benchmark::State& state) { run(state, ShadowMode::Cone); }
void BM_ShadowQualityRays(benchmark::State& state) { run(state, ShadowMode::Rays); }

}  // namespace

BENCHMARK(BM_ShadowQualityCone)->Arg(16)->Arg(32)->Arg(64)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ShadowQualityRays)->Arg(16)->Arg(64)->Arg(256)->Arg(1024)->UseManualTime()->Unit(benchmark::kMillisecond);
