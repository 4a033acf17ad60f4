// Linear RGB radiance / reflectance triple.
#pragma once

#include <cmath>

namespace ct {

struct Color {
  float r = 0, g = 0, b = 0;

  constexpr Color() = default;
  constexpr Color(float r_, float g_, float b_) : r(r_), g(g_), b(b_) {}
  constexpr explicit Color(float v) : r(v), g(v), b(v) {}

  constexpr Color& operator+=(const Color& o) { r += o.r; g += o.g; b += o.b; return *this; }
  constexpr Color& operator*=(const Color& o) { r *= o.r; g *= o.g; b *= o.b; return *this; }
  constexpr Color& operator*=(float s) { r *= s; g *= s; b *= s; return *this; }
  constexpr bool operator==(const Color&) const = default;

  constexpr bool isBlack() const { return r == 0 && g == 0 && b == 0; }
  constexpr float maxComponent() const { return r > g ? (r > b ? r : b) : (g > b ? g : b); }
  /// Rec. 709 luminance.
  constexpr float luminance() const { return 0.2126f * r + 0.7152f * g + 0.0722f * b; }
};

constexpr Color operator+(Color a, const Color& b) { return a += b; }
constexpr Color operator-(const Color& a, const Color& b) { return {a.r - b.r, a.g - b.g, a.b - b.b}; }
constexpr Color operator*(Color a, const Color& b) { return a *= b; }
constexpr Color operator*(Color a, float s) { return a *= s; }
constexpr Color operator*(float s, Color a) { return a *= s; }
constexpr Color operator/(const Color& a, float s) { return a * (1.0f / s); }

/// sRGB electro-optical transfer (IEC 61966-2-1): encoded value in [0, 1] -> linear value in [0, 1].
/// c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055)^2.4. Inputs outside [0, 1] follow the same formula
/// (negative inputs use the linear segment).
inline float srgbToLinear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }

/// Inverse of srgbToLinear: linear value in [0, 1] -> encoded value in [0, 1].
/// v <= 0.0031308 ? 12.92 v : 1.055 v^(1/2.4) - 0.055. No clamping.
inline float linearToSrgb(float v) { return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f; }

}  // namespace ct
