#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>

#include "scene/mesh_import.h"
#include "scene/obj_reader.h"
#include "scene/ply_reader.h"

using namespace ct;

namespace {

const std::string kData = CONETRACE_TEST_DATA;

void expectNear(const Vec3& a, const Vec3& b, float tol = 1e-5f) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

std::string importError(const std::string& path) {
  try {
    importMesh(path, {});
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

/// Every undirected edge is used by exactly two triangles (closed, shared-vertex mesh).
bool isClosed(const Mesh& m) {
  std::multiset<std::pair<uint32_t, uint32_t>> edges;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) edges.insert(std::minmax(t[k], t[(k + 1) % 3]));
  for (const auto& e : edges)
    if (edges.count(e) != 2) return false;
  return !edges.empty();
}

}  // namespace

TEST(MeshTransform, ScaleThenRotateXThenYThenZThenTranslate) {
  // Rx(90) maps y->z, z->-y; Ry(90) maps z->x, x->-z. Closed-form images of the unit axes under
  // S = diag(2,1,1), R = Ry(90) Rx(90), T = (0,0,5): a wrong order of any two steps changes at least one.
  const MeshTransform t{{2, 1, 1}, {90, 90, 0}, {0, 0, 5}};
  expectNear(applyTransform(t, {1, 0, 0}), {0, 0, 3});   // rotate-before-scale would give (0,0,4)
  expectNear(applyTransform(t, {0, 1, 0}), {1, 0, 5});   // y-before-x would give (0,0,6)
  expectNear(applyTransform(t, {0, 0, 1}), {0, -1, 5});  // y-before-x would give (1,0,5)
  // z is applied last: Rz(90) Rx(90) maps y -> z (x leaves z alone, z leaves z alone).
  expectNear(applyTransform({{1, 1, 1}, {90, 0, 90}, {0, 0, 0}}, {0, 1, 0}), {0, 0, 1});
  expectNear(applyTransform({{1, 1, 1}, {90, 0, 90}, {0, 0, 0}}, {1, 0, 0}), {0, 1, 0});
}

TEST(MeshTransform, NormalsUseInverseTransposeAndStayPerpendicular) {
  const MeshTransform t{{3, 0.5f, 2}, {30, -45, 60}, {7, 8, 9}};
  // A tangent plane: n is perpendicular to both tangents; after the transform the transformed normal must
  // stay perpendicular to the transformed tangents (M t . M^-T n = t . n = 0).
  const Vec3 n = normalize(Vec3{1, 2, 3});
  const Vec3 t1 = normalize(cross(n, {0, 0, 1})), t2 = cross(n, t1);
  const Vec3 o = applyTransform(t, {0, 0, 0});
  const Vec3 nt = applyNormalTransform(t, n);
  EXPECT_NEAR(length(nt), 1, 1e-6);
  EXPECT_NEAR(dot(nt, normalize(applyTransform(t, t1) - o)), 0, 1e-5);
  EXPECT_NEAR(dot(nt, normalize(applyTransform(t, t2) - o)), 0, 1e-5);
  // Pure non-uniform scale: (1,1,0) under diag(2,1,1) -> (1/2, 1, 0) normalised, not (2, 1, 0).
  expectNear(applyNormalTransform({{2, 1, 1}, {}, {}}, {1, 1, 0}), normalize(Vec3{0.5f, 1, 0}));
  EXPECT_TRUE(transformMirrors({{-1, 1, 1}, {}, {}}));
  EXPECT_FALSE(transformMirrors({{-1, -1, 1}, {}, {}}));
}

TEST(MeshImport, ObjWithoutNormalsMergesObjectsAndJoinsVertices) {
  const Mesh m = importMesh(kData + "/tetra.obj", {});
  EXPECT_EQ(m.positions.size(), 4u);  // two objects, 12 face corners, 4 distinct positions
  EXPECT_EQ(m.triangles.size(), 4u);
  EXPECT_TRUE(m.normals.empty());
  EXPECT_TRUE(isClosed(m));
  EXPECT_EQ(m.source, kData + "/tetra.obj");
  std::set<std::array<float, 3>> expected{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, got;
  for (const Vec3& p : m.positions) got.insert({p.x, p.y, p.z});
  EXPECT_EQ(got, expected);
}

TEST(MeshImport, PlyWithNormalsKeepsUnitNormals) {
  const Mesh m = importMesh(kData + "/square_normals.ply", {});
  ASSERT_EQ(m.positions.size(), 4u);
  ASSERT_EQ(m.normals.size(), 4u);
  EXPECT_EQ(m.triangles.size(), 2u);
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(length(m.normals[i]), 1, 1e-6);
    // File normals by position: (0,0,2), (1,0,1), (0,1,1), (-1,-1,1), normalised.
    const Vec3 p = m.positions[i];
    const Vec3 expected = p == Vec3{0, 0, 0} ? Vec3{0, 0, 1}
                          : p == Vec3{1, 0, 0} ? normalize(Vec3{1, 0, 1})
                          : p == Vec3{1, 1, 0} ? normalize(Vec3{0, 1, 1})
                                               : normalize(Vec3{-1, -1, 1});
    expectNear(m.normals[i], expected);
  }
}

TEST(MeshImport, TransformAppliedToPositionsAndNormals) {
  const MeshTransform t{{2, 1, 1}, {0, 0, 90}, {10, 0, 0}};  // x scaled, then rotated about z by 90
  const Mesh m = importMesh(kData + "/square_normals.ply", t);
  ASSERT_EQ(m.normals.size(), 4u);
  for (size_t i = 0; i < 4; ++i) {
    // (1,0,0) -> (2,0,0) -> (0,2,0) -> (10,2,0); the file normal (1,0,1) -> (1/2,0,1) -> (0,1/2,1).
    if (m.positions[i] == Vec3{10, 2, 0}) expectNear(m.normals[i], normalize(Vec3{0, 0.5f, 1}));
  }
  bool found = false;
  for (const Vec3& p : m.positions) found = found || length(p - Vec3{10, 2, 0}) < 1e-6f;
  EXPECT_TRUE(found);
}

TEST(MeshImport, HardEdgesKeepSplitVerticesWithExactSharedPositions) {
  const Mesh m = importMesh(kData + "/cube_flat.obj", {});
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_EQ(m.positions.size(), 24u);  // 8 corners x 3 face normals each
  ASSERT_EQ(m.normals.size(), 24u);
  std::set<std::array<float, 3>> corners;
  for (const Vec3& p : m.positions) corners.insert({p.x, p.y, p.z});
  EXPECT_EQ(corners.size(), 8u);  // bit-identical positions across the split
}

TEST(MeshImport, MirroringTransformFlipsWinding) {
  const Mesh plain = importMesh(kData + "/tetra.obj", {});
  const MeshTransform mirror{{-1, 1, 1}, {}, {}};
  const Mesh mirrored = importMesh(kData + "/tetra.obj", mirror);
  ASSERT_EQ(plain.triangles.size(), mirrored.triangles.size());
  for (size_t i = 0; i < plain.triangles.size(); ++i) {
    auto faceNormal = [](const Mesh& m, size_t f) {
      const auto& t = m.triangles[f];
      return normalize(cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]]));
    };
    // The mirrored face normal is the mirror image of the original (outward stays outward).
    expectNear(faceNormal(mirrored, i), applyNormalTransform(mirror, faceNormal(plain, i)));
  }
}

TEST(MeshImport, MissingFileError) {
  const std::string msg = importError(kData + "/does_not_exist.ply");
  EXPECT_EQ(msg, "cannot read '" + kData + "/does_not_exist.ply': no such file");
}

TEST(MeshImport, UnreadableFileError) {
  const std::string msg = importError(kData + "/garbage.ply");
  EXPECT_EQ(msg.rfind("cannot read '" + kData + "/garbage.ply': ", 0), 0u) << msg;
}

// Regression: a 187-byte PLY whose header claims 4e9 vertices made assimp allocate 48 GB (an abort under ASan,
// std::bad_alloc or the OOM killer otherwise). The header is checked against the file size first.
TEST(MeshImport, PlyHeaderCountsBeyondTheFileSizeAreRejected) {
  for (const char* name : {"huge_count_binary.ply", "huge_count_ascii.ply"}) {
    const std::string path = kData + "/" + name;
    const std::string msg = importError(path);
    EXPECT_EQ(msg.rfind("cannot read '" + path + "': the header declares 4000000000 'vertex' elements but the file "
                        "holds only " + std::to_string(std::filesystem::file_size(path)) + " bytes", 0),
              0u)
        << msg;
  }
}

TEST(MeshImport, NoTrianglesError) {
  const std::string msg = importError(kData + "/no_faces.ply");
  EXPECT_NE(msg.find("no_faces.ply"), std::string::npos) << msg;
  EXPECT_NE(msg.find("triangles"), std::string::npos) << msg;  // "'...' contains no triangles"
}

TEST(MeshImport, NonFiniteVertexError) {
  const std::string msg = importError(kData + "/nan_vertex.ply");
  EXPECT_NE(msg.find("vertex 1 is not finite"), std::string::npos) << msg;
}

TEST(MeshImport, OverflowingTransformError) {
  try {
    importMesh(kData + "/tetra.obj", {{3e38f, 3e38f, 3e38f}, {}, {3e38f, 0, 0}});
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not finite after the transform"), std::string::npos) << e.what();
  }
}

TEST(BunnyMeshes, LoadWithExpectedCountsAndAreClosed) {
  const std::string dir = std::string(CONETRACE_SOURCE_DIR) + "/scenes/meshes/";
  struct Expect { const char* file; size_t vertices, triangles; };
  for (const Expect& e : {Expect{"bunny-full.ply", 1839, 3674}, Expect{"bunny-200.ply", 102, 200},
                          Expect{"bunny-dense.ply", 29394, 58784}}) {
    SCOPED_TRACE(e.file);
    const Mesh m = importMesh(dir + e.file, {});
    EXPECT_EQ(m.triangles.size(), e.triangles);
    EXPECT_EQ(m.positions.size(), e.vertices);  // shared vertices survive the round trip
    EXPECT_TRUE(m.normals.empty());
    EXPECT_TRUE(isClosed(m));  // every edge shared by exactly two triangles
    Bounds3 b;
    for (const Vec3& p : m.positions) b.extend(p);
    // The npm bunny's extent: x in [-4.96, 4.95], y in [0, 9.65], z in [-3.73, 3.81].
    EXPECT_NEAR(b.hi.y - b.lo.y, 9.658, 0.1);  // 1%: the simplified one loses a little height
  }
}

TEST(MeshImport, GltfNodeTransformIsBakedBeforeTheObjectTransform) {
  // triangle_node.gltf: triangle (0,0,0),(1,0,0),(0,1,0) under a node with scale 3, translation (0,0,-2).
  const Mesh m = importMesh(kData + "/triangle_node.gltf", {{1, 1, 1}, {}, {10, 0, 0}});
  ASSERT_EQ(m.triangles.size(), 1u);
  ASSERT_EQ(m.positions.size(), 3u);
  std::set<std::array<float, 3>> got;
  for (const Vec3& p : m.positions) got.insert({p.x, p.y, p.z});
  EXPECT_EQ(got, (std::set<std::array<float, 3>>{{10, 0, -2}, {13, 0, -2}, {10, 3, -2}}));
}

// PLY is read by our own reader (scene/ply_reader.h): assimp's crashed on a binary body cut short (SIGSEGV),
// aborted on faces naming vertices the header does not declare (ai_assert), and looped forever on a header
// without end_header. Each reproducer now gives a located message.
TEST(MeshImport, MalformedPlyFilesGiveMessages) {
  struct Case { const char* file; const char* message; };
  for (const Case& c : {Case{"ply_truncated_binary.ply", "byte 206: a list of 3 values does not fit in the rest of the file"},
                        Case{"ply_index_out_of_range.ply", "face 0 has vertex index 5 out of range (2 vertices)"},
                        Case{"ply_no_end_header.ply", "line 7: unknown header keyword '0'"},
                        Case{"ply_huge_list.ply", "byte 205: a list of 4294967295 values does not fit in the rest of "
                                                  "the file"}}) {
    const std::string path = kData + "/" + c.file;
    EXPECT_EQ(importError(path), "cannot read '" + path + "': " + c.message);
  }
  const std::string noEnd = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x";  // no newline at all
  EXPECT_THROW(parsePly(noEnd), std::runtime_error);
}

TEST(MeshImport, BinaryPlyReadsLikeAscii) {
  const Mesh m = importMesh(kData + "/ply_binary_ok.ply", {});
  ASSERT_EQ(m.triangles.size(), 1u);
  ASSERT_EQ(m.positions.size(), 3u);
  expectNear(m.positions[1], {1, 0, 0});
  expectNear(m.positions[2], {0, 1, 0});
}

// A glTF buffer URI "../../../../etc/passwd" was opened and its bytes became vertices (exit 0). Files a mesh
// refers to must lie inside the mesh's folder. OBJ files are read by our own reader, which opens no other file.
TEST(MeshImport, ReferencedFilesOutsideTheMeshFolderAreRefused) {
  const std::string msg = importError(kData + "/gltf_buffer_outside.gltf");
  EXPECT_NE(msg.find("outside the mesh's folder"), std::string::npos) << msg;
  EXPECT_NE(msg.find("etc/passwd"), std::string::npos) << msg;
  EXPECT_EQ(importMesh(kData + "/obj_mtl_outside.obj", {}).triangles.size(), 1u);  // mtllib ignored
}

// assimp's OBJ importer leaked its mesh on a face naming a vertex that does not exist (found by
// mesh_import_fuzz in its first minute); OBJ is now read by scene/obj_reader.
TEST(MeshImport, ObjErrorsAreLocated) {
  const std::string path = kData + "/obj_index_out_of_range.obj";
  EXPECT_EQ(importError(path), "cannot read '" + path + "': line 6: vertex index 9 out of range (4 defined before this line)");
  EXPECT_THROW(parseObj("v 1 2\n"), std::runtime_error);
  EXPECT_THROW(parseObj("v 0 0 0\nf 1 1 0\n"), std::runtime_error);
  const RawMesh negative = parseObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf -4 -3 -2 -1\n");  // a quad, relative
  EXPECT_EQ(negative.triangles.size(), 2u);
  EXPECT_EQ(negative.positions[5], (Vec3{0, 0, 1}));
}

// A FIFO as the mesh blocked forever; /dev/zero grew memory without bound.
TEST(MeshImport, MeshFileMustBeARegularFile) {
  EXPECT_EQ(importError("/dev/zero"), "cannot read '/dev/zero': is not a regular file (a FIFO, device or socket)");
  const std::string fifo =
      (std::filesystem::temp_directory_path() / ("conetrace_mesh_fifo_" + std::to_string(::getpid()) + ".ply")).string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string msg = importError(fifo);
  std::filesystem::remove(fifo);
  EXPECT_EQ(msg, "cannot read '" + fifo + "': is not a regular file (a FIFO, device or socket)");
}

TEST(MeshImport, UnsupportedFormatsAreRefused) {
  EXPECT_EQ(importError(kData + "/tetra.obj").substr(0, 10), "(no error)");
  const std::string copy = (std::filesystem::temp_directory_path() / "conetrace_tetra.fbx").string();
  std::filesystem::copy_file(kData + "/tetra.obj", copy, std::filesystem::copy_options::overwrite_existing);
  const std::string msg = importError(copy);
  std::filesystem::remove(copy);
  EXPECT_EQ(msg, "cannot read '" + copy + "': unsupported mesh format '.fbx' (supported: .obj, .ply, .gltf, .glb)");
}
