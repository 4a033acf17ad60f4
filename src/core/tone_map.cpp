#include "core/tone_map.h"

#include <algorithm>
#include <cmath>

namespace ct {
namespace {

float clamp01(float x) { return std::isnan(x) ? 0.0f : std::clamp(x, 0.0f, 1.0f); }

float aces(float x) {
  x = std::max(x, 0.0f);
  return clamp01(x * (2.51f * x + 0.03f) / (x * (2.43f * x + 0.59f) + 0.14f));
}

float hable(float x) {
  constexpr float A = 0.15f, B = 0.50f, C = 0.10f, D = 0.20f, E = 0.02f, F = 0.30f;
  return (x * (A * x + C * B) + D * E) / (x * (A * x + B) + D * F) - E / F;
}

float filmic(float x) {
  constexpr float kWhite = 11.2f;
  return clamp01(hable(std::max(x, 0.0f)) / hable(kWhite));
}

}  // namespace

const std::vector<std::string>& toneCurveNames() {
  static const std::vector<std::string> names{"clamp", "aces", "filmic"};
  return names;
}

const char* toString(ToneCurve c) { return toneCurveNames()[static_cast<size_t>(c)].c_str(); }

std::optional<ToneCurve> parseToneCurve(const std::string& s) {
  const auto& names = toneCurveNames();
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == s) return static_cast<ToneCurve>(i);
  return std::nullopt;
}

float toneCurve(ToneCurve c, float x) {
  if (std::isnan(x)) return 0;
  switch (c) {
    case ToneCurve::Clamp: return clamp01(x);
    case ToneCurve::Aces: return aces(x);
    case ToneCurve::Filmic: return filmic(x);
  }
  return clamp01(x);
}

Color applyLook(const Look& look, const Color& c) {
  const float k = std::exp2(look.exposureEv);
  return {toneCurve(look.curve, k * c.r), toneCurve(look.curve, k * c.g), toneCurve(look.curve, k * c.b)};
}

}  // namespace ct
