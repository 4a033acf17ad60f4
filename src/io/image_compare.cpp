// Image metrics: RMSE, PSNR, mean relative luminance error, SSIM (Wang et al. 2004), structured error; error heatmap.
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

// SSIM window (Wang et al. 2004, §III-C): 11x11 circular-symmetric Gaussian, sigma 1.5 (radius 3 sigma = 5).
constexpr double kSsimSigma = 1.5;

/// Separable Gaussian blur of sigma `sigma` px of a w x h field, truncated at 3 sigma (at least 1 px), the window
/// truncated at the borders and renormalised: the truncated 2D kernel is the product of the truncated 1D kernels,
/// so normalising each pass normalises it.
std::vector<double> gaussianBlur(const std::vector<double>& src, int w, int h, double sigma) {
  const int r = std::max(1, static_cast<int>(std::ceil(3 * sigma)));
  std::vector<double> k(2 * static_cast<std::size_t>(r) + 1);
  for (int i = -r; i <= r; ++i) k[i + r] = std::exp(-(i * i) / (2 * sigma * sigma));
  std::vector<double> tmp(src.size()), dst(src.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double sum = 0, wsum = 0;
      for (int i = std::max(-r, -x); i <= std::min(r, w - 1 - x); ++i) {
        sum += k[i + r] * src[std::size_t(y) * w + (x + i)];
        wsum += k[i + r];
      }
      tmp[std::size_t(y) * w + x] = sum / wsum;
    }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double sum = 0, wsum = 0;
      for (int i = std::max(-r, -y); i <= std::min(r, h - 1 - y); ++i) {
        sum += k[i + r] * tmp[std::size_t(y + i) * w + x];
        wsum += k[i + r];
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
  const auto blur = [&](const std::vector<double>& field) { return gaussianBlur(field, w, h, kSsimSigma); };
  const std::vector<double> muA = blur(la), muB = blur(lb);
  const std::vector<double> eAA = blur(aa), eBB = blur(bb), eAB = blur(ab);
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

StructuredError structuredError(const Image& test, const Image& ref, int block, double sigma) {
  requireSameSize(test, ref);
  if (test.pixels.empty()) throw std::invalid_argument("cannot compare empty images");
  StructuredError out;
  const std::size_t n = test.pixels.size();
  double se = 0;
  for (float Color::*channel : {&Color::r, &Color::g, &Color::b}) {
    std::vector<double> a(n), b(n);
    for (std::size_t i = 0; i < n; ++i) a[i] = test.pixels[i].*channel, b[i] = ref.pixels[i].*channel;
    a = gaussianBlur(a, test.width, test.height, sigma);
    b = gaussianBlur(b, test.width, test.height, sigma);
    for (std::size_t i = 0; i < n; ++i) se += (a[i] - b[i]) * (a[i] - b[i]);
  }
  out.blurredRmse = std::sqrt(se / (3.0 * double(n)));
  std::vector<double> errors;
  for (int y0 = 0; y0 < ref.height; y0 += block)
    for (int x0 = 0; x0 < ref.width; x0 += block) {
      double st = 0, sr = 0;
      int count = 0;
      for (int y = y0; y < std::min(ref.height, y0 + block); ++y)
        for (int x = x0; x < std::min(ref.width, x0 + block); ++x, ++count) {
          st += test.at(x, y).luminance();
          sr += ref.at(x, y).luminance();
        }
      errors.push_back(std::fabs(st - sr) / count / (sr / count + 0.01));
    }
  std::sort(errors.begin(), errors.end());
  out.blockMax = errors.back();
  out.blockP99 = errors[std::min(errors.size() - 1, std::size_t(std::ceil(0.99 * double(errors.size()))) - 1)];
  return out;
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
