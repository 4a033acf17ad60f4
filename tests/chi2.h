// Chi-square goodness-of-fit helper for direction samplers (header-only, tests only).
// Samples are binned over (cos theta, phi) in the sampler's local frame; expected counts come from integrating
// the pdf (solid-angle measure) over each bin with composite Simpson; bins with expected count < 5 are pooled
// (smallest first), and the statistic's p-value comes from the regularized upper incomplete gamma function.
// The approach follows pbrt-v4's bsdfs_test and Mitsuba's chi2 test; this code is our own.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <vector>

#include "core/math.h"
#include "core/rng.h"

namespace ct::chi2 {

/// Regularized upper incomplete gamma Q(a, x) = Gamma(a, x) / Gamma(a), a > 0, x >= 0.
/// Series for P when x < a + 1, continued fraction (modified Lentz) for Q otherwise.
inline double regularizedGammaQ(double a, double x) {
  if (x <= 0.0) return 1.0;
  const double logPrefactor = -x + a * std::log(x) - std::lgamma(a);
  if (x < a + 1.0) {
    // P(a, x) = e^-x x^a / Gamma(a+1) * sum_n x^n / ((a+1)...(a+n))
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 100000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (term < sum * 1e-17) break;
    }
    return std::max(0.0, 1.0 - sum * std::exp(logPrefactor));
  }
  // Q(a, x) = e^-x x^a / Gamma(a) * 1 / (x + 1 - a - 1(1-a)/(x + 3 - a - 2(2-a)/(x + 5 - a - ...)))
  const double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 100000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::fabs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1.0) < 1e-16) break;
  }
  return std::exp(logPrefactor) * h;
}

/// Upper-tail p-value of a chi-square statistic with `dof` degrees of freedom.
inline double chi2PValue(double statistic, double dof) { return regularizedGammaQ(0.5 * dof, 0.5 * statistic); }

/// Per-test significance giving family-wise significance `alpha` over `numTests` independent tests (Sidak).
inline double sidakSignificance(double alpha, int numTests) { return 1.0 - std::pow(1.0 - alpha, 1.0 / numTests); }

/// Bins: cosBins equal bands of cos theta over [cosLo, 1] (equal solid angle) times phiBins sectors, plus one
/// extra cell for everything with cos theta < cosLo (when cosLo > -1). `simpson` even intervals per bin side.
struct Binning {
  int cosBins = 20;
  int phiBins = 40;
  double cosLo = -1.0;
  int simpson = 8;
};

struct Result {
  double statistic = 0;
  int dof = 0;
  double pValue = 0;
  int cells = 0;        ///< cells after pooling
  std::string message;  ///< non-empty on a hard failure (NaN sample, samples where the pdf integrates to 0)
  bool passes(double significance) const { return message.empty() && pValue > significance; }
};

inline Vec3 directionFrom(double z, double phi) {
  const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {static_cast<float>(s * std::cos(phi)), static_cast<float>(s * std::sin(phi)), static_cast<float>(z)};
}

/// Composite 2-D Simpson of pdf over z in [z0, z1], phi in [p0, p1] (the solid-angle element is dz dphi).
template <class Pdf>
double integrateRect(const Pdf& pdf, double z0, double z1, double p0, double p1, int nz, int np) {
  const double hz = (z1 - z0) / nz, hp = (p1 - p0) / np;
  double sum = 0;
  for (int i = 0; i <= nz; ++i) {
    const double wz = (i == 0 || i == nz) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    for (int j = 0; j <= np; ++j) {
      const double wp = (j == 0 || j == np) ? 1.0 : (j % 2 ? 4.0 : 2.0);
      sum += wz * wp * static_cast<double>(pdf(directionFrom(z0 + i * hz, p0 + j * hp)));
    }
  }
  return sum * hz * hp / 9.0;
}

/// Composite 2-D midpoint rule (never evaluates the edges: used below cosLo, where the pdf may jump at the edge).
template <class Pdf>
double integrateMidpoint(const Pdf& pdf, double z0, double z1, double p0, double p1, int nz, int np) {
  const double hz = (z1 - z0) / nz, hp = (p1 - p0) / np;
  double sum = 0;
  for (int i = 0; i < nz; ++i)
    for (int j = 0; j < np; ++j)
      sum += static_cast<double>(pdf(directionFrom(z0 + (i + 0.5) * hz, p0 + (j + 0.5) * hp)));
  return sum * hz * hp;
}

/// Expected counts for nSamples samples: cosBins * phiBins band-major cells, then the "below cosLo" cell.
template <class Pdf>
std::vector<double> expectedCounts(const Pdf& pdf, const Binning& b, double nSamples) {
  std::vector<double> e(static_cast<size_t>(b.cosBins * b.phiBins + 1), 0.0);
  const double dz = (1.0 - b.cosLo) / b.cosBins, dp = 2.0 * kPiD / b.phiBins;
  for (int i = 0; i < b.cosBins; ++i)
    for (int j = 0; j < b.phiBins; ++j)
      e[i * b.phiBins + j] = nSamples * integrateRect(pdf, b.cosLo + i * dz, b.cosLo + (i + 1) * dz, j * dp,
                                                      (j + 1) * dp, b.simpson, b.simpson);
  if (b.cosLo > -1.0) e.back() = nSamples * integrateMidpoint(pdf, -1.0, b.cosLo, 0.0, 2.0 * kPiD, 4000, 64);
  return e;
}

/// Cell index of a direction for Binning b (the last cell is "below cosLo").
inline int cellOf(const Vec3& d, const Binning& b) {
  const double z = std::clamp(static_cast<double>(d.z), -1.0, 1.0);
  if (z < b.cosLo) return b.cosBins * b.phiBins;
  const int i = std::min(static_cast<int>((z - b.cosLo) / (1.0 - b.cosLo) * b.cosBins), b.cosBins - 1);
  double phi = std::atan2(static_cast<double>(d.y), static_cast<double>(d.x));
  if (phi < 0) phi += 2.0 * kPiD;
  const int j = std::min(static_cast<int>(phi / (2.0 * kPiD) * b.phiBins), b.phiBins - 1);
  return i * b.phiBins + j;
}

/// Pearson chi-square of observed vs expected counts, pooling cells with expected < 5 (smallest first; a pool that
/// is still small when the first large cell is reached is merged into it).
inline Result testCounts(const std::vector<double>& observed, const std::vector<double>& expected) {
  Result r;
  std::vector<size_t> order(expected.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return expected[a] < expected[b]; });
  double poolO = 0, poolE = 0;
  auto addCell = [&](double o, double e) {
    r.statistic += (o - e) * (o - e) / e;
    ++r.cells;
  };
  for (size_t k : order) {
    const double o = observed[k], e = expected[k];
    if (e <= 0.0) {
      if (o > 0.0) r.message = "samples fell in a cell where the pdf integrates to zero";
      continue;
    }
    if (e < 5.0) {
      poolO += o;
      poolE += e;
      if (poolE >= 5.0) {
        addCell(poolO, poolE);
        poolO = poolE = 0;
      }
      continue;
    }
    addCell(o + poolO, e + poolE);
    poolO = poolE = 0;
  }
  if (poolE > 0.0) addCell(poolO, poolE);
  r.dof = r.cells - 1;
  r.pValue = r.dof > 0 ? chi2PValue(r.statistic, r.dof) : 0.0;
  if (r.dof <= 0 && r.message.empty()) r.message = "fewer than two cells";
  return r;
}

/// Draws nSamples directions sample(Vec2 u) with u uniform from an Rng seeded by `seed`, bins them and tests
/// them against pdf(Vec3) (solid-angle measure).
template <class Sample, class Pdf>
Result run(const Sample& sample, const Pdf& pdf, int nSamples, uint64_t seed, const Binning& b) {
  std::vector<double> observed(static_cast<size_t>(b.cosBins * b.phiBins + 1), 0.0);
  Rng rng(seed);
  for (int s = 0; s < nSamples; ++s) {
    const Vec2 u{rng.nextFloat(), rng.nextFloat()};
    const Vec3 d = sample(u);
    if (!isFinite(d)) {
      Result bad;
      bad.message = "non-finite sample";
      return bad;
    }
    observed[static_cast<size_t>(cellOf(d, b))] += 1.0;
  }
  return testCounts(observed, expectedCounts(pdf, b, nSamples));
}

}  // namespace ct::chi2
