#include "materials/texture_footprint.h"

namespace ct {
namespace {

/// Solves d = a e1 + b e2 in the least-squares sense (the part of d in the triangle's plane): (a, b).
struct PlaneCoordinates {
  Vec3 e1, e2;
  double a11, a12, a22, det;
  PlaneCoordinates(const Vec3& edge1, const Vec3& edge2) : e1(edge1), e2(edge2) {
    a11 = dot(e1, e1), a12 = dot(e1, e2), a22 = dot(e2, e2);
    det = a11 * a22 - a12 * a12;
  }
  Vec2 of(const Vec3& d) const {
    const double b1 = dot(d, e1), b2 = dot(d, e2);
    return {static_cast<float>((a22 * b1 - a12 * b2) / det), static_cast<float>((a11 * b2 - a12 * b1) / det)};
  }
};

}  // namespace

std::optional<TextureFootprint> textureFootprint(const Scene& scene, const ShadingPoint& sp) {
  if (sp.hit.kind != SurfaceHit::Kind::Triangle) return std::nullopt;
  const Mesh& mesh = scene.meshes[sp.hit.geom];
  if (mesh.uvs.empty()) return std::nullopt;
  const auto& tri = mesh.triangles[sp.hit.prim];
  const Vec3& p0 = mesh.positions[tri[0]];
  const PlaneCoordinates plane(mesh.positions[tri[1]] - p0, mesh.positions[tri[2]] - p0);
  if (!(plane.det > 0)) return std::nullopt;
  const Vec2 uv0 = mesh.uvs[tri[0]], uv1 = mesh.uvs[tri[1]], uv2 = mesh.uvs[tri[2]];
  const Vec2 du{uv1.x - uv0.x, uv1.y - uv0.y}, dv{uv2.x - uv0.x, uv2.y - uv0.y};
  auto toTexture = [&](const Vec2& b) { return Vec2{b.x * du.x + b.y * dv.x, b.x * du.y + b.y * dv.y}; };

  TextureFootprint f;
  const Vec2 offset = toTexture(plane.of(sp.p - p0));
  f.st = {uv0.x + offset.x, uv0.y + offset.y};
  if (!(sp.footprint > 0)) return f;
  // The footprint's axes across the view, moved along the view onto the plane: a - wo (a.n) / (wo.n).
  const Frame view = Frame::fromZ(sp.wo);
  const float cosView = std::max(dot(sp.wo, sp.ng), 1.0f / 64);  // ng faces wo
  auto onPlane = [&](const Vec3& axis) { return (axis - sp.wo * (dot(axis, sp.ng) / cosView)) * sp.footprint; };
  f.dx = toTexture(plane.of(onPlane(view.s)));
  f.dy = toTexture(plane.of(onPlane(view.t)));
  return f;
}

}  // namespace ct
