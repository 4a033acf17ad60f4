#include "scene/smooth_normals.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace ct {
namespace {

struct FaceGeometry {
  std::vector<Vec3> normal;                // unit face normal, or zero for a degenerate triangle
  std::vector<std::array<float, 3>> angle;  // interior angle at each corner, radians
};

float angleBetween(const Vec3& a, const Vec3& b) {
  const float la = length(a), lb = length(b);
  if (!(la > 0 && lb > 0)) return 0;
  return std::acos(std::clamp(dot(a, b) / (la * lb), -1.0f, 1.0f));
}

FaceGeometry faceGeometry(const Mesh& mesh) {
  FaceGeometry g;
  g.normal.reserve(mesh.triangles.size());
  g.angle.reserve(mesh.triangles.size());
  for (const auto& tri : mesh.triangles) {
    const Vec3 &a = mesh.positions[tri[0]], &b = mesh.positions[tri[1]], &c = mesh.positions[tri[2]];
    const Vec3 n = cross(b - a, c - a);
    const float len = length(n);
    const bool valid = len > 0 && std::isfinite(len);
    g.normal.push_back(valid ? n / len : Vec3{});
    if (!valid) g.angle.push_back({0, 0, 0});
    else g.angle.push_back({angleBetween(b - a, c - a), angleBetween(c - b, a - b), angleBetween(a - c, b - c)});
  }
  return g;
}

/// For each vertex, the (triangle, corner) pairs that use it, in compressed rows.
struct Incidence {
  std::vector<uint32_t> start;  // vertex v's corners are corners[start[v] .. start[v + 1])
  std::vector<std::pair<uint32_t, uint32_t>> corners;
};

Incidence incidence(const Mesh& mesh) {
  Incidence inc;
  inc.start.assign(mesh.positions.size() + 1, 0);
  for (const auto& tri : mesh.triangles)
    for (uint32_t v : tri) ++inc.start[v + 1];
  for (size_t v = 0; v < mesh.positions.size(); ++v) inc.start[v + 1] += inc.start[v];
  inc.corners.resize(inc.start.back());
  std::vector<uint32_t> fill(inc.start.begin(), inc.start.end() - 1);
  for (uint32_t t = 0; t < mesh.triangles.size(); ++t)
    for (uint32_t k = 0; k < 3; ++k) inc.corners[fill[mesh.triangles[t][k]]++] = {t, k};
  return inc;
}

/// The smooth normal of corner k of triangle t at vertex v.
Vec3 cornerNormal(const FaceGeometry& g, const Incidence& inc, uint32_t v, uint32_t t, float cosCrease) {
  const Vec3& own = g.normal[t];
  const bool ownValid = lengthSquared(own) > 0;
  Vec3 sum{};
  for (uint32_t i = inc.start[v]; i < inc.start[v + 1]; ++i) {
    const auto [f, k] = inc.corners[i];
    if (ownValid && f != t && dot(g.normal[f], own) < cosCrease) continue;
    sum += g.normal[f] * g.angle[f][k];
  }
  const float len = length(sum);
  if (len > 0 && std::isfinite(len)) return sum / len;
  return ownValid ? own : Vec3{0, 0, 1};
}

}  // namespace

void computeSmoothNormals(Mesh& mesh, float creaseDeg) {
  const FaceGeometry g = faceGeometry(mesh);
  const Incidence inc = incidence(mesh);
  // At 180 degrees every face counts, whatever its orientation.
  const float cosCrease = creaseDeg >= kSmoothAllDeg ? -2.0f : std::cos(creaseDeg * kPi / 180.0f);
  const size_t originalVertices = mesh.positions.size();
  mesh.normals.assign(originalVertices, Vec3{});
  std::vector<bool> assigned(originalVertices, false);
  // copies[v]: further vertices made for v's other normals (a few per vertex at most, searched linearly).
  std::vector<std::vector<uint32_t>> copies(originalVertices);
  for (uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    for (uint32_t k = 0; k < 3; ++k) {
      const uint32_t v = mesh.triangles[t][k];
      const Vec3 n = cornerNormal(g, inc, v, t, cosCrease);
      if (!assigned[v]) {
        assigned[v] = true;
        mesh.normals[v] = n;
        continue;
      }
      if (mesh.normals[v] == n) continue;
      uint32_t target = UINT32_MAX;
      for (uint32_t c : copies[v])
        if (mesh.normals[c] == n) target = c;
      if (target == UINT32_MAX) {
        target = static_cast<uint32_t>(mesh.positions.size());
        mesh.positions.push_back(mesh.positions[v]);
        if (!mesh.uvs.empty()) mesh.uvs.push_back(mesh.uvs[v]);
        mesh.normals.push_back(n);
        copies[v].push_back(target);
      }
      mesh.triangles[t][k] = target;
    }
  }
  // Vertices no triangle uses keep a valid unit normal.
  for (size_t v = 0; v < originalVertices; ++v)
    if (!assigned[v]) mesh.normals[v] = {0, 0, 1};
}

}  // namespace ct
