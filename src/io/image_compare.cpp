// Image metrics: RMSE, PSNR, mean relative luminance error, SSIM (Wang et al. 2004); error heatmap.
#include "io/image_compare.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/image_io.h"

namespace ct {

namespace {

void requireSameSize(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height)
    throw std::invalid_argument("sizes differ: " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                                " vs " + std::to_string(b.width) + "x" + std::to_string(b.height));
  if (a.pixels.size() != static_cast<std::size_t>(a.width) * static_cast<std::size_t>(a.height) ||
      b.pixels.size() != a.pixels.size())
    throw std::invalid_argument("image pixel count does not match its size");
}

double luminance(const Color& c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; }

// SSIM window (Wang et al. 2004, §III-C): 11x11 circular-symmetric Gaussian, sigma 1.5, separable.
constexpr int kSsimRadius = 5;
constexpr double kSsimSigma = 1.5;

/// Separable Gaussian blur of a w x h field with the window truncated at the borders and renormalised:
/// the truncated 2D kernel is the product of the truncated 1D kernels, so normalising each pass normalises it.
std::vector<double> gaussianBlur(const std::vector<double>& src, int w, int h) {
  std::array<double, 2 * kSsimRadius + 1> k{};
  for (int i = -kSsimRadius; i <= kSsimRadius; ++i)
    k[i + kSsimRadius] = std::exp(-(i * i) / (2 * kSsimSigma * kSsimSigma));
  std::vector<double> tmp(src.size()), dst(src.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double sum = 0, wsum = 0;
      for (int i = std::max(-kSsimRadius, -x); i <= std::min(kSsimRadius, w - 1 - x); ++i) {
        sum += k[i + kSsimRadius] * src[std::size_t(y) * w + (x + i)];
        wsum += k[i + kSsimRadius];
      }
      tmp[std::size_t(y) * w + x] = sum / wsum;
    }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double sum = 0, wsum = 0;
      for (int i = std::max(-kSsimRadius, -y); i <= std::min(kSsimRadius, h - 1 - y); ++i) {
        sum += k[i + kSsimRadius] * tmp[std::size_t(y + i) * w + x];
        wsum += k[i + kSsimRadius];
      }
      dst[std::size_t(y) * w + x] = sum / wsum;
    }
  return dst;
}

/// Mean SSIM of two luminance fields already clamped to [0, 1].
double meanSsim(const std::vector<double>& la, const std::vector<double>& lb, int w, int h) {
  constexpr double L = 1.0, C1 = (0.01 * L) * (0.01 * L), C2 = (0.03 * L) * (0.03 * L);
  const std::size_t n = la.size();
  std::vector<double> aa(n), bb(n), ab(n);
  for (std::size_t i = 0; i < n; ++i) {
    aa[i] = la[i] * la[i];
    bb[i] = lb[i] * lb[i];
    ab[i] = la[i] * lb[i];
  }
  const std::vector<double> muA = gaussianBlur(la, w, h), muB = gaussianBlur(lb, w, h);
  const std::vector<double> eAA = gaussianBlur(aa, w, h), eBB = gaussianBlur(bb, w, h),
                            eAB = gaussianBlur(ab, w, h);
  double sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    // Eq. (13): local means, variances and covariance from the weighted moments (eqs. 14-16).
    const double varA = eAA[i] - muA[i] * muA[i];
    const double varB = eBB[i] - muB[i] * muB[i];
    const double cov = eAB[i] - muA[i] * muB[i];
    const double num = (2 * muA[i] * muB[i] + C1) * (2 * cov + C2);
    const double den = (muA[i] * muA[i] + muB[i] * muB[i] + C1) * (varA + varB + C2);
    sum += num / den;
  }
  return sum / double(n);
}

/// Heatmap ramp in sRGB display values: black, blue, green, yellow, red at t = 0, 1/4, 1/2, 3/4, 1.
Color rampColor(double t) {
  static constexpr std::array<Color, 5> kStops{Color(0, 0, 0), Color(0, 0, 1), Color(0, 1, 0), Color(1, 1, 0),
                                               Color(1, 0, 0)};
  const double s = std::clamp(std::isnan(t) ? 1.0 : t, 0.0, 1.0) * 4.0;
  const int i = std::min(int(s), 3);
  const float f = float(s - i);
  const Color display = kStops[i] * (1 - f) + kStops[i + 1] * f;
  return Color(srgbToLinear(display.r), srgbToLinear(display.g), srgbToLinear(display.b));
}

}  // namespace

ImageMetrics compareImages(const Image& a, const Image& b) {
  requireSameSize(a, b);
  if (a.pixels.empty()) throw std::invalid_argument("cannot compare empty images");
  const std::size_t n = a.pixels.size();
  double sq = 0, rel = 0;
  std::vector<double> la(n), lb(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Color& p = a.pixels[i];
    const Color& q = b.pixels[i];
    const double dr = double(p.r) - q.r, dg = double(p.g) - q.g, db = double(p.b) - q.b;
    sq += dr * dr + dg * dg + db * db;
    const double lumA = luminance(p), lumB = luminance(q);
    rel += std::abs(lumA - lumB) / (std::max(lumB, 0.0) + 0.01);
    la[i] = std::clamp(lumA, 0.0, 1.0);
    lb[i] = std::clamp(lumB, 0.0, 1.0);
  }
  ImageMetrics m;
  const double mse = sq / (3.0 * double(n));
  m.rmse = std::sqrt(mse);
  m.psnr = mse == 0 ? std::numeric_limits<double>::infinity() : 10.0 * std::log10(1.0 / mse);
  m.meanRelError = rel / double(n);
  m.ssim = meanSsim(la, lb, a.width, a.height);
  return m;
}

Image errorHeatmap(const Image& a, const Image& b, double scale) {
  requireSameSize(a, b);
  const std::size_t n = a.pixels.size();
  std::vector<double> err(n);
  for (std::size_t i = 0; i < n; ++i) err[i] = std::abs(luminance(a.pixels[i]) - luminance(b.pixels[i]));
  if (!(scale > 0)) {
    // Robust default: the 99th percentile (nearest rank) of the finite errors, so a few fireflies do not wash
    // out the map; then the maximum; then 1 (all errors zero: the map is black, NaN/Inf pixels still red).
    std::vector<double> finite;
    finite.reserve(n);
    for (double e : err)
      if (std::isfinite(e)) finite.push_back(e);
    scale = 0;
    if (!finite.empty()) {
      const std::size_t m = finite.size();
      const std::size_t rank = std::min(m - 1, static_cast<std::size_t>(std::ceil(0.99 * double(m))) - 1);
      std::nth_element(finite.begin(), finite.begin() + std::ptrdiff_t(rank), finite.end());
      scale = finite[rank];
      if (!(scale > 0)) scale = *std::max_element(finite.begin(), finite.end());
    }
    if (!(scale > 0)) scale = 1;
  }
  Image out(a.width, a.height);
  for (std::size_t i = 0; i < n; ++i) out.pixels[i] = rampColor(err[i] / scale);
  return out;
}

}  // namespace ct
