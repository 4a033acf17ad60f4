#include "scene/procedural.h"

#include <map>

namespace ct {

Mesh makeIcosphere(const Vec3& centre, float radius, int levels, uint32_t material) {
  const float g = (1 + std::sqrt(5.0f)) / 2;
  std::vector<Vec3> p = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
                         {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
  for (Vec3& v : p) v = normalize(v);
  std::vector<std::array<uint32_t, 3>> t = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                            {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                            {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                            {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    // Each edge's midpoint is made once, so neighbouring faces share it exactly.
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    const auto midpoint = [&](uint32_t a, uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      p.push_back(normalize(p[a] + p[b]));
      return mid[key] = static_cast<uint32_t>(p.size() - 1);
    };
    std::vector<std::array<uint32_t, 3>> next;
    next.reserve(t.size() * 4);
    for (const auto& f : t) {
      const uint32_t a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      next.insert(next.end(), {{f[0], a, c}, {f[1], b, a}, {f[2], c, b}, {a, b, c}});
    }
    t.swap(next);
  }
  Mesh m;
  m.positions.reserve(p.size());
  for (const Vec3& v : p) m.positions.push_back(centre + v * radius);
  m.triangles = std::move(t);
  m.material = material;
  m.source = "icosphere";
  return m;
}

}  // namespace ct
