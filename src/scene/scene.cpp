#include "scene/scene.h"

namespace ct {

const char* toString(ShadowMode m) {
  switch (m) {
    case ShadowMode::Hard: return "hard";
    case ShadowMode::Rays: return "rays";
    case ShadowMode::Cone: return "cone";
  }
  return "?";
}

const char* toString(ReflectionMode m) {
  switch (m) {
    case ReflectionMode::Mirror: return "mirror";
    case ReflectionMode::Rays: return "rays";
    case ReflectionMode::Cone: return "cone";
  }
  return "?";
}

std::optional<ShadowMode> parseShadowMode(const std::string& s) {
  if (s == "hard") return ShadowMode::Hard;
  if (s == "rays") return ShadowMode::Rays;
  if (s == "cone") return ShadowMode::Cone;
  return std::nullopt;
}

std::optional<ReflectionMode> parseReflectionMode(const std::string& s) {
  if (s == "mirror") return ReflectionMode::Mirror;
  if (s == "rays") return ReflectionMode::Rays;
  if (s == "cone") return ReflectionMode::Cone;
  return std::nullopt;
}

const char* toString(ConeSilhouettes m) {
  switch (m) {
    case ConeSilhouettes::Auto: return "auto";
    case ConeSilhouettes::On: return "on";
    case ConeSilhouettes::Off: return "off";
  }
  return "?";
}

std::optional<ConeSilhouettes> parseConeSilhouettes(const std::string& s) {
  for (const ConeSilhouettes m : {ConeSilhouettes::Auto, ConeSilhouettes::On, ConeSilhouettes::Off})
    if (s == toString(m)) return m;
  return std::nullopt;
}

ShadowMode defaultShadowMode() { return ShadowMode::Cone; }
ReflectionMode defaultReflectionMode() { return ReflectionMode::Cone; }

size_t Scene::triangleCount() const {
  size_t n = 0;
  for (const Mesh& m : meshes) n += m.triangles.size();
  return n;
}

}  // namespace ct
