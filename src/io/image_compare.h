// Image quality metrics (a test image against a reference) and a false-colour error heatmap.
#pragma once

#include "io/image.h"

namespace ct {

/// Quality of a test image against a reference. All computed in double precision on linear values.
struct ImageMetrics {
  /// sqrt of the mean over all pixels and the 3 channels of (a - b)^2, in linear units. 0 when identical.
  double rmse = 0;
  /// 10 log10(peak^2 / mse) with peak = 1 (linear units), in dB. +infinity when the images are identical
  /// (mse = 0); printers show it as "inf".
  double psnr = 0;
  /// Mean over pixels of |lum(a) - lum(b)| / (max(lum(b), 0) + 0.01), lum = Rec. 709 luminance of the linear
  /// values. The 0.01 keeps dark reference pixels from dividing by 0 (and damps their weight).
  double meanRelError = 0;
  /// Mean SSIM (Wang, Bovik, Sheikh, Simoncelli 2004, "Image quality assessment: from error visibility to
  /// structural similarity", eq. 13) on luminance clamped to [0, 1] first (so HDR values do not break the
  /// dynamic range L = 1). 11x11 Gaussian window with sigma 1.5, L = 1, C1 = (0.01 L)^2, C2 = (0.03 L)^2.
  /// Choice at the borders: the window is truncated to the image and its weights renormalised, and the mean
  /// is taken over every pixel (so images smaller than 11x11 work too). 1 when identical, in [-1, 1].
  double ssim = 0;
};

/// Metrics of a = test image against b = reference. Throws std::invalid_argument when sizes differ
/// ("sizes differ: 64x32 vs 32x32", a's size first) or when the images are empty.
ImageMetrics compareImages(const Image& a, const Image& b);

/// Error figures that noise averages away and bias does not, of a test image against a reference.
struct StructuredError {
  double blurredRmse = 0;  ///< RMSE (all channels) after a Gaussian blur of sigma `sigma` px of both images
  double blockP99 = 0;     ///< 99th percentile over blocks of their relative error
  double blockMax = 0;     ///< the worst block
};

/// Blocks of `block` x `block` pixels (partial ones at the right and bottom edges included); a block's relative
/// error is |mean lum(test) - mean lum(ref)| / (mean lum(ref) + 0.01), lum the Rec. 709 luminance, the 0.01 as in
/// ImageMetrics::meanRelError. The blur is separable, truncated at 3 sigma, its weights renormalised at the
/// borders (the blur of the SSIM window). Throws std::invalid_argument when the sizes differ or the images are
/// empty, as compareImages.
StructuredError structuredError(const Image& test, const Image& ref, int block = 8, double sigma = 2.0);

/// Per-pixel luminance error |lum(a) - lum(b)| as a false-colour image of the same size, colour ramp
/// black -> blue -> green -> yellow -> red (evenly spaced in sRGB display values, returned as linear values so
/// writeImage to PNG shows the ramp). Zero error is black (the cold colour). `scale` is the error shown as
/// full red (larger errors clamp to red); scale <= 0 means "use the 99th percentile of the error" (robust to a
/// few fireflies; non-finite errors are left out of it and drawn red), falling back to the maximum error if
/// that percentile is 0 (and to 1 if every error is 0). Throws std::invalid_argument
/// when sizes differ, as compareImages.
Image errorHeatmap(const Image& a, const Image& b, double scale = 0);

}  // namespace ct
