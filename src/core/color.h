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

}  // namespace ct
