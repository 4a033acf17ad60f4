#include "bench/bench_math.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ct {
namespace {

/// Linear interpolation of y at x over points sorted by x, extending the end segments; inputs already in log.
Interpolated interpolateSorted(const std::vector<std::pair<double, double>>& pts, double x) {
  if (pts.empty()) return {};
  if (pts.size() == 1) return {pts[0].second, x != pts[0].first};
  size_t i = 1;
  while (i + 1 < pts.size() && pts[i].first < x) ++i;
  const auto [x0, y0] = pts[i - 1];
  const auto [x1, y1] = pts[i];
  const double f = x1 != x0 ? (x - x0) / (x1 - x0) : 0.0;
  return {y0 + f * (y1 - y0), x < pts.front().first || x > pts.back().first};
}

std::vector<std::pair<double, double>> logPoints(const std::vector<SweepPoint>& sweep, bool samples) {
  std::vector<std::pair<double, double>> pts;
  for (const SweepPoint& p : sweep) {
    const double y = samples ? p.samples : p.rmse;
    if (p.seconds > 0 && y > 0) pts.emplace_back(std::log(p.seconds), std::log(y));
  }
  std::sort(pts.begin(), pts.end());
  return pts;
}

}  // namespace

EqualQuality equalQualitySpeedup(const std::vector<SweepPoint>& sweep, double seconds, double rmse) {
  if (sweep.empty()) throw std::invalid_argument("equalQualitySpeedup: empty sweep");
  if (!(seconds > 0)) throw std::invalid_argument("equalQualitySpeedup: seconds must be > 0");
  const SweepPoint* best = nullptr;
  double slowest = 0;
  for (const SweepPoint& p : sweep) {
    slowest = std::max(slowest, p.seconds);
    if (p.rmse <= rmse && (!best || p.seconds < best->seconds)) best = &p;
  }
  if (!best) return {slowest / seconds, true, std::nullopt};
  return {best->seconds / seconds, false, best->samples};
}

std::optional<BracketedEqualQuality> bracketedEqualQuality(const std::vector<SweepPoint>& sweep, double seconds,
                                                           double rmse) {
  if (!(seconds > 0)) throw std::invalid_argument("bracketedEqualQuality: seconds must be > 0");
  std::vector<SweepPoint> pts;
  for (const SweepPoint& p : sweep)
    if (p.seconds > 0 && p.rmse > 0) pts.push_back(p);
  // In sample order, the variable the sweep sets (times of close runs may swap by noise).
  std::stable_sort(pts.begin(), pts.end(),
                   [](const SweepPoint& a, const SweepPoint& b) { return a.samples < b.samples; });
  const auto reach = std::find_if(pts.begin(), pts.end(), [&](const SweepPoint& p) { return p.rmse <= rmse; });
  if (reach == pts.end() || reach == pts.begin()) return std::nullopt;
  const SweepPoint &lo = *(reach - 1), &hi = *reach;
  BracketedEqualQuality q;
  q.below = {lo.seconds / seconds, true, lo.samples};
  q.above = {hi.seconds / seconds, false, hi.samples};
  // log t is linear in log rmse between the two; lo.rmse > rmse >= hi.rmse (a rounded-away gap: take hi).
  const double gap = std::log(lo.rmse / hi.rmse);
  const double u = gap > 0 ? std::log(lo.rmse / rmse) / gap : 1.0;
  q.speedup = std::exp(std::log(lo.seconds) + u * (std::log(hi.seconds) - std::log(lo.seconds))) / seconds;
  return q;
}

std::optional<AffineTime> fitAffineTime(const std::vector<SweepPoint>& sweep) {
  // Weighted least squares of t ~ a + b n with weights 1 / t^2 (timing noise is relative): the normal equations
  // of sum ((a + b n - t) / t)^2.
  double s00 = 0, s01 = 0, s11 = 0, r0 = 0, r1 = 0;
  int points = 0;
  for (const SweepPoint& p : sweep) {
    if (!(p.samples > 0 && p.seconds > 0)) continue;
    const double w = 1.0 / (p.seconds * p.seconds), x = p.samples;
    s00 += w;
    s01 += w * x;
    s11 += w * x * x;
    r0 += w * p.seconds;
    r1 += w * x * p.seconds;
    ++points;
  }
  const double det = s00 * s11 - s01 * s01;
  if (points < 2 || !(det > 1e-12 * s00 * s11)) return std::nullopt;
  const AffineTime fit{(s11 * r0 - s01 * r1) / det, (s00 * r1 - s01 * r0) / det};
  if (!(fit.perSample > 0) || fit.fixed < 0) return std::nullopt;
  return fit;
}

std::optional<ModelEqualQuality> noiseModelSpeedup(const std::vector<SweepPoint>& sweep, double seconds, double rmse,
                                                   int referenceSamples) {
  if (!(seconds > 0)) throw std::invalid_argument("noiseModelSpeedup: seconds must be > 0");
  if (referenceSamples <= 0) throw std::invalid_argument("noiseModelSpeedup: referenceSamples must be > 0");
  const SweepPoint *most = nullptr, *next = nullptr;  // the runs of most and second most samples
  for (const SweepPoint& p : sweep) {
    if (!(p.samples > 0 && p.seconds > 0 && p.rmse > 0)) continue;
    if (!most || p.samples > most->samples) {
      next = most;
      most = &p;
    } else if (p.samples < most->samples && (!next || p.samples > next->samples)) {
      next = &p;
    }
  }
  if (!most || !next) return std::nullopt;
  const auto varianceOf = [&](const SweepPoint& p) {
    return p.rmse * p.rmse / (1.0 / p.samples + 1.0 / referenceSamples);
  };
  const double v = varianceOf(*most);
  // The model holds only where the error is noise falling as 1/n: stratified shadow rays on smooth penumbrae fall
  // faster, and a part held fixed (64 shadow rays beside the glossy ones) not at all.
  if (std::fabs(varianceOf(*next) - v) > kNoiseModelTolerance * v) return std::nullopt;
  const double bias2 = rmse * rmse - v / referenceSamples;
  if (!(bias2 > 0)) return std::nullopt;
  const double n = v / bias2;
  const std::optional<AffineTime> fit = fitAffineTime(sweep);
  const double raySeconds = fit ? fit->fixed + fit->perSample * n : most->seconds * (n / most->samples);
  return ModelEqualQuality{raySeconds / seconds, n};
}

Interpolated rmseAtTime(const std::vector<SweepPoint>& sweep, double at) {
  if (!(at > 0)) throw std::invalid_argument("rmseAtTime: time must be > 0");
  const auto pts = logPoints(sweep, false);
  if (pts.empty()) return {};
  const Interpolated r = interpolateSorted(pts, std::log(at));
  return {std::exp(r.value), r.extrapolated};
}

int samplesAtTime(const std::vector<SweepPoint>& sweep, double at, int maxSamples) {
  if (sweep.empty()) throw std::invalid_argument("samplesAtTime: empty sweep");
  if (!(at > 0)) throw std::invalid_argument("samplesAtTime: time must be > 0");
  const auto pts = logPoints(sweep, true);
  if (pts.empty()) return 1;
  const double s = std::exp(interpolateSorted(pts, std::log(at)).value);
  return static_cast<int>(std::clamp(std::round(s), 1.0, static_cast<double>(std::max(1, maxSamples))));
}

uint64_t fnv1a64(const std::string& bytes, uint64_t h) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

double leastSquaresSlope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = double(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t k = 0; k < x.size(); ++k) {
    sx += x[k];
    sy += y[k];
    sxx += x[k] * x[k];
    sxy += x[k] * y[k];
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace ct
