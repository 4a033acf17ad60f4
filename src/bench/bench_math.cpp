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

/// Separable Gaussian blur of sigma `sigma` px, truncated at 3 sigma, weights renormalised at the borders.
Image gaussianBlur(const Image& in, double sigma) {
  const int r = std::max(1, int(std::ceil(3 * sigma)));
  std::vector<double> k(2 * r + 1);
  for (int d = -r; d <= r; ++d) k[d + r] = std::exp(-0.5 * d * d / (sigma * sigma));
  auto pass = [&](const Image& src, bool horizontal) {
    Image out(src.width, src.height);
    for (int y = 0; y < src.height; ++y)
      for (int x = 0; x < src.width; ++x) {
        double c[3] = {0, 0, 0}, wsum = 0;
        for (int d = -r; d <= r; ++d) {
          const int xx = horizontal ? x + d : x, yy = horizontal ? y : y + d;
          if (xx < 0 || yy < 0 || xx >= src.width || yy >= src.height) continue;
          const Color& p = src.at(xx, yy);
          const double w = k[d + r];
          c[0] += w * p.r;
          c[1] += w * p.g;
          c[2] += w * p.b;
          wsum += w;
        }
        out.at(x, y) = Color(float(c[0] / wsum), float(c[1] / wsum), float(c[2] / wsum));
      }
    return out;
  };
  return pass(pass(in, true), false);
}

}  // namespace

StructuredError structuredError(const Image& test, const Image& ref, int block, double sigma) {
  if (test.width != ref.width || test.height != ref.height)
    throw std::invalid_argument(
        fmt::format("sizes differ: {}x{} vs {}x{}", test.width, test.height, ref.width, ref.height));
  if (test.pixels.empty()) throw std::invalid_argument("empty images");
  StructuredError out;
  const Image a = gaussianBlur(test, sigma), b = gaussianBlur(ref, sigma);
  double se = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    const double dr = a.pixels[i].r - b.pixels[i].r, dg = a.pixels[i].g - b.pixels[i].g,
                 db = a.pixels[i].b - b.pixels[i].b;
    se += dr * dr + dg * dg + db * db;
  }
  out.blurredRmse = std::sqrt(se / (3.0 * a.pixels.size()));
  std::vector<double> errors;
  for (int y0 = 0; y0 < ref.height; y0 += block)
    for (int x0 = 0; x0 < ref.width; x0 += block) {
      double st = 0, sr = 0;
      int n = 0;
      for (int y = y0; y < std::min(ref.height, y0 + block); ++y)
        for (int x = x0; x < std::min(ref.width, x0 + block); ++x, ++n) {
          st += test.at(x, y).luminance();
          sr += ref.at(x, y).luminance();
        }
      errors.push_back(std::fabs(st - sr) / n / (sr / n + 0.01));
    }
  std::sort(errors.begin(), errors.end());
  out.blockMax = errors.back();
  out.blockP99 = errors[std::min(errors.size() - 1, size_t(std::ceil(0.99 * errors.size())) - 1)];
  return out;
}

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
