#include "bench/bench_images.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ct {

Image upscaleNearest(const Image& img, int factor) {
  const int f = std::max(1, factor);
  Image out(img.width * f, img.height * f);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) out.at(x, y) = img.at(x / f, y / f);
  return out;
}

Image sideBySide(const std::vector<const Image*>& images, int gap, Color gapColor) {
  if (images.empty()) return Image();
  int width = 0, height = 0;
  for (const Image* img : images) {
    width += img->width;
    height = std::max(height, img->height);
  }
  width += gap * static_cast<int>(images.size() - 1);
  Image out(width, height, gapColor);
  int x0 = 0;
  for (const Image* img : images) {
    for (int y = 0; y < img->height; ++y)
      for (int x = 0; x < img->width; ++x) out.at(x0 + x, y) = img->at(x, y);
    x0 += img->width + gap;
  }
  return out;
}

Image cropImage(const Image& img, int x0, int y0, int w, int h) {
  x0 = std::clamp(x0, 0, img.width);
  y0 = std::clamp(y0, 0, img.height);
  w = std::clamp(w, 0, img.width - x0);
  h = std::clamp(h, 0, img.height - y0);
  Image out(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) out.at(x, y) = img.at(x0 + x, y0 + y);
  return out;
}

double luminanceErrorQuantile(const Image& a, const Image& ref, double q) {
  if (a.width != ref.width || a.height != ref.height)
    throw std::invalid_argument("luminanceErrorQuantile: sizes differ");
  auto lum = [](const Color& c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; };
  std::vector<double> err;
  err.reserve(a.pixels.size());
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    const double e = std::abs(lum(a.pixels[i]) - lum(ref.pixels[i]));
    if (std::isfinite(e)) err.push_back(e);
  }
  if (err.empty()) return 0;
  const size_t k = static_cast<size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(err.size() - 1) + 0.5);
  std::nth_element(err.begin(), err.begin() + static_cast<std::ptrdiff_t>(k), err.end());
  return err[k];
}

}  // namespace ct
