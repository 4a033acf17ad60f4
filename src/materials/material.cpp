#include "materials/material.h"

#include <stdexcept>

#include "materials/texture_footprint.h"

namespace ct {

MaterialModel::MaterialModel(const Material& data)
    : m_diffuse(data.diffuse), m_diffuseTexture(data.diffuseTexture), m_emission(data.emission) {}

Color MaterialModel::diffuseReflectance(const ShadingPoint& sp, const TextureLookup* textures) const {
  if (!m_diffuseTexture || !textures) return m_diffuse;
  const std::optional<TextureFootprint> f = textureFootprint(sp);
  return m_diffuse * textures->lookup(*m_diffuseTexture, f ? *f : wholeTexture());
}

Color MaterialModel::lambert(const ShadingPoint& sp, const Vec3& wi, const Color& kd) {
  const float c = dot(sp.ns, wi);
  return c > 0 ? kd * (c * kInvPi) : Color();
}

std::unique_ptr<MaterialModel> makeMaterial(const Material& material) {
  switch (material.type()) {
    case Material::Type::Lambert: return makeLambertMaterial(material);
    case Material::Type::Phong: return makePhongMaterial(material);
    case Material::Type::Mirror: return makeMirrorMaterial(material);
  }
  throw std::invalid_argument("unknown material type");
}

MaterialList makeMaterials(const Scene& scene) {
  MaterialList out;
  out.reserve(scene.materials.size());
  for (const Material& m : scene.materials) out.push_back(makeMaterial(m));
  return out;
}

}  // namespace ct
