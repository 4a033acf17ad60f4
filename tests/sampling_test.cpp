#include "core/sampling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>
#include <utility>
#include <vector>

#include "chi2.h"
#include "core/point_sets.h"
#include "core/rng.h"

using namespace ct;

namespace {

constexpr float kCapCosMax[] = {0.99f, 0.9f, 0.5f, 0.0f, -0.5f};
constexpr float kPhongExponents[] = {1.0f, 10.0f, 40.0f, 200.0f, 1000.0f};
constexpr int kChi2Samples = 1000000;
// Family of chi-square tests sharing one significance: 5 caps + 5 lobes + 1 cosine hemisphere.
constexpr int kChi2Tests = 11;
const double kSignificance = chi2::sidakSignificance(0.01, kChi2Tests);

/// Bin cos theta over the region that holds the lobe's mass except ~1e-4, so sharp lobes still get many bins.
double phongCosLo(float e) { return std::pow(1e-4, 1.0 / (e + 1.0)); }

/// Numeric integral of a pdf over the whole sphere: midpoint rule on nz x nphi cells in (z, phi).
template <class Pdf>
double integrateOverSphere(const Pdf& pdf, int nz, int nphi) {
  double sum = 0;
  for (int i = 0; i < nz; ++i) {
    const double z = -1.0 + (i + 0.5) * 2.0 / nz;
    for (int j = 0; j < nphi; ++j) sum += pdf(chi2::directionFrom(z, (j + 0.5) * 2.0 * kPiD / nphi));
  }
  return sum * (2.0 / nz) * (2.0 * kPiD / nphi);
}

}  // namespace

TEST(Chi2Helper, IncompleteGammaMatchesKnownValues) {
  for (double x : {0.1, 0.5, 3.0, 10.0, 40.0}) EXPECT_NEAR(chi2::regularizedGammaQ(1.0, x), std::exp(-x), 1e-12);
  // Q(1/2, x) = erfc(sqrt(x)).
  for (double x : {0.2, 1.0, 4.0, 9.0}) EXPECT_NEAR(chi2::regularizedGammaQ(0.5, x), std::erfc(std::sqrt(x)), 1e-12);
  // Tabulated chi-square critical values.
  EXPECT_NEAR(chi2::chi2PValue(3.841459, 1), 0.05, 1e-6);
  EXPECT_NEAR(chi2::chi2PValue(23.209251, 10), 0.01, 1e-6);
  EXPECT_NEAR(chi2::chi2PValue(124.342113, 100), 0.05, 1e-6);
  EXPECT_NEAR(chi2::sidakSignificance(0.01, 1), 0.01, 1e-15);
  EXPECT_LT(chi2::sidakSignificance(0.01, 10), 0.01 / 9.9);
}

TEST(Sampling, UniformCapChi2) {
  for (float cosMax : kCapCosMax) {
    chi2::Binning b;
    b.cosLo = cosMax;  // bin edges on the pdf's discontinuity
    const chi2::Result r = chi2::run([&](Vec2 u) { return sampleUniformCap(cosMax, u); },
                                     [&](const Vec3& w) { return uniformCapPdf(cosMax, w); }, kChi2Samples,
                                     hashWords(1, static_cast<uint64_t>(cosMax * 1000 + 1000)), b);
    std::printf("[chi2] uniform cap cosMax=%5.2f: stat=%.1f dof=%d p=%.4f\n", cosMax, r.statistic, r.dof, r.pValue);
    EXPECT_TRUE(r.passes(kSignificance)) << "cosMax " << cosMax << " p=" << r.pValue << " " << r.message;
  }
}

TEST(Sampling, PhongLobeChi2) {
  for (float e : kPhongExponents) {
    chi2::Binning b;
    b.cosLo = phongCosLo(e);
    const chi2::Result r = chi2::run([&](Vec2 u) { return samplePhongLobe(e, u); },
                                     [&](const Vec3& w) { return phongLobePdf(e, w); }, kChi2Samples,
                                     hashWords(2, static_cast<uint64_t>(e)), b);
    std::printf("[chi2] phong lobe e=%6.0f: stat=%.1f dof=%d p=%.4f\n", e, r.statistic, r.dof, r.pValue);
    EXPECT_TRUE(r.passes(kSignificance)) << "exponent " << e << " p=" << r.pValue << " " << r.message;
  }
}

TEST(Sampling, CosineHemisphereChi2) {
  chi2::Binning b;
  b.cosLo = 0.0;
  const chi2::Result r = chi2::run([](Vec2 u) { return sampleCosineHemisphere(u); },
                                   [](const Vec3& w) { return cosineHemispherePdf(w); }, kChi2Samples, 3, b);
  std::printf("[chi2] cosine hemisphere: stat=%.1f dof=%d p=%.4f\n", r.statistic, r.dof, r.pValue);
  EXPECT_TRUE(r.passes(kSignificance)) << "p=" << r.pValue << " " << r.message;
}

// The helper must reject wrong pdfs, or the tests above could pass anything.
TEST(Chi2Helper, RejectsWrongPdfsAndSamplers) {
  const int n = kChi2Samples;
  {  // Normalization (e+1) replaced by e.
    const float e = 10.0f;
    chi2::Binning b;
    b.cosLo = phongCosLo(e);
    const chi2::Result r = chi2::run(
        [&](Vec2 u) { return samplePhongLobe(e, u); },
        [&](const Vec3& w) { return w.z > 0 ? e / (2.0 * kPiD) * std::pow(w.z, e) : 0.0; }, n, 11, b);
    EXPECT_FALSE(r.passes(kSignificance)) << "wrong normalization accepted, p=" << r.pValue;
  }
  // Sampler shape uses exponent e - 1 (u^(1/e)) against the true pdf. The chi-square noncentrality is about
  // N / (e+1)^2 here (600 at e = 40 with 800 cells: certain rejection); at e = 200 it is ~25 and 1e6 samples
  // cannot see the difference, so larger exponents are not asserted.
  for (float e : {10.0f, 40.0f}) {
    chi2::Binning b;
    b.cosLo = phongCosLo(e);
    const chi2::Result r = chi2::run([&](Vec2 u) { return samplePhongLobe(e - 1.0f, u); },
                                     [&](const Vec3& w) { return phongLobePdf(e, w); }, n, 12, b);
    EXPECT_FALSE(r.passes(kSignificance)) << "wrong lobe shape accepted for e=" << e << ", p=" << r.pValue;
    EXPECT_LT(r.pValue, 1e-6);
  }
  {  // Cap sampler with phi covering only [0, 0.99 * 2 pi).
    const float cosMax = 0.5f;
    chi2::Binning b;
    b.cosLo = cosMax;
    const chi2::Result r = chi2::run([&](Vec2 u) { return sampleUniformCap(cosMax, {u.x, 0.99f * u.y}); },
                                     [&](const Vec3& w) { return uniformCapPdf(cosMax, w); }, n, 13, b);
    EXPECT_FALSE(r.passes(kSignificance)) << "biased phi accepted, p=" << r.pValue;
  }
  {  // Samples outside the pdf's support are a hard failure.
    const float cosMax = 0.9f;
    chi2::Binning b;
    b.cosLo = cosMax;
    const chi2::Result r = chi2::run([&](Vec2 u) { return sampleUniformCap(0.89f, u); },
                                     [&](const Vec3& w) { return uniformCapPdf(cosMax, w); }, n, 14, b);
    EXPECT_FALSE(r.passes(kSignificance));
    EXPECT_FALSE(r.message.empty());
  }
}

TEST(Sampling, PdfsIntegrateToOne) {
  // Midpoint rule, 400000 x 8 cells: the cap pdf's jump costs at most jump * h / 2 = 2.5e-4 for cosMax = 0.99.
  for (float cosMax : kCapCosMax)
    EXPECT_NEAR(integrateOverSphere([&](const Vec3& w) { return uniformCapPdf(cosMax, w); }, 400000, 8), 1.0, 1e-3)
        << "cosMax " << cosMax;
  for (float e : kPhongExponents)
    EXPECT_NEAR(integrateOverSphere([&](const Vec3& w) { return phongLobePdf(e, w); }, 400000, 8), 1.0, 1e-3)
        << "exponent " << e;
  EXPECT_NEAR(integrateOverSphere([](const Vec3& w) { return cosineHemispherePdf(w); }, 400000, 8), 1.0, 1e-3);
}

TEST(Sampling, SampledDirectionsAreUnitWithPositivePdf) {
  Rng rng(5);
  for (int i = 0; i < 200000; ++i) {
    Vec2 u{rng.nextFloat(), rng.nextFloat()};
    if (i == 0) u = {0.0f, 0.0f};
    if (i == 1) u = {0.99999994f, 0.99999994f};  // largest float below 1
    for (float cosMax : kCapCosMax) {
      const Vec3 w = sampleUniformCap(cosMax, u);
      ASSERT_NEAR(length(w), 1.0f, 1e-5f);
      ASSERT_GT(uniformCapPdf(cosMax, w), 0.0f) << "cosMax " << cosMax << " u " << u.x;
    }
    for (float e : kPhongExponents) {
      const Vec3 w = samplePhongLobe(e, u);
      ASSERT_TRUE(isFinite(w));
      ASSERT_NEAR(length(w), 1.0f, 1e-5f);
      ASSERT_GE(w.z, 0.0f);
      if (u.x > 0.0f) {  // u.x = 0 maps to the horizon, where the pdf is 0
        ASSERT_GT(phongLobePdf(e, w), 0.0f) << "exponent " << e << " u " << u.x;
        // The sampler's own pdf (u.x / cos theta for cos^e) is the density at its direction, up to the rounding
        // of log(u.x) / (e + 1) and of pow.
        float pdf;
        samplePhongLobe(e, u, pdf);
        ASSERT_NEAR(pdf / phongLobePdf(e, w), 1.0f, 1e-6f * (1.0f - std::log(u.x)) + 2e-7f * e)
            << "exponent " << e << " u " << u.x;
      }
    }
    if (u.x > 0.0f && u.x < 0.99999f) {
      const Vec3 w = sampleCosineHemisphere(u);
      ASSERT_NEAR(length(w), 1.0f, 1e-5f);
      ASSERT_GT(cosineHemispherePdf(w), 0.0f);
    }
  }
}

TEST(Sampling, CapKeepsGridStrataDistinct) {
  std::vector<Vec2> pts(16 * 16);
  for (int k = 2; k <= 16; ++k) {
    jitteredGrid2D(k, 77 + k, pts.data());
    for (float cosMax : kCapCosMax) {
      std::set<std::pair<int, int>> strata;
      for (int i = 0; i < k * k; ++i) {
        const Vec3 w = sampleUniformCap(cosMax, pts[i]);
        // Band in 1 - cos theta (linear in u.x) and sector in phi.
        const double band = (1.0 - static_cast<double>(w.z)) / (1.0 - static_cast<double>(cosMax)) * k;
        double phi = std::atan2(static_cast<double>(w.y), static_cast<double>(w.x));
        if (phi < 0) phi += 2.0 * kPiD;
        strata.insert({static_cast<int>(band), static_cast<int>(phi / (2.0 * kPiD) * k)});
      }
      EXPECT_EQ(static_cast<int>(strata.size()), k * k) << "k " << k << " cosMax " << cosMax;
    }
  }
}

TEST(Sampling, PhongLobeMassMatchesSamplesAndInverts) {
  for (float e : kPhongExponents) {
    for (float mass : {0.1f, 0.5f, 0.9f, 0.99f}) {
      const float a = phongLobeHalfAngleFor(e, mass);
      EXPECT_NEAR(std::pow(std::cos(static_cast<double>(a)), e + 1.0), 1.0 - mass, 2e-5) << e << " " << mass;
      EXPECT_NEAR(phongLobeMassWithin(e, a), mass, 2e-5);
    }
    EXPECT_EQ(phongLobeMassWithin(e, 0.0f), 0.0f);
    EXPECT_EQ(phongLobeMassWithin(e, 2.0f), 1.0f);
    // Fraction of samples inside the half-angle holding half the mass: binomial, 4 standard errors.
    const float a = phongLobeHalfAngleFor(e, 0.5f);
    const float cosA = std::cos(a);
    Rng rng(9);
    const int n = 200000;
    int inside = 0;
    for (int i = 0; i < n; ++i) inside += samplePhongLobe(e, {rng.nextFloat(), rng.nextFloat()}).z >= cosA;
    EXPECT_NEAR(static_cast<double>(inside) / n, 0.5, 4.0 * std::sqrt(0.25 / n)) << "exponent " << e;
  }
  // Small angle: 1 - cos^(e+1)(a) ~ (e+1) a^2 / 2 stays accurate.
  EXPECT_NEAR(phongLobeMassWithin(1000.0f, 1e-4f), 1001.0 * 1e-8 / 2.0, 1e-10);
}

TEST(Sampling, ConcentricDiscStaysInsideDisc) {
  Rng rng(4);
  double meanR2 = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const Vec2 d = sampleConcentricDisc({rng.nextFloat(), rng.nextFloat()});
    const double r2 = d.x * d.x + d.y * d.y;
    ASSERT_LE(r2, 1.0 + 1e-6);
    meanR2 += r2;
  }
  EXPECT_NEAR(meanR2 / n, 0.5, 4.0 * std::sqrt(1.0 / 12.0 / n));  // r^2 uniform on [0,1] for a uniform disc
}
