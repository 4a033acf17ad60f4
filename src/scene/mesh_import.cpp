#include "scene/mesh_import.h"

#include <assimp/BaseImporter.h>
#include <assimp/DefaultIOSystem.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <array>
#include <assimp/Importer.hpp>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <unordered_map>

#include <fmt/format.h>

#include "core/file_extension.h"
#include "io/input_file.h"
#include "scene/file_materials.h"
#include "scene/gltf_json.h"
#include "scene/gltf_scene.h"
#include "scene/mtl_reader.h"
#include "scene/obj_reader.h"
#include "scene/ply_reader.h"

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
  std::array<float, 8> v;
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


/// Files assimp opens (the mesh, and the buffers, images and MTL files it names) must be ones checkReferencedFile
/// allows (inside the mesh's folder or the scene's referenced_folders, regular, within the size limit); anything
/// else is refused and remembered for the message.
class ConfinedIOSystem : public Assimp::DefaultIOSystem {
 public:
  ConfinedIOSystem(const std::string& meshPath, const std::vector<std::string>& referencedFolders)
      : m_meshPath(meshPath), m_folders(referencedFolders) {}
  bool Exists(const char* file) const override { return checkReferencedFile(file, m_meshPath, m_folders).problem.empty(); }
  Assimp::IOStream* Open(const char* file, const char* mode) override {
    if (std::strchr(mode, 'w') || std::strchr(mode, 'a') || std::strchr(mode, '+')) {
      m_refusal = fmt::format("refused to open '{}' for writing", file);
      return nullptr;
    }
    if (ReferencedFileCheck check = checkReferencedFile(file, m_meshPath, m_folders); !check.problem.empty()) {
      if (!check.missing) m_refusal = std::move(check.problem);  // a missing file is assimp's to report (or to do without)
      return nullptr;
    }
    return Assimp::DefaultIOSystem::Open(file, mode);
  }
  const std::string& refusal() const { return m_refusal; }

 private:
  std::string m_meshPath;
  std::vector<std::string> m_folders;
  std::string m_refusal;
};

/// Keeps only the importers of the file's extension `ext` (the removed ones are deleted here: the importer no longer
/// owns them).
void restrictImporters(Assimp::Importer& importer, const std::string& ext) {
  std::vector<Assimp::BaseImporter*> unwanted;
  for (size_t i = 0; i < importer.GetImporterCount(); ++i) {
    const std::string extensions = std::string(" ") + importer.GetImporterInfo(i)->mFileExtensions + " ";
    const bool wanted = extensions.find(fmt::format(" {} ", ext.substr(1))) != std::string::npos;
    if (!wanted) unwanted.push_back(importer.GetImporter(i));
  }
  for (Assimp::BaseImporter* imp : unwanted)
    if (importer.UnregisterLoader(imp) == aiReturn_SUCCESS) delete imp;
}

/// Checks what assimp returned before using it: present arrays, whole faces, finite positions.
void checkAssimpMesh(const std::string& path, const aiMesh* am) {
  if (am == nullptr || (am->mNumVertices > 0 && am->mVertices == nullptr) || (am->mNumFaces > 0 && am->mFaces == nullptr))
    throw std::runtime_error(fmt::format("cannot read '{}': the importer returned an incomplete mesh", path));
  for (unsigned f = 0; f < am->mNumFaces; ++f)
    if (am->mFaces[f].mNumIndices > 0 && am->mFaces[f].mIndices == nullptr)
      throw std::runtime_error(fmt::format("cannot read '{}': the importer returned an incomplete face", path));
}

/// Reads a glTF file with assimp: node transforms baked in, polygons triangulated, points and
/// lines skipped. `contents`, when given, sees the file before its hierarchy is flattened and gets its materials.
RawMesh readWithAssimp(const std::string& path, const std::string& ext, MeshFileContents* contents,
                       const std::vector<std::string>& referencedFolders) {
  Assimp::Importer importer;
  restrictImporters(importer, ext);
  auto* io = new ConfinedIOSystem(path, referencedFolders);
  importer.SetIOHandler(io);  // the importer owns and deletes it
  auto fail = [&](const std::string& assimpMessage) -> std::runtime_error {
    return std::runtime_error(
        fmt::format("cannot read '{}': {}", path, io->refusal().empty() ? assimpMessage : io->refusal()));
  };
  // The file's own JSON, before assimp reads it (which asserts on a malformed KHR_texture_transform): the texture
  // coordinates each base colour texture reads, its TEXCOORD_n set and the transform (assimp 5.2.5 converts the
  // transform to its own conventions and drops the extension's texCoord).
  const nlohmann::json doc = gltfJson(path);
  std::vector<GltfUvMapping> uvMappings;
  try {
    uvMappings = baseColorUvMappings(doc);
  } catch (const std::runtime_error& e) {
    throw fail(e.what());
  }
  if (!contents) uvMappings.clear();  // a material given by the scene reads the file's first set as it is
  const aiScene* ai = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_SortByPType);
  if (ai == nullptr) throw fail(importer.GetErrorString());
  if (!io->refusal().empty()) throw fail("");
  if (ai->mNumMeshes == 0) return {};  // "contains no triangles"
  if (contents && contents->inspect) contents->inspect(*ai);
  if (contents) noteIgnoredGltfContent(doc, contents->ignored);
  ai = importer.ApplyPostProcessing(aiProcess_PreTransformVertices);
  if (ai == nullptr || (ai->mNumMeshes > 0 && ai->mMeshes == nullptr)) throw fail(importer.GetErrorString());

  RawMesh raw;
  bool hasNormals = true, hasUvs = true;
  for (unsigned m = 0; m < ai->mNumMeshes; ++m) {
    const aiMesh* am = ai->mMeshes[m];
    checkAssimpMesh(path, am);
    if (!(am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;  // point and line meshes
    hasNormals = hasNormals && am->HasNormals();
    const GltfUvMapping uvMap = am->mMaterialIndex < uvMappings.size() ? uvMappings[am->mMaterialIndex] : GltfUvMapping{};
    hasUvs = hasUvs && uvMap.set < AI_MAX_NUMBER_OF_TEXTURECOORDS && am->HasTextureCoords(uvMap.set);
    const auto base = static_cast<uint32_t>(raw.positions.size());
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      raw.positions.push_back({am->mVertices[v].x, am->mVertices[v].y, am->mVertices[v].z});
      if (hasNormals) raw.normals.push_back({am->mNormals[v].x, am->mNormals[v].y, am->mNormals[v].z});
      // assimp flipped v to OpenGL's convention: 1 - v is glTF's again, the space of the transform.
      if (hasUvs) raw.uvs.push_back(uvMap.apply({am->mTextureCoords[uvMap.set][v].x, 1 - am->mTextureCoords[uvMap.set][v].y}));
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;
      for (unsigned k = 0; k < 3; ++k)
        if (face.mIndices[k] >= am->mNumVertices)
          throw std::runtime_error(fmt::format("cannot read '{}': face {} has vertex index {} out of range ({} vertices)",
                                               path, f, face.mIndices[k], am->mNumVertices));
      raw.triangles.push_back({base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
      raw.triangleMaterials.push_back(am->mMaterialIndex);
    }
  }
  if (!hasNormals) raw.normals.clear();
  if (!hasUvs) raw.uvs.clear();
  if (contents) {
    auto texture = [&](const std::string& name) {
      try {
        contents->textures.push_back(fileTexture(*ai, path, name, referencedFolders));
      } catch (const std::runtime_error& e) {
        throw fail(e.what());
      }
      return static_cast<uint32_t>(contents->textures.size() - 1);
    };
    for (unsigned m = 0; m < ai->mNumMaterials; ++m)
      contents->materials.push_back(
          mapFileMaterial(*ai->mMaterials[m], contents->materialPrefix, contents->ignored, texture));
    const bool textured = std::any_of(contents->materials.begin(), contents->materials.end(),
                                      [](const Material& m) { return m.diffuseTexture.has_value(); });
    if (textured && !hasUvs)
      contents->ignored.insert("base colour textures (a mesh lacks the texture coordinates they read)");
  }
  return raw;
}

/// Finite positions and in-range indices; normals are kept only when every one is finite and non-zero.
void validateRawMesh(const std::string& path, RawMesh& raw) {
  for (size_t v = 0; v < raw.positions.size(); ++v)
    if (!isFinite(raw.positions[v]))
      throw std::runtime_error(fmt::format("'{}': vertex {} is not finite ({}, {}, {})", path, v, raw.positions[v].x,
                                           raw.positions[v].y, raw.positions[v].z));
  for (size_t t = 0; t < raw.triangles.size(); ++t)
    for (uint32_t i : raw.triangles[t])
      if (i >= raw.positions.size())
        throw std::runtime_error(fmt::format("cannot read '{}': face {} has vertex index {} out of range ({} vertices)",
                                             path, t, i, raw.positions.size()));
  bool usable = raw.normals.size() == raw.positions.size();
  for (const Vec3& n : raw.normals) usable = usable && isFinite(n) && lengthSquared(n) > 0;
  if (!usable) raw.normals.clear();
  bool uvsUsable = raw.uvs.size() == raw.positions.size();
  for (const Vec2& uv : raw.uvs) uvsUsable = uvsUsable && std::isfinite(uv.x) && std::isfinite(uv.y);
  if (!uvsUsable) raw.uvs.clear();
}

/// The MTL library `name` an OBJ names, read from the OBJ's folder (which it must lie inside), size-capped.
MtlLibrary readMtlLibrary(const std::string& objPath, const std::string& name,
                          const std::vector<std::string>& referencedFolders) {
  const std::string path = (std::filesystem::path(objPath).parent_path() / name).lexically_normal().string();
  if (const ReferencedFileCheck check = checkReferencedFile(path, objPath, referencedFolders); !check.problem.empty())
    throw std::runtime_error(fmt::format("mtllib '{}': {}", name, check.problem));
  return parseMtl(readInputFile(path, kMaxMeshFileBytes), path);
}

/// An OBJ's materials into `contents` (mapMtlMaterial, by the index of their `usemtl` name), its triangles'
/// material indices kept; a `usemtl` naming no material of its libraries is an error "<obj>:<line>: ...".
void readObjMaterials(const std::string& path, const ObjMaterialUse& use, MeshFileContents& contents,
                      const std::vector<std::string>& referencedFolders) {
  contents.ignored.insert(use.ignored.begin(), use.ignored.end());
  std::vector<MtlMaterial> defined;
  for (const std::string& library : use.libraries) {
    MtlLibrary lib = readMtlLibrary(path, library, referencedFolders);
    defined.insert(defined.end(), lib.materials.begin(), lib.materials.end());
    contents.ignored.merge(lib.ignored);
  }
  auto texture = [&](const std::string& name) {
    contents.textures.push_back(meshFolderTexture(path, name, referencedFolders));
    return static_cast<uint32_t>(contents.textures.size() - 1);
  };
  for (size_t i = 0; i < use.names.size(); ++i) {
    const auto found = std::find_if(defined.begin(), defined.end(), [&](auto& m) { return m.name == use.names[i]; });
    if (found == defined.end())
      throw std::runtime_error(fmt::format("{}:{}: usemtl '{}': no such material in {}", path, use.firstUseLine[i],
                                           use.names[i].substr(0, 80),
                                           use.libraries.empty() ? "(no mtllib)" : fmt::format("'{}'", fmt::join(use.libraries, "', '"))));
    contents.materials.push_back(mapMtlMaterial(*found, contents.materialPrefix, texture));
  }
}

/// An OBJ read by our own reader, with its MTL materials when `contents` wants them.
RawMesh readObj(const std::string& path, const std::string& data, MeshFileContents* contents,
                const std::vector<std::string>& referencedFolders) {
  if (!contents) return parseObj(data);
  ObjMaterialUse use;
  RawMesh raw = parseObj(data, use);
  readObjMaterials(path, use, *contents, referencedFolders);
  return raw;
}

/// Reads the file into a validated triangle soup, by format: PLY, OBJ and its MTL libraries by our own readers
/// (ply_reader.h, obj_reader.h, mtl_reader.h), glTF by assimp. assimp's other importers are unregistered, so no
/// file, whatever its name or content, reaches an importer that is not fuzzed; "cannot read '<path>': <reason>"
/// on any problem.
RawMesh readRawMesh(const std::string& path, MeshFileContents* contents, const std::vector<std::string>& referencedFolders) {
  if (const std::string problem = inputFileProblem(path, kMaxMeshFileBytes); !problem.empty())
    throw std::runtime_error(fmt::format("cannot read '{}': {}", path, problem));
  const std::string ext = lowerExtension(path);
  const bool own = ext == ".ply" || ext == ".obj";
  if (!own && !isGltfPath(path))
    throw std::runtime_error(fmt::format("cannot read '{}': unsupported mesh format '{}' (supported: .obj, .ply, "
                                         ".gltf, .glb)", path, ext));
  RawMesh raw;
  if (own) {
    try {
      const std::string data = readInputFile(path, kMaxMeshFileBytes);
      raw = ext == ".ply" ? parsePly(data) : readObj(path, data, contents, referencedFolders);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(fmt::format("cannot read '{}': {}", path, e.what()));
    }
  } else {
    raw = readWithAssimp(path, ext, contents, referencedFolders);
  }
  validateRawMesh(path, raw);
  return raw;
}

}  // namespace

Vec3 applyTransform(const MeshTransform& t, const Vec3& p) { return TransformMatrices(t).applyPoint(p); }

Vec3 applyNormalTransform(const MeshTransform& t, const Vec3& n) {
  return TransformMatrices(t).applyNormal(n);
}

bool transformMirrors(const MeshTransform& t) {
  return (t.scale.x < 0) != ((t.scale.y < 0) != (t.scale.z < 0));
}

Mesh importMesh(const std::string& path, const MeshTransform& t, MeshFileContents* contents,
                const std::vector<std::string>& referencedFolders) {
  // Steps 1 and 2: read into one vertex list (file order) and one triangle list, and validate it.
  RawMesh raw = readRawMesh(path, contents, referencedFolders);
  if (raw.triangles.empty()) throw std::runtime_error(fmt::format("'{}' contains no triangles", path));
  const std::vector<Vec3>& rawPositions = raw.positions;
  const bool normalsUsable = !raw.normals.empty();

  // Step 3: join vertices with identical values (position, plus normal and texture coordinates when kept),
  // keeping the first occurrence's order; drop triangles the join collapsed.
  Mesh mesh;
  mesh.source = path;
  std::vector<Vec3> normals;
  const bool uvsUsable = !raw.uvs.empty();
  std::vector<uint32_t> remap(rawPositions.size());
  std::unordered_map<VertexKey, uint32_t, VertexKeyHash> joined;
  for (size_t v = 0; v < rawPositions.size(); ++v) {
    const Vec3& p = rawPositions[v];
    const Vec3 n = normalsUsable ? raw.normals[v] : Vec3{};
    const Vec2 uv = uvsUsable ? raw.uvs[v] : Vec2{};
    const VertexKey key{
        {p.x + 0.0f, p.y + 0.0f, p.z + 0.0f, n.x + 0.0f, n.y + 0.0f, n.z + 0.0f, uv.x + 0.0f, uv.y + 0.0f}};
    const auto [it, inserted] = joined.try_emplace(key, static_cast<uint32_t>(mesh.positions.size()));
    if (inserted) {
      mesh.positions.push_back(p);
      if (normalsUsable) normals.push_back(n);
      if (uvsUsable) mesh.uvs.push_back(uv);
    }
    remap[v] = it->second;
  }
  for (size_t r = 0; r < raw.triangles.size(); ++r) {
    const auto& rt = raw.triangles[r];
    const std::array<uint32_t, 3> tri{remap[rt[0]], remap[rt[1]], remap[rt[2]]};
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) continue;
    mesh.triangles.push_back(tri);
    if (contents) contents->triangleMaterial.push_back(raw.triangleMaterials.empty() ? 0 : raw.triangleMaterials[r]);
  }
  if (mesh.triangles.empty()) throw std::runtime_error(fmt::format("'{}' contains no triangles", path));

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
