#include "core/point_sets.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include "core/rng.h"

using namespace ct;

namespace {

/// Index of the dyadic interval of length 2^-bits holding v (exact: v is a float, the product is exact in double).
int dyadicCell(float v, int bits) { return static_cast<int>(std::floor(static_cast<double>(v) * (1 << bits))); }

/// Counts of points per elementary interval [a/2^j, (a+1)/2^j) x [b/2^(m-j), (b+1)/2^(m-j)).
std::vector<int> elementaryCounts(const std::vector<Vec2>& p, int m, int j) {
  std::vector<int> c(static_cast<size_t>(1) << m, 0);
  for (const Vec2& q : p) c[(static_cast<size_t>(dyadicCell(q.x, j)) << (m - j)) + dyadicCell(q.y, m - j)]++;
  return c;
}

bool inUnitSquare(const Vec2& q) { return q.x >= 0.0f && q.x < 1.0f && q.y >= 0.0f && q.y < 1.0f; }

}  // namespace

TEST(PointSets, JitteredGridHasOnePointPerCell) {
  std::vector<Vec2> p(256);
  for (int k = 2; k <= 16; ++k) {
    for (uint64_t seed : {0ull, 1ull, 12345ull}) {
      stratifiedPoints2D(k * k, seed, p.data());
      std::vector<int> count(static_cast<size_t>(k * k), 0);
      for (int i = 0; i < k * k; ++i) {
        ASSERT_TRUE(inUnitSquare(p[i]));
        const int cx = static_cast<int>(std::floor(static_cast<double>(p[i].x) * k));
        const int cy = static_cast<int>(std::floor(static_cast<double>(p[i].y) * k));
        if ((k & (k - 1)) != 0) {  // jittered grid: documented row-major cell order (k = 2^j: a Sobol net)
          EXPECT_EQ(cx, i % k);
          EXPECT_EQ(cy, i / k);
        }
        count[cy * k + cx]++;
      }
      for (int c : count) EXPECT_EQ(c, 1) << "k " << k;
    }
  }
}

TEST(PointSets, OneDimensionalStrata) {
  std::vector<float> v(1000);
  for (int n : {1, 2, 3, 7, 16, 100, 999, 1000}) {
    stratifiedPoints1D(n, 42, v.data());
    for (int i = 0; i < n; ++i) {
      ASSERT_EQ(static_cast<int>(std::floor(static_cast<double>(v[i]) * n)), i) << "n " << n;
      ASSERT_LT(v[i], 1.0f);
    }
  }
}

TEST(PointSets, SobolPowerOfTwoIsZeroMTwoNet) {
  std::vector<Vec2> p;
  for (int m = 0; m <= 10; ++m) {
    const int n = 1 << m;
    p.resize(n);
    for (uint64_t seed : {0ull, 7ull, 0xdeadbeefull}) {
      sobolPoints2D(n, seed, p.data());
      for (const Vec2& q : p) ASSERT_TRUE(inUnitSquare(q));
      for (int j = 0; j <= m; ++j)
        for (int c : elementaryCounts(p, m, j)) ASSERT_EQ(c, 1) << "m " << m << " j " << j << " seed " << seed;
      // Every aligned block of 2^m points of the sequence is a net too.
      for (int i = 0; i < n; ++i) p[i] = sobolOwen2D(static_cast<uint32_t>(3 * n + i), seed);
      for (int j = 0; j <= m; ++j)
        for (int c : elementaryCounts(p, m, j)) ASSERT_EQ(c, 1) << "block 3, m " << m << " j " << j;
    }
  }
}

// Non-square n uses the first n Sobol points. With m = floor(log2 n): the first 2^m points put exactly one point in
// each elementary interval of volume 2^-m and the remaining n - 2^m < 2^m (part of the next net block) at most
// one more, so every such interval holds 1 or 2 points. An x-stratum of width 1/n < 2^-m meets at most two
// intervals of width 2^-m, so it holds at most 4 points (each of the two blocks contributes <= 2).
TEST(PointSets, NonSquareCountsAreWellSpread) {
  std::vector<Vec2> p, s;
  for (int n : {2, 3, 5, 6, 7, 10, 12, 20, 33, 50, 63, 65, 99, 200, 300, 500, 1000, 1023}) {
    p.resize(n);
    s.resize(n);
    stratifiedPoints2D(n, 99, p.data());
    sobolPoints2D(n, 99, s.data());
    int m = 0;
    while ((2 << m) <= n) ++m;
    for (int i = 0; i < n; ++i) {
      ASSERT_TRUE(inUnitSquare(p[i]));
      ASSERT_EQ(p[i].x, s[i].x);  // the documented choice for non-square n
      ASSERT_EQ(p[i].y, s[i].y);
    }
    for (int j = 0; j <= m; ++j)
      for (int c : elementaryCounts(p, m, j)) {
        EXPECT_GE(c, 1) << "n " << n;
        EXPECT_LE(c, 2) << "n " << n;
      }
    std::vector<int> cx(n, 0), cy(n, 0);
    for (const Vec2& q : p) {
      cx[static_cast<int>(std::floor(static_cast<double>(q.x) * n))]++;
      cy[static_cast<int>(std::floor(static_cast<double>(q.y) * n))]++;
    }
    for (int i = 0; i < n; ++i) {
      EXPECT_LE(cx[i], 4) << "n " << n;
      EXPECT_LE(cy[i], 4) << "n " << n;
    }
  }
}

TEST(PointSets, DeterministicPerSeedAndDistinctAcrossSeeds) {
  for (int n : {16, 64, 10, 99}) {  // jittered and Sobol paths
    std::vector<Vec2> a(n), b(n), c(n);
    stratifiedPoints2D(n, 5, a.data());
    stratifiedPoints2D(n, 5, b.data());
    stratifiedPoints2D(n, 6, c.data());
    int same = 0;
    for (int i = 0; i < n; ++i) {
      EXPECT_EQ(a[i].x, b[i].x);
      EXPECT_EQ(a[i].y, b[i].y);
      same += a[i].x == c[i].x || a[i].y == c[i].y;
    }
    EXPECT_EQ(same, 0) << "n " << n;
  }
  std::vector<float> u(50), v(50);
  stratifiedPoints1D(50, 1, u.data());
  stratifiedPoints1D(50, 2, v.data());
  int same = 0;
  for (int i = 0; i < 50; ++i) same += u[i] == v[i];
  EXPECT_EQ(same, 0);
}

TEST(PointSets, OwenScrambleIsNested) {
  // Top j bits of the output depend only on the top j bits of the input, and map prefixes one-to-one.
  Rng rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const uint32_t seed = rng.nextU32();
    for (int j : {1, 4, 8, 12}) {
      std::set<uint32_t> images;
      for (uint32_t prefix = 0; prefix < (1u << j); ++prefix) {
        const uint32_t base = prefix << (32 - j);
        const uint32_t image = owenScramble(base, seed) >> (32 - j);
        for (int k = 0; k < 4; ++k) {
          const uint32_t lowBits = rng.nextU32() >> j;
          ASSERT_EQ(owenScramble(base | lowBits, seed) >> (32 - j), image);
        }
        images.insert(image);
      }
      EXPECT_EQ(images.size(), size_t{1} << j);
    }
  }
  // Different seeds scramble differently.
  EXPECT_NE(owenScramble(0x80000000u, 1), owenScramble(0x80000000u, 2));
}
