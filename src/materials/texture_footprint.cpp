#include "materials/texture_footprint.h"

namespace ct {

std::optional<TextureFootprint> textureFootprint(const ShadingPoint& sp) {
  if (!sp.hit.shape) return std::nullopt;
  const std::optional<UvChart> chart = sp.hit.shape->uvChart(sp.hit.prim);
  if (!chart) return std::nullopt;
  TextureFootprint f;
  f.st = chart->at(sp.p);
  if (!(sp.footprint > 0)) return f;
  // The footprint's axes across the view, moved along the view onto the plane: a - wo (a.n) / (wo.n).
  const Frame view = Frame::fromZ(sp.wo);
  const float cosView = std::max(dot(sp.wo, sp.ng), 1.0f / 64);  // ng faces wo
  auto onPlane = [&](const Vec3& axis) { return (axis - sp.wo * (dot(axis, sp.ng) / cosView)) * sp.footprint; };
  f.dx = chart->map(onPlane(view.s));
  f.dy = chart->map(onPlane(view.t));
  return f;
}

}  // namespace ct
