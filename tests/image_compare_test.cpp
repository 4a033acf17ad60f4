// Image metrics (RMSE, PSNR, mean relative error, SSIM) and the error heatmap.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/rng.h"
#include "io/image.h"
#include "io/image_compare.h"
#include "io/image_io.h"

using namespace ct;

namespace {

/// A textured test image: smooth gradients plus a checker, luminance within [0.1, 0.9].
Image texturedImage(int w, int h) {
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float checker = ((x / 4 + y / 4) % 2) ? 0.2f : 0.0f;
      const float v = 0.1f + 0.5f * float(x) / float(w) + 0.1f * float(y) / float(h) + checker;
      img.at(x, y) = Color(v, 0.8f * v + 0.05f, 0.6f * v + 0.1f);
    }
  return img;
}

/// `img` plus independent uniform noise of half-width `amplitude` on every channel.
Image withNoise(const Image& img, float amplitude, uint64_t seed) {
  Image out = img;
  Rng rng(seed);
  for (Color& c : out.pixels) {
    c.r += amplitude * (2 * rng.nextFloat() - 1);
    c.g += amplitude * (2 * rng.nextFloat() - 1);
    c.b += amplitude * (2 * rng.nextFloat() - 1);
  }
  return out;
}

std::string invalidArgumentOf(const Image& a, const Image& b) {
  try {
    compareImages(a, b);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ImageCompare, IdenticalImagesArePerfect) {
  const Image a = texturedImage(40, 30);
  const ImageMetrics m = compareImages(a, a);
  EXPECT_EQ(m.rmse, 0.0);
  EXPECT_EQ(m.meanRelError, 0.0);
  EXPECT_TRUE(std::isinf(m.psnr) && m.psnr > 0) << m.psnr;
  EXPECT_NEAR(m.ssim, 1.0, 1e-12);
}

TEST(ImageCompare, ConstantOffsetGivesKnownRmseAndPsnr) {
  // Every channel off by 0.1: rmse = 0.1, psnr = 10 log10(1 / 0.01) = 20 dB, mean_rel = 0.1 / (0.5 + 0.01).
  const Image ref(16, 8, Color(0.5f));
  const Image test(16, 8, Color(0.6f));
  const ImageMetrics m = compareImages(test, ref);
  EXPECT_NEAR(m.rmse, 0.1, 1e-6);
  EXPECT_NEAR(m.psnr, 20.0, 1e-4);
  EXPECT_NEAR(m.meanRelError, 0.1 / 0.51, 1e-6);

  // Only red off by 0.3 on a 0.2 reference: mse = 0.09 / 3 = 0.03.
  const Image ref2(5, 7, Color(0.2f));
  const Image test2(5, 7, Color(0.5f, 0.2f, 0.2f));
  const ImageMetrics m2 = compareImages(test2, ref2);
  EXPECT_NEAR(m2.rmse, std::sqrt(0.03), 1e-6);
  EXPECT_NEAR(m2.psnr, 10 * std::log10(1 / 0.03), 1e-4);
  EXPECT_NEAR(m2.meanRelError, 0.2126 * 0.3 / (0.2 + 0.01), 1e-6);  // luminance error of red alone
}

TEST(ImageCompare, MeanRelativeErrorUsesReferenceLuminance) {
  // Half the pixels off by 0.05 on a black reference (0.05 / 0.01 = 5), half exact: mean 2.5.
  Image ref(4, 2, Color(0.0f));
  Image test = ref;
  for (int x = 0; x < 4; ++x) test.at(x, 0) = Color(0.05f);
  EXPECT_NEAR(compareImages(test, ref).meanRelError, 2.5, 1e-5);
  // Swapping roles changes the denominator (reference luminance 0.05): |d| / 0.06 on half the pixels.
  EXPECT_NEAR(compareImages(ref, test).meanRelError, 0.5 * 0.05 / 0.06, 1e-6);
}

TEST(ImageCompare, SsimOfConstantImagesHasClosedForm) {
  // Flat images: variances and covariance vanish, so SSIM = (2 mu_a mu_b + C1) / (mu_a^2 + mu_b^2 + C1).
  const double C1 = 0.01 * 0.01;
  const Image a(20, 20, Color(0.3f)), b(20, 20, Color(0.5f));
  const double ma = 0.3f, mb = 0.5f;  // luminance of grey = grey (weights sum to 1), float precision
  EXPECT_NEAR(compareImages(a, b).ssim, (2 * ma * mb + C1) / (ma * ma + mb * mb + C1), 1e-6);
  // Luminance is clamped to [0, 1] first: HDR values 2 and 3 both become 1.
  EXPECT_NEAR(compareImages(Image(8, 8, Color(2.0f)), Image(8, 8, Color(3.0f))).ssim, 1.0, 1e-9);
}

TEST(ImageCompare, SsimRanksNoiseLevelsAndIsSymmetric) {
  const Image ref = texturedImage(48, 40);
  const Image light = withNoise(ref, 0.03f, 1), heavy = withNoise(ref, 0.15f, 2);
  const ImageMetrics ml = compareImages(light, ref), mh = compareImages(heavy, ref);
  EXPECT_LT(ml.ssim, 1.0 - 1e-3);
  EXPECT_LT(mh.ssim, ml.ssim - 0.05);
  EXPECT_GT(mh.ssim, 0.0);
  EXPECT_LT(ml.rmse, mh.rmse);
  EXPECT_GT(ml.psnr, mh.psnr);
  // SSIM is symmetric in its two arguments (the formula is), rmse and psnr too.
  EXPECT_EQ(compareImages(ref, heavy).ssim, mh.ssim);
  EXPECT_EQ(compareImages(ref, heavy).rmse, mh.rmse);
}

TEST(ImageCompare, SsimDetectsStructureThatRmseMisses) {
  // Same RMSE (0.05 everywhere), very different structure: a constant offset keeps structure, a +-0.05
  // checkerboard destroys it on a flat reference. SSIM must prefer the offset.
  const Image ref(32, 32, Color(0.5f));
  const Image offset(32, 32, Color(0.55f));
  Image checker(32, 32);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) checker.at(x, y) = Color((x + y) % 2 ? 0.55f : 0.45f);
  const ImageMetrics mo = compareImages(offset, ref), mc = compareImages(checker, ref);
  EXPECT_NEAR(mo.rmse, mc.rmse, 1e-6);
  EXPECT_GT(mo.ssim, 0.99);
  EXPECT_LT(mc.ssim, 0.5);
}

TEST(ImageCompare, SsimMatchesDirectDefinition) {
  // Independent oracle: the stated definition evaluated directly per pixel with the 2D 11x11 Gaussian
  // (sigma 1.5) truncated to the image and renormalised, no separability, C1 = 1e-4, C2 = 9e-4.
  const int w = 17, h = 13;
  const Image b = texturedImage(w, h), a = withNoise(b, 0.1f, 9);
  auto lum = [](const Color& c) { return std::clamp(0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b, 0.0, 1.0); };
  double sum = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double W = 0, ma = 0, mb = 0, saa = 0, sbb = 0, sab = 0;
      for (int dy = -5; dy <= 5; ++dy)
        for (int dx = -5; dx <= 5; ++dx) {
          const int u = x + dx, v = y + dy;
          if (u < 0 || v < 0 || u >= w || v >= h) continue;
          const double g = std::exp(-(dx * dx + dy * dy) / (2 * 1.5 * 1.5));
          const double pa = lum(a.at(u, v)), pb = lum(b.at(u, v));
          W += g;
          ma += g * pa;
          mb += g * pb;
          saa += g * pa * pa;
          sbb += g * pb * pb;
          sab += g * pa * pb;
        }
      ma /= W, mb /= W, saa = saa / W - ma * ma, sbb = sbb / W - mb * mb, sab = sab / W - ma * mb;
      sum += (2 * ma * mb + 1e-4) * (2 * sab + 9e-4) / ((ma * ma + mb * mb + 1e-4) * (saa + sbb + 9e-4));
    }
  EXPECT_NEAR(compareImages(a, b).ssim, sum / (w * h), 1e-9);
}

TEST(ImageCompare, TinyImagesWork) {
  const ImageMetrics m = compareImages(Image(1, 1, Color(0.25f)), Image(1, 1, Color(0.25f)));
  EXPECT_NEAR(m.ssim, 1.0, 1e-12);
  EXPECT_EQ(m.rmse, 0.0);
}

TEST(ImageCompare, SizeMismatchThrows) {
  EXPECT_EQ(invalidArgumentOf(Image(64, 32), Image(32, 32)), "sizes differ: 64x32 vs 32x32");
  EXPECT_EQ(invalidArgumentOf(Image(3, 4), Image(4, 3)), "sizes differ: 3x4 vs 4x3");
  EXPECT_THROW(errorHeatmap(Image(2, 2), Image(2, 3)), std::invalid_argument);
  EXPECT_THROW(compareImages(Image(), Image()), std::invalid_argument);
}

TEST(ImageCompare, HeatmapOfZeroErrorIsAllColdColour) {
  const Image a = texturedImage(13, 7);
  const Image h = errorHeatmap(a, a);
  ASSERT_EQ(h.width, 13);
  ASSERT_EQ(h.height, 7);
  for (const Color& c : h.pixels) EXPECT_EQ(c, Color(0, 0, 0));
  const Image h2 = errorHeatmap(a, a, 0.5);  // explicit scale too
  for (const Color& c : h2.pixels) EXPECT_EQ(c, Color(0, 0, 0));
}

TEST(ImageCompare, HeatmapRampStopsAtKnownErrors) {
  // Grey errors equal their luminance error (the Rec. 709 weights sum to 1). With scale 0.4:
  // 0 -> black, 0.1 -> blue, 0.2 -> green, 0.3 -> yellow, 0.4 -> red, 0.8 -> red (clamped).
  const float errs[6] = {0.0f, 0.1f, 0.2f, 0.3f, 0.4f, 0.8f};
  const Color expected[6] = {Color(0, 0, 0), Color(0, 0, 1), Color(0, 1, 0),
                             Color(1, 1, 0), Color(1, 0, 0), Color(1, 0, 0)};
  Image ref(6, 1, Color(0.1f)), test(6, 1);
  for (int x = 0; x < 6; ++x) test.at(x, 0) = Color(0.1f + errs[x]);
  const Image h = errorHeatmap(test, ref, 0.4);
  ASSERT_EQ(h.width, 6);
  for (int x = 0; x < 6; ++x) {
    EXPECT_NEAR(h.at(x, 0).r, expected[x].r, 1e-4) << x;
    EXPECT_NEAR(h.at(x, 0).g, expected[x].g, 1e-4) << x;
    EXPECT_NEAR(h.at(x, 0).b, expected[x].b, 1e-4) << x;
  }
  // Between stops the ramp is linear in display (sRGB) values and returned as linear values: an error of
  // 0.05 is t = 1/8, halfway from black to blue, so blue's display value is 0.5.
  const Color mid = errorHeatmap(Image(1, 1, Color(0.15f)), Image(1, 1, Color(0.1f)), 0.4).at(0, 0);
  EXPECT_NEAR(mid.b, srgbToLinear(0.5f), 1e-4);
  EXPECT_NEAR(mid.r + mid.g, 0.0, 1e-6);
  const Color half = errorHeatmap(Image(1, 1, Color(0.125f)), Image(1, 1, Color(0.1f)), 0.4).at(0, 0);
  EXPECT_NEAR(half.b, srgbToLinear(0.25f), 1e-4);  // t = 1/16: a quarter of the way to blue
  EXPECT_NEAR(half.r + half.g, 0.0, 1e-6);
}

TEST(ImageCompare, HeatmapAutoScaleIgnoresFireflies) {
  // Every pixel off by 0.1 except one off by 100: the 99th percentile is 0.1, so the map is red, not black.
  const Image ref(20, 20, Color(0.2f));
  Image test(20, 20, Color(0.3f));
  test.at(3, 3) = Color(100.2f);
  const Image h = errorHeatmap(test, ref);
  int red = 0;
  for (const Color& c : h.pixels)
    if (c.r > 0.999f && c.g < 1e-3f && c.b < 1e-3f) ++red;
  EXPECT_EQ(red, 400);
  // A max-based scale would have mapped 0.1 to t = 0.001 (near black); check an explicit scale does that.
  const Image hm = errorHeatmap(test, ref, 100.0);
  EXPECT_LT(hm.at(0, 0).maxComponent(), 0.01f);
}

// A uniform 10 % excess in one 8x8 block is a structured error: blocks see it whole and the blur keeps it;
// pixel noise of mean zero averages out of the blocks and mostly out of the blur.
TEST(ImageCompare, StructuredErrorSeesBiasNotNoise) {
  Image ref(32, 16, Color(0.5f)), biased = ref, noisy = ref;
  for (int y = 8; y < 16; ++y)
    for (int x = 8; x < 16; ++x) biased.at(x, y) = Color(0.55f);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 32; ++x) noisy.at(x, y) = Color((x + y) % 2 ? 0.6f : 0.4f);
  const StructuredError b = structuredError(biased, ref), n = structuredError(noisy, ref);
  EXPECT_NEAR(b.blockMax, 0.05 / 0.51, 1e-5);
  EXPECT_NEAR(b.blockP99, b.blockMax, 1e-9);  // 8 blocks: the 99th percentile is the worst
  EXPECT_GT(b.blurredRmse, 0.01);
  EXPECT_LT(n.blockMax, 1e-6);
  EXPECT_LT(n.blurredRmse, 0.02 * 0.1);  // the checkerboard's RMSE is 0.1
  EXPECT_THROW(structuredError(Image(4, 4), ref), std::invalid_argument);
}
