// material: Lambert — the diffuse lobe alone (a scene material without a specular colour).
#include "materials/material.h"

namespace ct {
namespace {

class LambertMaterial final : public MaterialModel {
 public:
  using MaterialModel::MaterialModel;
  Color specularReflectance() const override { return {}; }
  SpecularLobe specularLobe() const override { return {}; }
  LobeValues eval(const ShadingPoint& sp, const Vec3& wi, const Color& kd) const override {
    return {lambert(sp, wi, kd), {}};
  }
  std::optional<LobeSample> sampleSpecular(const ShadingPoint&, Vec2) const override { return std::nullopt; }
  float specularPdf(const ShadingPoint&, const Vec3&) const override { return 0; }
};

}  // namespace

std::unique_ptr<MaterialModel> makeLambertMaterial(const Material& material) {
  return std::make_unique<LambertMaterial>(material);
}

}  // namespace ct
