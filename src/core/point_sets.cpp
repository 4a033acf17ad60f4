// Jittered strata and the Owen-scrambled Sobol (0,2)-sequence.
#include "core/point_sets.h"

#include <bit>
#include <cmath>

#include "core/rng.h"

namespace ct {
namespace {

/// Float uniform in the stratum [i/n, (i+1)/n) from t in [0,1), corrected so that rounding never leaves the
/// stratum as a real number (v * n is exact in double for n < 2^29, so the floor test below is exact).
float jitterIn(int i, int n, float t) {
  float v = static_cast<float>((i + static_cast<double>(t)) / n);
  while (std::floor(static_cast<double>(v) * n) > i) v = std::nextafter(v, -INFINITY);
  while (std::floor(static_cast<double>(v) * n) < i) v = std::nextafter(v, INFINITY);
  return v;
}

uint32_t reverseBits(uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
  x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
  return (x >> 16) | (x << 16);
}

/// Second Sobol dimension: generator matrix = Pascal's triangle mod 2, i.e. direction numbers
/// v_1 = 2^31, v_{k+1} = v_k ^ (v_k >> 1) (primitive polynomial x + 1).
uint32_t sobolDim1(uint32_t index) {
  uint32_t r = 0;
  for (uint32_t v = 1u << 31; index != 0; index >>= 1, v ^= v >> 1)
    if (index & 1u) r ^= v;
  return r;
}

float toUnitFloat(uint32_t x) { return static_cast<float>(x >> 8) * 0x1p-24f; }

}  // namespace

uint32_t owenScramble(uint32_t x, uint32_t seed) {
  // Work on the bit-reversed value so "bits above" become "bits below"; then adding the seed and xoring with
  // products by even constants changes each bit only as a function of lower bits (carries and even
  // multiplications only propagate upward). Constants from Burley 2020 (improved Laine-Karras permutation).
  x = reverseBits(x);
  x += seed;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return reverseBits(x);
}

namespace {

/// Per-dimension scrambling seeds derived from the caller's seed.
uint32_t dimensionSeed(uint64_t seed, int dim) {
  return static_cast<uint32_t>(hashWords(seed, 0x536f626f6cull, static_cast<uint64_t>(dim)));
}

Vec2 sobolOwen2DSeeded(uint32_t index, uint32_t s0, uint32_t s1) {
  const uint32_t x = owenScramble(reverseBits(index), s0);  // van der Corput radical inverse
  const uint32_t y = owenScramble(sobolDim1(index), s1);
  return {toUnitFloat(x), toUnitFloat(y)};
}

}  // namespace

Vec2 sobolOwen2D(uint32_t index, uint64_t seed) {
  return sobolOwen2DSeeded(index, dimensionSeed(seed, 0), dimensionSeed(seed, 1));
}

void sobolPoints2D(int n, uint64_t seed, Vec2* out) {
  const uint32_t s0 = dimensionSeed(seed, 0), s1 = dimensionSeed(seed, 1);
  for (int i = 0; i < n; ++i) out[i] = sobolOwen2DSeeded(static_cast<uint32_t>(i), s0, s1);
}

void jitteredGrid2D(int k, uint64_t seed, Vec2* out) {
  Rng rng(hashWords(seed, 0x4a6974746572ull, static_cast<uint64_t>(k)));
  for (int j = 0; j < k; ++j)
    for (int i = 0; i < k; ++i) {
      const float tx = rng.nextFloat(), ty = rng.nextFloat();
      out[j * k + i] = {jitterIn(i, k, tx), jitterIn(j, k, ty)};
    }
}

void stratifiedPoints2D(int n, uint64_t seed, Vec2* out) {
  if (n <= 0) return;
  // n = 4^j: the Owen-scrambled Sobol (0, 2j, 2)-net. Its elementary intervals include the k x k grid cells
  // (k = 2^j), so it is exactly as stratified as a jittered grid, and more (every 1/n-volume box of any aspect
  // holds one point): measured 1.6x lower error at equal n on penumbrae. Other squares: the jittered grid.
  const bool powerOf4 = (n & (n - 1)) == 0 && (std::countr_zero(static_cast<unsigned>(n)) % 2) == 0;
  const int k = static_cast<int>(std::lround(std::sqrt(static_cast<double>(n))));
  if (k * k == n && !powerOf4)
    jitteredGrid2D(k, seed, out);
  else
    sobolPoints2D(n, seed, out);
}

void stratifiedPoints1D(int n, uint64_t seed, float* out) {
  Rng rng(hashWords(seed, 0x31442d6a6974ull, static_cast<uint64_t>(n)));
  for (int i = 0; i < n; ++i) out[i] = jitterIn(i, n, rng.nextFloat());
}

}  // namespace ct
