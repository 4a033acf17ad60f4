// Small scenes built in code for tests.
#pragma once

#include "scene/scene.h"

namespace ct::test {

inline uint32_t addMaterial(Scene& s, const std::string& name, Color kd, Color ks = {},
                            std::optional<float> exponent = std::nullopt) {
  Material m;
  m.name = name;
  m.diffuse = kd;
  m.specular = ks;
  m.exponent = exponent;
  s.materials.push_back(m);
  return static_cast<uint32_t>(s.materials.size() - 1);
}

inline void addSphere(Scene& s, Vec3 c, float r, uint32_t mat) {
  s.spheres.push_back(Sphere{c, r, mat, static_cast<int>(s.spheres.size())});
}

inline void addPlane(Scene& s, Vec3 p, Vec3 n, uint32_t mat) {
  s.planes.push_back(Plane{p, normalize(n), mat, 0});
}

/// Quad origin + s*e1 + t*e2 as two triangles, as the loader makes it.
inline void addQuad(Scene& s, Vec3 o, Vec3 e1, Vec3 e2, uint32_t mat) {
  Mesh m;
  m.positions = {o, o + e1, o + e1 + e2, o + e2};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  m.material = mat;
  m.source = "quad";
  s.meshes.push_back(std::move(m));
}

inline void addSphereLight(Scene& s, Vec3 c, float r, Color radiance) {
  Light l;
  l.type = Light::Type::Sphere;
  l.position = c;
  l.radius = r;
  l.power = radiance;
  l.objectIndex = static_cast<int>(s.lights.size());
  s.lights.push_back(l);
}

inline void addPointLight(Scene& s, Vec3 p, Color intensity) {
  Light l;
  l.type = Light::Type::Point;
  l.position = p;
  l.power = intensity;
  l.objectIndex = static_cast<int>(s.lights.size());
  s.lights.push_back(l);
}

/// Appends light `l` as the next entry of the scene's `lights`.
inline void pushLight(Scene& s, Light l) {
  l.objectIndex = static_cast<int>(s.lights.size());
  s.lights.push_back(l);
}

/// Rectangle light origin + s e1 + t e2 (e1 perpendicular to e2) emitting radiance L towards cross(e1, e2).
inline void addQuadLight(Scene& s, Vec3 o, Vec3 e1, Vec3 e2, Color radiance) {
  Light l;
  l.type = Light::Type::Quad;
  l.position = o;
  l.edge1 = e1;
  l.edge2 = e2;
  l.power = radiance;
  pushLight(s, l);
}

/// Sun travelling along `direction` with irradiance E on a surface facing it.
inline void addSunLight(Scene& s, Vec3 direction, Color irradiance, float angularDiameterDeg = 0.53f) {
  Light l;
  l.type = Light::Type::Sun;
  l.direction = normalize(direction);
  l.angleDeg = angularDiameterDeg;
  l.power = irradiance;
  pushLight(s, l);
}

/// One-sided disc light of radiance L emitting towards `normal`.
inline void addDiskLight(Scene& s, Vec3 center, Vec3 normal, float radius, Color radiance) {
  Light l;
  l.type = Light::Type::Disk;
  l.position = center;
  l.direction = normalize(normal);
  l.radius = radius;
  l.power = radiance;
  pushLight(s, l);
}

/// Spot light of intensity I pointing along `direction`; radius 0 makes it a point.
inline void addSpotLight(Scene& s, Vec3 position, Vec3 direction, float coneDeg, float falloffDeg, Color intensity,
                         float radius = 0) {
  Light l;
  l.type = Light::Type::Spot;
  l.position = position;
  l.direction = normalize(direction);
  l.angleDeg = coneDeg;
  l.falloffDeg = falloffDeg;
  l.power = intensity;
  l.radius = radius;
  pushLight(s, l);
}

}  // namespace ct::test
