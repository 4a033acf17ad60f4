// material: mirror — the Lambert lobe plus a perfect mirror of colour ks (the scene format's `specular` without an
// `exponent`): a delta lobe along the mirror direction.
#include "materials/material.h"

namespace ct {
namespace {

class MirrorMaterial final : public MaterialModel {
 public:
  explicit MirrorMaterial(const Material& m) : MaterialModel(m), m_specular(m.specular) {}
  Color specularReflectance() const override { return m_specular; }
  SpecularLobe specularLobe() const override { return {SpecularLobe::Kind::Mirror, 0}; }
  LobeValues eval(const ShadingPoint& sp, const Vec3& wi, const Color& kd) const override {
    return {lambert(sp, wi, kd), {}};
  }
  std::optional<LobeSample> sampleSpecular(const ShadingPoint& sp, Vec2) const override {
    return LobeSample{mirrorDirection(sp), 1.0f};
  }
  float specularPdf(const ShadingPoint&, const Vec3&) const override { return 0; }

 private:
  Color m_specular;
};

}  // namespace

std::unique_ptr<MaterialModel> makeMirrorMaterial(const Material& material) {
  return std::make_unique<MirrorMaterial>(material);
}

}  // namespace ct
