#include "scene/mesh_import.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <array>
#include <assimp/Importer.hpp>
#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include <fmt/format.h>

#include "scene/file_materials.h"

namespace ct {
namespace {

struct Mat3d {
  double m[3][3];
  std::array<double, 3> apply(const std::array<double, 3>& v) const {
    return {m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
            m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
            m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]};
  }
};

Mat3d mulM(const Mat3d& a, const Mat3d& b) {
  Mat3d r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r.m[i][j] += a.m[i][k] * b.m[k][j];
  return r;
}

/// R = Rz * Ry * Rx: applied to a column vector, x rotates first, z last. Right-handed, degrees.
Mat3d rotation(const Vec3& deg) {
  const double k = kPiD / 180.0;
  const double cx = std::cos(deg.x * k), sx = std::sin(deg.x * k);
  const double cy = std::cos(deg.y * k), sy = std::sin(deg.y * k);
  const double cz = std::cos(deg.z * k), sz = std::sin(deg.z * k);
  const Mat3d rx{{{1, 0, 0}, {0, cx, -sx}, {0, sx, cx}}};
  const Mat3d ry{{{cy, 0, sy}, {0, 1, 0}, {-sy, 0, cy}}};
  const Mat3d rz{{{cz, -sz, 0}, {sz, cz, 0}, {0, 0, 1}}};
  return mulM(rz, mulM(ry, rx));
}

Vec3 toVec3(const std::array<double, 3>& v) {
  return {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
}

/// Precomputed linear parts, so a whole mesh is transformed with one matrix product per vertex.
struct TransformMatrices {
  Mat3d point;   // R S
  Mat3d normal;  // (R S)^-T = R S^-1
  std::array<double, 3> translate;
  explicit TransformMatrices(const MeshTransform& t) {
    const Mat3d r = rotation(t.rotateDeg);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        point.m[i][j] = r.m[i][j] * t.scale[j];
        normal.m[i][j] = r.m[i][j] / t.scale[j];
      }
    translate = {t.translate.x, t.translate.y, t.translate.z};
  }
  Vec3 applyPoint(const Vec3& p) const {
    const auto q = point.apply({p.x, p.y, p.z});
    return toVec3({q[0] + translate[0], q[1] + translate[1], q[2] + translate[2]});
  }
  Vec3 applyNormal(const Vec3& n) const {
    const auto q = normal.apply({n.x, n.y, n.z});
    const double len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
    return toVec3({q[0] / len, q[1] / len, q[2] / len});
  }
};

/// Exact-value vertex key; -0 and +0 compare equal (adding +0.0f canonicalises the sign of zero).
struct VertexKey {
  std::array<float, 6> v;
  bool operator==(const VertexKey& o) const { return v == o.v; }
};
struct VertexKeyHash {
  size_t operator()(const VertexKey& k) const {
    uint64_t h = 1469598103934665603ull;  // FNV-1a over the bit patterns
    for (float f : k.v) {
      h ^= std::bit_cast<uint32_t>(f);
      h *= 1099511628211ull;
    }
    return static_cast<size_t>(h ^ (h >> 29));
  }
};

std::string readableProblem(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) return "no such file";
  if (fs::is_directory(path, ec)) return "is a directory";
  std::ifstream probe(path, std::ios::binary);
  if (!probe) return "cannot open for reading";
  return {};
}

/// PLY headers declare element counts that assimp allocates for before reading: a 200-byte file claiming 4e9
/// vertices asks for 48 GB (out of memory, or the OOM killer). Every element needs at least one byte per property
/// (binary) or two per property (ASCII: a digit and a separator), so a larger count cannot be honest.
std::string plyHeaderProblem(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || line.rfind("ply", 0) != 0) return {};  // not a PLY file: assimp decides
  std::error_code ec;
  const uintmax_t fileSize = std::filesystem::file_size(path, ec);
  if (ec) return {};
  bool ascii = false;
  std::string element;
  uint64_t count = 0, properties = 0;
  auto check = [&]() -> std::string {
    if (element.empty()) return {};
    const double needed = static_cast<double>(count) * static_cast<double>(properties) *
                          (ascii ? 2.0 : 1.0);
    if (needed <= static_cast<double>(fileSize)) return {};
    return fmt::format("the header declares {} '{}' elements but the file holds only {} bytes", count, element,
                       fileSize);
  };
  for (int lines = 0; lines < 10000 && std::getline(in, line); ++lines) {
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "format") {
      std::string kind;
      words >> kind;
      ascii = kind == "ascii";
    } else if (keyword == "element" || keyword == "end_header") {
      if (std::string problem = check(); !problem.empty()) return problem;
      if (keyword == "end_header") return {};
      element.clear();
      words >> element >> count;
      if (!words) return {};  // malformed: assimp reports it
      properties = 0;
    } else if (keyword == "property") {
      ++properties;
    }
  }
  return {};
}

}  // namespace

Vec3 applyTransform(const MeshTransform& t, const Vec3& p) { return TransformMatrices(t).applyPoint(p); }

Vec3 applyNormalTransform(const MeshTransform& t, const Vec3& n) {
  return TransformMatrices(t).applyNormal(n);
}

bool transformMirrors(const MeshTransform& t) {
  return (t.scale.x < 0) != ((t.scale.y < 0) != (t.scale.z < 0));
}

Mesh importMesh(const std::string& path, const MeshTransform& t, MeshFileContents* contents) {
  // Step 1: read with assimp. Node transforms are baked in, polygons triangulated, points and lines split off
  // (and skipped below).
  if (const std::string problem = readableProblem(path); !problem.empty())
    throw std::runtime_error(fmt::format("cannot read '{}': {}", path, problem));
  if (const std::string problem = plyHeaderProblem(path); !problem.empty())
    throw std::runtime_error(fmt::format("cannot read '{}': {}", path, problem));
  Assimp::Importer importer;
  const aiScene* ai = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_SortByPType);
  if (ai == nullptr) throw std::runtime_error(fmt::format("cannot read '{}': {}", path, importer.GetErrorString()));
  size_t faces = 0;
  for (unsigned m = 0; m < ai->mNumMeshes; ++m)
    if (ai->mMeshes[m]->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) faces += ai->mMeshes[m]->mNumFaces;
  if (faces == 0) throw std::runtime_error(fmt::format("'{}' contains no triangles", path));
  if (contents && contents->inspect) contents->inspect(*ai);
  ai = importer.ApplyPostProcessing(aiProcess_PreTransformVertices);
  if (ai == nullptr) throw std::runtime_error(fmt::format("cannot read '{}': {}", path, importer.GetErrorString()));

  auto hasTriangles = [](const aiMesh* m) { return (m->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) != 0; };
  bool hasNormals = true;
  for (unsigned m = 0; m < ai->mNumMeshes; ++m)
    if (hasTriangles(ai->mMeshes[m])) hasNormals = hasNormals && ai->mMeshes[m]->HasNormals();

  // Step 2: merge all meshes into one vertex list (file order) and one triangle list.
  std::vector<Vec3> rawPositions, rawNormals;
  std::vector<std::array<uint32_t, 3>> rawTriangles;
  std::vector<uint32_t> rawMaterials;
  bool normalsUsable = hasNormals;
  for (unsigned m = 0; m < ai->mNumMeshes; ++m) {
    const aiMesh* am = ai->mMeshes[m];
    if (!hasTriangles(am)) continue;  // point and line meshes
    const auto base = static_cast<uint32_t>(rawPositions.size());
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D& p = am->mVertices[v];
      if (!isFinite(Vec3{p.x, p.y, p.z}))
        throw std::runtime_error(
            fmt::format("'{}': vertex {} is not finite ({}, {}, {})", path, rawPositions.size(), p.x, p.y, p.z));
      rawPositions.push_back({p.x, p.y, p.z});
      if (hasNormals) {
        const Vec3 n{am->mNormals[v].x, am->mNormals[v].y, am->mNormals[v].z};
        if (!isFinite(n) || lengthSquared(n) == 0) normalsUsable = false;
        rawNormals.push_back(n);
      }
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;
      for (unsigned k = 0; k < 3; ++k)
        if (face.mIndices[k] >= am->mNumVertices)
          throw std::runtime_error(fmt::format("cannot read '{}': face {} has vertex index {} out of range ({} vertices)",
                                               path, f, face.mIndices[k], am->mNumVertices));
      rawTriangles.push_back({base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
      rawMaterials.push_back(am->mMaterialIndex);
    }
  }

  // Step 3: join vertices with identical values (position, plus normal when normals are kept), keeping the
  // first occurrence's order; drop triangles the join collapsed.
  Mesh mesh;
  mesh.source = path;
  std::vector<Vec3> normals;
  std::vector<uint32_t> remap(rawPositions.size());
  std::unordered_map<VertexKey, uint32_t, VertexKeyHash> joined;
  for (size_t v = 0; v < rawPositions.size(); ++v) {
    const Vec3& p = rawPositions[v];
    const Vec3 n = normalsUsable ? rawNormals[v] : Vec3{};
    const VertexKey key{{p.x + 0.0f, p.y + 0.0f, p.z + 0.0f, n.x + 0.0f, n.y + 0.0f, n.z + 0.0f}};
    const auto [it, inserted] = joined.try_emplace(key, static_cast<uint32_t>(mesh.positions.size()));
    if (inserted) {
      mesh.positions.push_back(p);
      if (normalsUsable) normals.push_back(n);
    }
    remap[v] = it->second;
  }
  for (size_t r = 0; r < rawTriangles.size(); ++r) {
    const auto& raw = rawTriangles[r];
    const std::array<uint32_t, 3> tri{remap[raw[0]], remap[raw[1]], remap[raw[2]]};
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) continue;
    mesh.triangles.push_back(tri);
    if (contents) contents->triangleMaterial.push_back(rawMaterials[r]);
  }
  if (mesh.triangles.empty()) throw std::runtime_error(fmt::format("'{}' contains no triangles", path));

  if (contents)
    for (unsigned m = 0; m < ai->mNumMaterials; ++m)
      contents->materials.push_back(mapFileMaterial(*ai->mMaterials[m], contents->materialPrefix, contents->ignored));

  // Step 4: transform into world space; mirrored transforms flip the winding to keep face orientation.
  const TransformMatrices tm(t);
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    mesh.positions[i] = tm.applyPoint(mesh.positions[i]);
    if (!isFinite(mesh.positions[i]))
      throw std::runtime_error(fmt::format("'{}': vertex {} is not finite after the transform", path, i));
  }
  if (normalsUsable) {
    mesh.normals.reserve(normals.size());
    for (const Vec3& n : normals) mesh.normals.push_back(tm.applyNormal(n));
  }
  if (transformMirrors(t))
    for (auto& tri : mesh.triangles) std::swap(tri[1], tri[2]);
  return mesh;
}

}  // namespace ct
