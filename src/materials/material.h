// The material interface: what every shading and reflection mode asks of a surface's material. One
// class per material, one file each; the scene's Material structs are the plain data they are made from
// (makeMaterials), as the lights are made in lights/light.h.
//
// The shading model of the scene format: L_o = L_e + kd L_ambient + sum over lights of (kd / pi) int L cos +
// ks E_lobe[L_in], a Lambert lobe of reflectance kd about the shading normal and a specular lobe of colour ks whose
// directions have the normalized density p(wi) (directions below the geometric surface bring 0). As a BRDF:
// f(wo, wi) cos(theta_i) = kd max(0, ns.wi) / pi + ks p(wi).
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "core/color.h"
#include "core/math.h"
#include "materials/texture.h"
#include "render/shading_point.h"
#include "scene/scene.h"

namespace ct {

/// Mirror direction of wo about the shading normal: the axis of every specular lobe.
inline Vec3 mirrorDirection(const ShadingPoint& sp) { return reflect(-sp.wo, sp.ns); }

/// The specular lobe as the cone estimators see it. Cone tracing draws the lobe as weights over one cone about
/// the mirror direction, so it needs a lobe rotationally symmetric about that direction: a perfect mirror (a delta,
/// traced with one ray) or the normalized Phong lobe p(wi) = (e+1)/(2 pi) max(0, cos alpha)^e, alpha the angle
/// between wi and the mirror direction. A material whose lobe is not of that form must describe here the Phong lobe
/// that approximates it (and say so in its documentation), or be rendered with the rays mode, which only needs
/// sampleSpecular and specularPdf.
struct SpecularLobe {
  enum class Kind { None, Mirror, Phong };
  Kind kind = Kind::None;
  double exponent = 0;  ///< Phong: e > 0 of the normalized lobe; unused otherwise
  bool isGlossy() const { return kind == Kind::Phong; }
};

/// The two parts of f(wo, wi) cos(theta_i) for one pair of directions: multiplied by L_in(wi) and integrated over
/// the sphere they give the reflected radiance. Delta lobes (a mirror) give 0 here: they are not densities.
struct LobeValues {
  Color diffuse;   ///< kd max(0, ns.wi) / pi (per sr)
  Color specular;  ///< ks p(wi) (per sr); 0 below the geometric surface
};

/// A direction drawn from the specular lobe.
struct LobeSample {
  Vec3 wi;        ///< unit, from the shading point outwards (it may point below the surface: it brings 0 there)
  float pdf = 1;  ///< solid-angle density of wi (per sr), equal to the lobe's p(wi); 1 for a delta lobe
};

/// A material as the integrator and the estimators see it.
class MaterialModel {
 public:
  /// Keeps the diffuse and emitted parts of `data`, which every material has.
  explicit MaterialModel(const Material& data);
  virtual ~MaterialModel() = default;

  /// Radiance the surface emits (W m^-2 sr^-1), seen by camera and reflection rays; it lights nothing.
  Color emission() const { return m_emission; }
  /// Diffuse reflectance kd at sp: the material's diffuse colour, times its texture filtered over sp's footprint
  /// (the whole texture's mean where the surface has no texture coordinates). `textures` is the render's lookup
  /// (null for a scene without textures).
  Color diffuseReflectance(const ShadingPoint& sp, const TextureLookup* textures) const;

  /// Specular colour ks, the weight of the specular lobe; black for a material without one.
  virtual Color specularReflectance() const = 0;
  /// The specular lobe's shape for the cone estimators and the ray estimators' choice of a mirror ray
  /// (Kind::None exactly when specularReflectance() is black).
  virtual SpecularLobe specularLobe() const = 0;
  /// f(wo, wi) cos(theta_i) of both lobes for unit wi at sp, with sp's diffuse reflectance kd
  /// (diffuseReflectance).
  virtual LobeValues eval(const ShadingPoint& sp, const Vec3& wi, const Color& kd) const = 0;
  /// A direction from the specular lobe's density p for u in [0, 1)^2 (stratified u stay strata); none without a
  /// specular lobe.
  virtual std::optional<LobeSample> sampleSpecular(const ShadingPoint& sp, Vec2 u) const = 0;
  /// The specular lobe's density p(wi) (per sr), the pdf with which sampleSpecular gives unit wi; 0 for delta
  /// lobes and materials without a specular lobe.
  virtual float specularPdf(const ShadingPoint& sp, const Vec3& wi) const = 0;

 protected:
  /// The Lambert lobe's part of eval: kd max(0, ns.wi) / pi.
  static Color lambert(const ShadingPoint& sp, const Vec3& wi, const Color& kd);

 private:
  Color m_diffuse;
  std::optional<uint32_t> m_diffuseTexture;
  Color m_emission;
};

using MaterialList = std::vector<std::unique_ptr<MaterialModel>>;

/// The type -> constructor table: the material object of one scene material.
std::unique_ptr<MaterialModel> makeMaterial(const Material& material);
/// The scene's materials as objects, in scene order (index i is scene.materials[i]).
MaterialList makeMaterials(const Scene& scene);

/// The constructors makeMaterial dispatches to, one per file.
std::unique_ptr<MaterialModel> makeLambertMaterial(const Material& material);
std::unique_ptr<MaterialModel> makePhongMaterial(const Material& material);
std::unique_ptr<MaterialModel> makeMirrorMaterial(const Material& material);

}  // namespace ct
