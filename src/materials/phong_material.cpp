// material: Phong — the Lambert lobe plus the normalized Phong lobe (e+1)/(2 pi) max(0, cos alpha)^e about the
// mirror direction, of colour ks (the scene format's `specular` with an `exponent`).
#include "materials/material.h"

#include "core/sampling.h"

namespace ct {
namespace {

class PhongMaterial final : public MaterialModel {
 public:
  explicit PhongMaterial(const Material& m) : MaterialModel(m), m_specular(m.specular), m_exponent(*m.exponent) {}
  Color specularReflectance() const override { return m_specular; }
  SpecularLobe specularLobe() const override { return {SpecularLobe::Kind::Phong, m_exponent}; }
  LobeValues eval(const ShadingPoint& sp, const Vec3& wi, const Color& kd) const override {
    const bool above = dot(wi, sp.ng) > 0;
    return {lambert(sp, wi, kd), above ? m_specular * specularPdf(sp, wi) : Color()};
  }
  std::optional<LobeSample> sampleSpecular(const ShadingPoint& sp, Vec2 u) const override {
    LobeSample s;
    s.wi = Frame::fromZ(mirrorDirection(sp)).toWorld(samplePhongLobe(m_exponent, u, s.pdf));
    return s;
  }
  float specularPdf(const ShadingPoint& sp, const Vec3& wi) const override {
    // The density depends on the lobe frame's z only: cos alpha = wi.r, no frame needed.
    return phongLobePdf(m_exponent, {0, 0, dot(wi, mirrorDirection(sp))});
  }

 private:
  Color m_specular;
  float m_exponent;
};

}  // namespace

std::unique_ptr<MaterialModel> makePhongMaterial(const Material& material) {
  return std::make_unique<PhongMaterial>(material);
}

}  // namespace ct
