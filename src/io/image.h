// A plain in-memory RGB image of linear radiance values.
#pragma once

#include <cassert>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/color.h"

namespace ct {

/// Row-major image of linear RGB values; row 0 is the top row, x grows to the right.
struct Image {
  int width = 0, height = 0;
  std::vector<Color> pixels;  ///< width * height entries, index y * width + x

  Image() = default;
  /// A width x height image with every pixel set to `fill`. Throws std::invalid_argument for negative sizes.
  Image(int w, int h, Color fill = {}) : width(w), height(h) {
    if (w < 0 || h < 0)
      throw std::invalid_argument("image size must be non-negative, got " + std::to_string(w) + "x" +
                                  std::to_string(h));
    pixels.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), fill);
  }

  /// Pixel (x, y) with 0 <= x < width, 0 <= y < height (checked by assert only).
  Color& at(int x, int y) {
    assert(x >= 0 && x < width && y >= 0 && y < height);
    return pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)];
  }
  const Color& at(int x, int y) const {
    assert(x >= 0 && x < width && y >= 0 && y < height);
    return pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)];
  }
};

}  // namespace ct
