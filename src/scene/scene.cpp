#include "scene/scene.h"

#include <initializer_list>
#include <utility>

namespace ct {

namespace {

/// Each mode's names, written once: printing, parsing, CLI checks and "did you mean" hints all read these tables.
template <class Mode>
using NameTable = std::initializer_list<std::pair<Mode, const char*>>;

constexpr NameTable<ShadowMode> kShadowModes = {
    {ShadowMode::Hard, "hard"}, {ShadowMode::Rays, "rays"}, {ShadowMode::Cone, "cone"}};
constexpr NameTable<ReflectionMode> kReflectionModes = {
    {ReflectionMode::Mirror, "mirror"}, {ReflectionMode::Rays, "rays"}, {ReflectionMode::Cone, "cone"}};
constexpr NameTable<Aov> kAovs = {{Aov::Color, "color"}, {Aov::Visibility, "visibility"}};
constexpr NameTable<ConeSilhouettes> kConeSilhouettes = {
    {ConeSilhouettes::Auto, "auto"}, {ConeSilhouettes::On, "on"}, {ConeSilhouettes::Off, "off"}};

template <class Mode>
const char* nameIn(NameTable<Mode> table, Mode m) {
  for (const auto& [mode, name] : table)
    if (mode == m) return name;
  return "?";
}

template <class Mode>
std::optional<Mode> parseIn(NameTable<Mode> table, const std::string& s) {
  for (const auto& [mode, name] : table)
    if (s == name) return mode;
  return std::nullopt;
}

template <class Mode>
std::vector<std::string> namesIn(NameTable<Mode> table) {
  std::vector<std::string> names;
  for (const auto& entry : table) names.emplace_back(entry.second);
  return names;
}

}  // namespace

const char* toString(ShadowMode m) { return nameIn(kShadowModes, m); }
const char* toString(ReflectionMode m) { return nameIn(kReflectionModes, m); }
const char* toString(ConeSilhouettes m) { return nameIn(kConeSilhouettes, m); }
const char* toString(Aov a) { return nameIn(kAovs, a); }

std::optional<ShadowMode> parseShadowMode(const std::string& s) { return parseIn(kShadowModes, s); }
std::optional<ReflectionMode> parseReflectionMode(const std::string& s) { return parseIn(kReflectionModes, s); }
std::optional<ConeSilhouettes> parseConeSilhouettes(const std::string& s) { return parseIn(kConeSilhouettes, s); }
std::optional<Aov> parseAov(const std::string& s) { return parseIn(kAovs, s); }

const std::vector<std::string>& shadowModeNames() {
  static const std::vector<std::string> names = namesIn(kShadowModes);
  return names;
}

const std::vector<std::string>& reflectionModeNames() {
  static const std::vector<std::string> names = namesIn(kReflectionModes);
  return names;
}

const std::vector<std::string>& aovNames() {
  static const std::vector<std::string> names = namesIn(kAovs);
  return names;
}

const std::vector<std::string>& coneSilhouettesNames() {
  static const std::vector<std::string> names = namesIn(kConeSilhouettes);
  return names;
}

ShadowMode defaultShadowMode() { return ShadowMode::Cone; }
ReflectionMode defaultReflectionMode() { return ReflectionMode::Cone; }

size_t Scene::triangleCount() const {
  size_t n = 0;
  for (const Mesh& m : meshes) n += m.triangles.size();
  return n;
}

}  // namespace ct
