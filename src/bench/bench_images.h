// Picture helpers for the bench report: integer upscaling, side-by-side composition and a shared heatmap scale.
#pragma once

#include <vector>

#include "io/image.h"

namespace ct {

/// Each pixel repeated factor x factor times (nearest neighbour), so small bench images stay readable.
/// factor >= 1 (values below are treated as 1).
Image upscaleNearest(const Image& img, int factor);

/// The images left to right, top-aligned, separated by `gap` pixel columns of `gapColor`; the height is the
/// tallest image's, shorter images are padded below with `gapColor`. An empty list gives an empty image.
Image sideBySide(const std::vector<const Image*>& images, int gap, Color gapColor);

/// The w x h pixels of `img` from (x0, y0), clamped to the image (an empty image when nothing is left).
Image cropImage(const Image& img, int x0, int y0, int w, int h);

/// The q-quantile (q in [0, 1]) of the per-pixel luminance error |lum(a) - lum(ref)| (Rec. 709 weights),
/// over finite errors only; 0 when there are none. Throws std::invalid_argument when sizes differ.
double luminanceErrorQuantile(const Image& a, const Image& ref, double q);

}  // namespace ct
