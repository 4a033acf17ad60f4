#include "scene/procedural.h"

#include <unordered_map>

#include "core/rng.h"

namespace ct {
namespace {

/// Splits every triangle into four at its edge midpoints. Each edge's midpoint is made once (makeMid(a, b) appends
/// it to the vertex arrays and returns its index), so neighbouring faces share it exactly.
template <class MakeMid>
void splitAtMidpoints(std::vector<std::array<uint32_t, 3>>& t, MakeMid&& makeMid) {
  std::unordered_map<uint64_t, uint32_t> mid;
  mid.reserve(t.size() * 2);
  const auto midpoint = [&](uint32_t a, uint32_t b) {
    const auto [lo, hi] = std::minmax(a, b);
    const auto [it, inserted] = mid.try_emplace((uint64_t(lo) << 32) | hi, 0u);
    if (inserted) it->second = makeMid(lo, hi);
    return it->second;
  };
  std::vector<std::array<uint32_t, 3>> next;
  next.reserve(t.size() * 4);
  for (const auto& f : t) {
    const uint32_t a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
    next.insert(next.end(), {{f[0], a, c}, {f[1], b, a}, {f[2], c, b}, {a, b, c}});
  }
  t.swap(next);
}

}  // namespace

Mesh makeIcosphere(const Vec3& centre, float radius, int levels, uint32_t material) {
  const float g = (1 + std::sqrt(5.0f)) / 2;
  std::vector<Vec3> p = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
                         {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
  for (Vec3& v : p) v = normalize(v);
  std::vector<std::array<uint32_t, 3>> t = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                            {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                            {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                            {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < levels; ++l)
    splitAtMidpoints(t, [&](uint32_t a, uint32_t b) {
      p.push_back(normalize(p[a] + p[b]));
      return static_cast<uint32_t>(p.size() - 1);
    });
  Mesh m;
  m.positions.reserve(p.size());
  for (const Vec3& v : p) m.positions.push_back(centre + v * radius);
  m.triangles = std::move(t);
  m.material = material;
  m.source = "icosphere";
  return m;
}

Mesh subdivideMidpoints(Mesh mesh, int levels) {
  for (int l = 0; l < levels; ++l)
    splitAtMidpoints(mesh.triangles, [&](uint32_t a, uint32_t b) {
      mesh.positions.push_back((mesh.positions[a] + mesh.positions[b]) * 0.5f);
      if (!mesh.normals.empty()) {
        const Vec3 n = mesh.normals[a] + mesh.normals[b];
        mesh.normals.push_back(length(n) > 0 ? normalize(n) : mesh.normals[a]);
      }
      return static_cast<uint32_t>(mesh.positions.size() - 1);
    });
  return mesh;
}

Mesh makeBumpySphere(const Vec3& centre, float radius, int levels, float bump, uint64_t seed, uint32_t material) {
  Mesh m = makeIcosphere(centre, radius, levels, material);
  Rng rng(seed);
  Vec3 k[3];
  for (auto& v : k) v = Vec3{rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f, rng.nextFloat() - 0.5f} * 9.0f;
  for (Vec3& p : m.positions) {
    const Vec3 u = (p - centre) / radius;
    const float f = std::sin(dot(u, k[0])) * std::cos(dot(u, k[1])) + 0.5f * std::sin(dot(u, k[2]));
    p = centre + u * (radius * (1 + bump * f));
  }
  m.source = "bumpy sphere";
  return m;
}

Mesh roughen(Mesh mesh, float amount, uint64_t seed) {
  std::vector<Vec3> normal(mesh.positions.size(), Vec3{0, 0, 0});
  double edgeSum = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3 &a = mesh.positions[t[0]], &b = mesh.positions[t[1]], &c = mesh.positions[t[2]];
    const Vec3 n = cross(b - a, c - a);
    for (const uint32_t v : t) normal[v] = normal[v] + n;
    edgeSum += double(length(b - a)) + length(c - b) + length(a - c);
  }
  if (mesh.triangles.empty()) return mesh;
  const float step = amount * float(edgeSum / (3.0 * mesh.triangles.size()));
  Rng rng(seed);
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    const float offset = step * (2 * rng.nextFloat() - 1);  // drawn for every vertex: the same seed, the same mesh
    const float len = length(normal[v]);
    if (len > 0) mesh.positions[v] = mesh.positions[v] + normal[v] * (offset / len);
  }
  mesh.normals.clear();
  return mesh;
}

Mesh splitVerticesPerFace(const Mesh& mesh) {
  Mesh out = mesh.emptyCopy();
  out.triangles = mesh.triangles;
  for (auto& t : out.triangles)
    for (uint32_t& v : t) {
      const uint32_t copy = uint32_t(out.positions.size());
      out.positions.push_back(mesh.positions[v]);
      if (!mesh.normals.empty()) out.normals.push_back(mesh.normals[v]);
      if (!mesh.uvs.empty()) out.uvs.push_back(mesh.uvs[v]);
      v = copy;
    }
  return out;
}

}  // namespace ct
