// reduce_mesh: converts a triangle mesh to PLY, optionally simplified (meshoptimizer) or midpoint-subdivided.
// Used to produce scenes/meshes/bunny-*.ply from the npm package `bunny` (see scenes/meshes/README.md).
//
//   reduce_mesh <input> <output.ply> [--simplify N] [--subdivide K] [--binary] [--comment TEXT]
//
// <input> is either a CommonJS module of the npm `bunny` kind (`exports.positions=[[x,y,z],...];`
// `exports.cells=[[a,b,c],...];`, detected by the .js extension) or any file assimp reads (via importMesh).
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <meshoptimizer.h>
#include <nlohmann/json.hpp>

#include "scene/mesh_import.h"

namespace {

using Triangles = std::vector<std::array<uint32_t, 3>>;

struct TriMesh {
  std::vector<ct::Vec3> positions;
  Triangles triangles;
};

/// The JSON array that follows `exports.<name>=` in a CommonJS module.
nlohmann::json exportedArray(const std::string& text, const std::string& name) {
  const std::string marker = "exports." + name + "=";
  const size_t begin = text.find(marker);
  if (begin == std::string::npos) throw std::runtime_error("no '" + marker + "' in the module");
  size_t end = text.find(";", begin);
  const size_t nextExport = text.find("exports.", begin + marker.size());
  if (end == std::string::npos || (nextExport != std::string::npos && nextExport < end)) end = nextExport;
  return nlohmann::json::parse(text.substr(begin + marker.size(), end - begin - marker.size()));
}

TriMesh readJsModule(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  TriMesh mesh;
  for (const auto& p : exportedArray(text, "positions"))
    mesh.positions.push_back({p.at(0).get<float>(), p.at(1).get<float>(), p.at(2).get<float>()});
  for (const auto& c : exportedArray(text, "cells")) {
    if (c.size() != 3) throw std::runtime_error("a cell is not a triangle");
    mesh.triangles.push_back({c[0].get<uint32_t>(), c[1].get<uint32_t>(), c[2].get<uint32_t>()});
  }
  return mesh;
}

void validate(const TriMesh& m) {
  for (const ct::Vec3& p : m.positions)
    if (!ct::isFinite(p)) throw std::runtime_error("non-finite vertex");
  for (const auto& t : m.triangles)
    for (uint32_t i : t)
      if (i >= m.positions.size()) throw std::runtime_error(fmt::format("index {} out of range", i));
}

/// meshopt_simplify (edge collapses under a quadric error metric) down to about `targetTriangles`; the
/// vertex buffer is then compacted to the vertices still used.
TriMesh simplify(const TriMesh& in, size_t targetTriangles) {
  std::vector<uint32_t> indices;
  for (const auto& t : in.triangles) indices.insert(indices.end(), t.begin(), t.end());
  std::vector<uint32_t> out(indices.size());
  float error = 0;
  const size_t count = meshopt_simplify(out.data(), indices.data(), indices.size(), &in.positions[0].x,
                                        in.positions.size(), sizeof(ct::Vec3), targetTriangles * 3,
                                        /*target_error=*/1.0f, /*options=*/0, &error);
  out.resize(count);
  std::vector<ct::Vec3> vertices(in.positions.size());
  const size_t used = meshopt_optimizeVertexFetch(vertices.data(), out.data(), out.size(), in.positions.data(),
                                                  in.positions.size(), sizeof(ct::Vec3));
  vertices.resize(used);
  std::fprintf(stderr, "simplified to %zu triangles, relative error %.4f\n", count / 3, error);
  TriMesh r{std::move(vertices), {}};
  for (size_t i = 0; i < out.size(); i += 3) r.triangles.push_back({out[i], out[i + 1], out[i + 2]});
  return r;
}

/// One level of midpoint subdivision: each triangle becomes four; edge midpoints are shared between the two
/// triangles of an edge, so a closed input stays closed.
TriMesh subdivide(const TriMesh& in) {
  TriMesh r{in.positions, {}};
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> midpoints;
  auto midpoint = [&](uint32_t a, uint32_t b) {
    const auto key = std::minmax(a, b);
    const auto [it, inserted] = midpoints.try_emplace({key.first, key.second}, static_cast<uint32_t>(r.positions.size()));
    if (inserted) r.positions.push_back((r.positions[key.first] + r.positions[key.second]) * 0.5f);
    return it->second;
  };
  for (const auto& t : in.triangles) {
    const uint32_t ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
    r.triangles.push_back({t[0], ab, ca});
    r.triangles.push_back({ab, t[1], bc});
    r.triangles.push_back({ca, bc, t[2]});
    r.triangles.push_back({ab, bc, ca});
  }
  return r;
}

void writePly(const TriMesh& m, const std::string& path, bool binary, const std::string& comment) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  out << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\n";
  if (!comment.empty()) out << "comment " << comment << "\n";
  out << "element vertex " << m.positions.size() << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "element face " << m.triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  static_assert(std::endian::native == std::endian::little, "binary PLY writer assumes a little-endian host");
  for (const ct::Vec3& p : m.positions) {
    if (binary) out.write(reinterpret_cast<const char*>(&p), sizeof(float) * 3);
    else out << fmt::format("{} {} {}\n", p.x, p.y, p.z);  // shortest round-trip float text: exact values
  }
  for (const auto& t : m.triangles) {
    if (binary) {
      const uint8_t n = 3;
      const std::array<int32_t, 3> idx{int32_t(t[0]), int32_t(t[1]), int32_t(t[2])};
      out.write(reinterpret_cast<const char*>(&n), 1);
      out.write(reinterpret_cast<const char*>(idx.data()), sizeof(idx));
    } else {
      out << fmt::format("3 {} {} {}\n", t[0], t[1], t[2]);
    }
  }
  if (!out) throw std::runtime_error("error writing '" + path + "'");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Convert a triangle mesh to PLY, optionally simplified or midpoint-subdivided"};
  std::string input, output, comment;
  size_t simplifyTo = 0;
  int levels = 0;
  bool binary = false;
  app.add_option("input", input, "mesh file (.js module like npm 'bunny', or anything assimp reads)")->required();
  app.add_option("output", output, "output .ply")->required();
  app.add_option("--simplify", simplifyTo, "simplify to about this many triangles (meshopt_simplify)");
  app.add_option("--subdivide", levels, "midpoint-subdivide this many times (x4 triangles each)")->check(CLI::Range(0, 6));
  app.add_flag("--binary", binary, "write binary little-endian PLY instead of ASCII");
  app.add_option("--comment", comment, "a comment line for the PLY header");
  CLI11_PARSE(app, argc, argv);

  try {
    TriMesh mesh;
    if (input.size() > 3 && input.substr(input.size() - 3) == ".js") {
      mesh = readJsModule(input);
    } else {
      ct::Mesh m = ct::importMesh(input, {});
      mesh = {std::move(m.positions), std::move(m.triangles)};
    }
    validate(mesh);
    std::fprintf(stderr, "read %zu vertices, %zu triangles\n", mesh.positions.size(), mesh.triangles.size());
    if (simplifyTo > 0) mesh = simplify(mesh, simplifyTo);
    for (int i = 0; i < levels; ++i) mesh = subdivide(mesh);
    writePly(mesh, output, binary, comment);
    std::fprintf(stderr, "wrote %s: %zu vertices, %zu triangles\n", output.c_str(), mesh.positions.size(),
                 mesh.triangles.size());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "reduce_mesh: %s\n", e.what());
    return 1;
  }
  return 0;
}
