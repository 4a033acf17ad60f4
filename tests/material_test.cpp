// The material interface (issue 13): the table makes the class each scene material's data asks for; each class's
// eval() against known integrals (Lambert's white furnace, the Phong lobe's mass above the surface from
// phongLobeOverCap), and its sampleSpecular() against its specularPdf() (chi-square, pdf consistency).
#include "materials/material.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "chi2.h"
#include "core/rng.h"
#include "core/spherical.h"

using namespace ct;

namespace {

Material plainMaterial(Color kd, Color ks = {}, std::optional<float> exponent = std::nullopt) {
  Material m;
  m.name = "test";
  m.diffuse = kd;
  m.specular = ks;
  m.exponent = exponent;
  return m;
}

/// A shading point at the origin of the z = 0 plane (normal +z), seen from direction wo (unit, z > 0).
ShadingPoint pointSeenFrom(const Vec3& wo) {
  ShadingPoint sp;
  sp.ng = sp.ns = {0, 0, 1};
  sp.wo = wo;
  sp.spawn = offsetRayOrigin(sp.p, sp.ng);
  return sp;
}

/// The view directions the tests try: normal incidence, 45 degrees, and grazing (80 degrees from the normal).
const Vec3 kViews[] = {{0, 0, 1}, normalize(Vec3{1, 0, 1}), normalize(Vec3{std::sin(1.396f), 0.3f, std::cos(1.396f)})};

/// Midpoint rule of f(w) over the sphere about the unit axis `axis` (a frame the test picks): nq x nphi cells of
/// (q, phi) with z = 1 - 2 q^2 (dz = 4 q dq), so cells crowd towards the axis and a sharp lobe about it is resolved.
template <class F>
double integrateAbout(const Vec3& axis, const F& f, int nq, int nphi) {
  const Frame frame = Frame::fromZ(axis);
  double sum = 0;
  for (int i = 0; i < nq; ++i) {
    const double q = (i + 0.5) / nq, z = 1 - 2 * q * q;
    double ring = 0;
    for (int j = 0; j < nphi; ++j) ring += f(frame.toWorld(chi2::directionFrom(z, (j + 0.5) * 2.0 * kPiD / nphi)));
    sum += ring * 4 * q;
  }
  return sum / nq * (2.0 * kPiD / nphi);
}

/// The mirror direction of wo about +z, written out independently of the material code.
Vec3 mirrorOfZ(const Vec3& wo) { return {-wo.x, -wo.y, wo.z}; }

}  // namespace

TEST(Materials, TableMakesTheClassOfEachMaterialsData) {
  EXPECT_EQ(makeMaterial(plainMaterial(Color(0.5f)))->specularLobe().kind, SpecularLobe::Kind::None);
  // An exponent without a specular colour is still Lambert: there is no lobe to shape.
  EXPECT_EQ(makeMaterial(plainMaterial(Color(0.5f), Color(0), 20.0f))->specularLobe().kind, SpecularLobe::Kind::None);
  const auto phong = makeMaterial(plainMaterial(Color(0.2f), Color(0.7f), 20.0f));
  EXPECT_EQ(phong->specularLobe().kind, SpecularLobe::Kind::Phong);
  EXPECT_EQ(phong->specularLobe().exponent, 20.0);
  EXPECT_EQ(phong->specularReflectance().g, 0.7f);
  const auto mirror = makeMaterial(plainMaterial(Color(0), Color(0.9f)));
  EXPECT_EQ(mirror->specularLobe().kind, SpecularLobe::Kind::Mirror);
  EXPECT_EQ(mirror->specularReflectance().r, 0.9f);
  EXPECT_TRUE(makeMaterial(plainMaterial(Color(0.5f)))->specularReflectance().isBlack());

  Scene scene;
  scene.materials = {plainMaterial(Color(1)), plainMaterial(Color(0), Color(1), 5.0f)};
  const MaterialList list = makeMaterials(scene);
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[1]->specularLobe().kind, SpecularLobe::Kind::Phong);
}

TEST(Materials, DiffuseAndEmittedPartsComeFromTheData) {
  Material m = plainMaterial(Color(0.1f, 0.2f, 0.3f), Color(0.5f), 10.0f);
  m.emission = Color(2, 3, 4);
  const auto mat = makeMaterial(m);
  const Scene scene;
  const Color kd = mat->diffuseReflectance(pointSeenFrom({0, 0, 1}), nullptr);
  EXPECT_EQ(kd.r, 0.1f);
  EXPECT_EQ(kd.b, 0.3f);
  EXPECT_EQ(mat->emission().g, 3.0f);
}

TEST(Materials, LambertWhiteFurnace) {
  // kd = 1 reflects everything: the integral of f cos over the sphere is 1, for every view and every class.
  const Color kd(1, 0.5f, 0.25f);
  for (const Material& data : {plainMaterial(kd), plainMaterial(kd, Color(1), 30.0f), plainMaterial(kd, Color(1))}) {
    const auto mat = makeMaterial(data);
    for (const Vec3& wo : kViews) {
      const ShadingPoint sp = pointSeenFrom(wo);
      const auto diffuse = [&](const Vec3& w) { return mat->eval(sp, w, kd).diffuse; };
      const double r = integrateAbout({0, 0, 1}, [&](const Vec3& w) { return diffuse(w).r; }, 800, 64);
      const double b = integrateAbout({0, 0, 1}, [&](const Vec3& w) { return diffuse(w).b; }, 800, 64);
      EXPECT_NEAR(r, 1.0, 1e-4);
      EXPECT_NEAR(b, 0.25, 1e-4);
    }
  }
}

TEST(Materials, PhongLobeIsNormalizedAndClippedByTheSurface) {
  for (float e : {1.0f, 10.0f, 100.0f, 1000.0f}) {
    const auto mat = makeMaterial(plainMaterial(Color(0), Color(0.5f), e));
    for (const Vec3& wo : kViews) {
      const ShadingPoint sp = pointSeenFrom(wo);
      const Vec3 r = mirrorOfZ(wo);
      // The density integrates to 1 over the sphere, the lobe centred on the mirror direction.
      const double pdfMass = integrateAbout(r, [&](const Vec3& w) { return mat->specularPdf(sp, w); }, 1000, 16);
      EXPECT_NEAR(pdfMass, 1.0, 2e-3) << "e " << e;
      // f cos = ks p above the surface, 0 below: its integral is ks times the lobe's mass above the horizon.
      const double evalMass =
          integrateAbout(r, [&](const Vec3& w) { return mat->eval(sp, w, Color(0)).specular.g; }, 1000, 256);
      const double rd[3] = {r.x, r.y, r.z}, n[3] = {0, 0, 1};
      const double above = phongLobeOverCap(rd, e, n, 0.5 * kPiD, n);
      EXPECT_NEAR(evalMass, 0.5 * above, 2e-3) << "e " << e << " view z " << wo.z;
    }
  }
}

TEST(Materials, PhongSamplerMatchesItsPdf) {
  constexpr int kSamples = 400000;
  const float exponents[] = {2.0f, 40.0f, 800.0f};
  const double significance = chi2::sidakSignificance(0.01, 3 * 3);
  for (float e : exponents) {
    const auto mat = makeMaterial(plainMaterial(Color(0), Color(1), e));
    for (const Vec3& wo : kViews) {
      const ShadingPoint sp = pointSeenFrom(wo);
      // Binned about the mirror direction (the test's own frame), against the material's own density.
      const Frame frame = Frame::fromZ(mirrorOfZ(wo));
      chi2::Binning b;
      b.cosLo = std::pow(1e-4, 1.0 / (e + 1.0));
      const chi2::Result res = chi2::run(
          [&](Vec2 u) { return frame.toLocal(mat->sampleSpecular(sp, u)->wi); },
          [&](const Vec3& local) { return mat->specularPdf(sp, frame.toWorld(local)); }, kSamples,
          hashWords(11, uint64_t(e), uint64_t(1000 * wo.z)), b);
      std::printf("[chi2] phong material e=%5.0f view z=%.3f: stat=%.1f dof=%d p=%.4f\n", e, wo.z, res.statistic,
                  res.dof, res.pValue);
      EXPECT_TRUE(res.passes(significance)) << "e " << e << " p=" << res.pValue << " " << res.message;
      // The pdf a sample carries is the density at its direction.
      Rng rng(hashWords(12, uint64_t(e)));
      for (int i = 0; i < 1000; ++i) {
        const LobeSample s = *mat->sampleSpecular(sp, {rng.nextFloat(), rng.nextFloat()});
        EXPECT_NEAR(s.pdf, mat->specularPdf(sp, s.wi), 2e-3f * s.pdf + 1e-6f);
      }
    }
  }
}

TEST(Materials, MirrorIsADeltaAlongTheMirrorDirection) {
  const auto mat = makeMaterial(plainMaterial(Color(0.3f), Color(1)));
  for (const Vec3& wo : kViews) {
    const ShadingPoint sp = pointSeenFrom(wo);
    const Vec3 r = mirrorOfZ(wo);
    for (Vec2 u : {Vec2{0.1f, 0.2f}, Vec2{0.9f, 0.7f}}) {
      const LobeSample s = *mat->sampleSpecular(sp, u);
      EXPECT_NEAR(length(s.wi - r), 0.0f, 1e-6f);
      EXPECT_EQ(s.pdf, 1.0f);
    }
    // A delta has no density: eval and pdf give 0 even along the mirror direction itself.
    EXPECT_EQ(mat->specularPdf(sp, r), 0.0f);
    EXPECT_TRUE(mat->eval(sp, r, Color(0.3f)).specular.isBlack());
  }
}

TEST(Materials, LambertHasNoSpecularLobe) {
  const auto mat = makeMaterial(plainMaterial(Color(0.8f)));
  const ShadingPoint sp = pointSeenFrom(kViews[1]);
  EXPECT_FALSE(mat->sampleSpecular(sp, {0.5f, 0.5f}).has_value());
  EXPECT_EQ(mat->specularPdf(sp, mirrorOfZ(kViews[1])), 0.0f);
  EXPECT_TRUE(mat->eval(sp, mirrorOfZ(kViews[1]), Color(0.8f)).specular.isBlack());
  // Below the shading normal's hemisphere the diffuse lobe is 0.
  EXPECT_TRUE(mat->eval(sp, {0, 0, -1}, Color(0.8f)).diffuse.isBlack());
}
