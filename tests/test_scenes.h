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

}  // namespace ct::test
