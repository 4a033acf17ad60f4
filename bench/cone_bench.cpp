// Micro-benchmarks of the cone buffer's inner operations at N = 64 (one shading point, one light).
#include <benchmark/benchmark.h>

#include <vector>

#include "cone/cone_buffer.h"
#include "cone/cone_hit.h"
#include "core/rng.h"

using namespace ct;

namespace {

/// Shadow cones from points on a floor to a sphere light, cycling so branch predictors see variety.
std::vector<Cone> shadowCones(int count) {
  Rng rng(1);
  std::vector<Cone> cones;
  for (int k = 0; k < count; ++k) {
    const Vec3 x{4 * rng.nextFloat() - 2, 0, 4 * rng.nextFloat() - 2};
    cones.push_back(Cone::toSphere(x, {0, 4, 0}, 1));
  }
  return cones;
}

/// Small triangles (about 1/10 of the cone's width) near the middle of each cone.
std::vector<std::array<Vec3, 3>> smallTriangles(const std::vector<Cone>& cones) {
  Rng rng(2);
  std::vector<std::array<Vec3, 3>> tris;
  for (const Cone& k : cones) {
    const Frame f = Frame::fromZ(k.axis);
    const float t = 0.5f * k.tMax, w = 0.1f * k.spread * t;
    const Vec3 c = k.origin + k.axis * t + (f.s * (rng.nextFloat() - 0.5f) + f.t * (rng.nextFloat() - 0.5f)) * (k.spread * t);
    tris.push_back({c, c + f.s * w, c + f.t * w});
  }
  return tris;
}

void BM_ConeIntersectsTriangle(benchmark::State& state) {
  const auto cones = shadowCones(256);
  const auto tris = smallTriangles(cones);
  size_t k = 0;
  for (auto _ : state) {
    const size_t i = k++ & 255, j = (i * 7) & 255;  // a mix of hits and misses
    benchmark::DoNotOptimize(coneIntersectsTriangle(cones[i], tris[j][0], tris[j][1], tris[j][2]));
  }
}
BENCHMARK(BM_ConeIntersectsTriangle);

void BM_ConeIntersectsSphere(benchmark::State& state) {
  const auto cones = shadowCones(256);
  size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(coneIntersectsSphere(cones[k++ & 255], {0.3f, 1.6f, 0.2f}, 0.4f));
}
BENCHMARK(BM_ConeIntersectsSphere);

void BM_DrawSmallTriangle(benchmark::State& state) {
  const auto cones = shadowCones(256);
  const auto tris = smallTriangles(cones);
  ConeBuffer buf(int(state.range(0)));
  size_t k = 0;
  for (auto _ : state) {
    const size_t i = k++ & 255;
    if ((i & 15) == 0) buf.reset(cones[i]);  // keep the buffer from filling up
    benchmark::DoNotOptimize(buf.drawTriangle(tris[i][0], tris[i][1], tris[i][2]));
  }
}
BENCHMARK(BM_DrawSmallTriangle)->Arg(64);

void BM_DrawLargeTriangle(benchmark::State& state) {
  // A triangle covering about half the light: the per-row span cost dominates.
  const auto cones = shadowCones(256);
  ConeBuffer buf(int(state.range(0)));
  size_t k = 0;
  for (auto _ : state) {
    const Cone& c = cones[k++ & 255];
    buf.reset(c);
    const Frame f = Frame::fromZ(c.axis);
    const float t = 0.5f * c.tMax, w = 3 * c.spread * t;
    const Vec3 m = c.origin + c.axis * t;
    benchmark::DoNotOptimize(buf.drawTriangle(m - f.s * w, m + f.s * w + f.t * 0.01f, m + f.t * w));
  }
}
BENCHMARK(BM_DrawLargeTriangle)->Arg(64);

void BM_DrawSphere(benchmark::State& state) {
  const auto cones = shadowCones(256);
  ConeBuffer buf(int(state.range(0)));
  size_t k = 0;
  for (auto _ : state) {
    buf.reset(cones[k++ & 255]);
    benchmark::DoNotOptimize(buf.drawSphere({0, 1.6f, 0}, 0.65f));
  }
}
BENCHMARK(BM_DrawSphere)->Arg(64)->Arg(128);

void BM_DrawPlane(benchmark::State& state) {
  const auto cones = shadowCones(256);
  ConeBuffer buf(int(state.range(0)));
  size_t k = 0;
  for (auto _ : state) {
    buf.reset(cones[k++ & 255]);
    benchmark::DoNotOptimize(buf.drawPlane({0, 0.3f, 0}, normalize(Vec3{1, 1, 0})));
  }
}
BENCHMARK(BM_DrawPlane)->Arg(64);

void BM_ResetBlockedFractionEmpty(benchmark::State& state) {
  const auto cones = shadowCones(256);
  ConeBuffer buf(int(state.range(0)));
  size_t k = 0;
  for (auto _ : state) {
    buf.reset(cones[k++ & 255]);
    benchmark::DoNotOptimize(buf.blockedFraction());
  }
}
BENCHMARK(BM_ResetBlockedFractionEmpty)->Arg(64);

void BM_BlockedFractionPenumbra(benchmark::State& state) {
  // A sphere covering part of the light (penumbra): the weighted sum over runs of covered pixels.
  ConeBuffer buf(int(state.range(0)));
  buf.reset(Cone::toSphere({1.2f, 0, 0.3f}, {0, 4, 0}, 1));
  buf.drawSphere({0, 1.6f, 0}, 0.65f);
  for (auto _ : state) benchmark::DoNotOptimize(buf.blockedFraction());
  state.counters["blocked"] = buf.blockedFraction();
}
BENCHMARK(BM_BlockedFractionPenumbra)->Arg(64)->Arg(128);

void BM_BlockedFractionExactWeights(benchmark::State& state) {
  ConeBuffer buf(int(state.range(0)));
  buf.reset(Cone::toSphere({1.2f, 0, 0.3f}, {0, 4, 0}, 1));
  buf.drawSphere({0, 1.6f, 0}, 0.65f);
  for (auto _ : state) benchmark::DoNotOptimize(buf.blockedFractionExact());
}
BENCHMARK(BM_BlockedFractionExactWeights)->Arg(64);

}  // namespace
