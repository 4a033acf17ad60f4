// Files a mesh refers to resolve inside the mesh's own folder unless the scene's `referenced_folders` names more
// (issue 12): a glTF buffer and an MTL library one folder up, allowed only through that key, and the key's errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "io/input_file.h"
#include "scene/scene_json.h"

using namespace ct;
namespace fs = std::filesystem;

namespace {

/// root/meshes/tri.gltf uses the buffer root/buffers/tri.bin ("../buffers/tri.bin"); root/meshes/two.obj names
/// the MTL library root/materials/red.mtl; root/secret/tri.bin is a copy of the buffer that no scene allows.
class ReferencedFolders : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    m_root = fs::temp_directory_path() / ("conetrace_refs_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(m_root);
    for (const char* d : {"meshes", "buffers", "materials", "secret"}) fs::create_directories(m_root / d);
    writeBuffer(m_root / "buffers" / "tri.bin");
    writeBuffer(m_root / "secret" / "tri.bin");
    writeGltf("tri.gltf", "../buffers/tri.bin");
    std::ofstream(m_root / "materials" / "red.mtl") << "newmtl red\nKd 0.8 0.1 0.1\nKs 0 0 0\n";
    std::ofstream(m_root / "meshes" / "tri.obj") << "mtllib ../materials/red.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                                    "usemtl red\nf 1 2 3\n";
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(m_root, ec);
  }

  /// One triangle (0,0,0), (1,0,0), (0,1,0): 36 bytes of positions, then indices 0, 1, 2 as uint16 and 2 of padding.
  static void writeBuffer(const fs::path& file) {
    const float positions[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const uint16_t indices[4] = {0, 1, 2, 0};
    std::ofstream out(file, std::ios::binary);
    out.write(reinterpret_cast<const char*>(positions), sizeof positions);
    out.write(reinterpret_cast<const char*>(indices), sizeof indices);
  }
  void writeGltf(const std::string& name, const std::string& bufferUri) const {
    std::ofstream(m_root / "meshes" / name)
        << R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
  "buffers": [{"byteLength": 44, "uri": ")" << bufferUri << R"("}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}]})";
  }

  /// A scene in m_root with the given top-level keys (`extra`, each followed by a comma) and one mesh object.
  std::string scene(const std::string& extra, const std::string& object) const {
    return R"({"camera": {"eye": [0, 0, 4], "look_at": [0, 0, 0], "fov": 30}, "image": {"width": 8, "height": 8},
      "materials": {"grey": {"diffuse": [0.5, 0.5, 0.5]}}, )" + extra + R"( "objects": [)" + object + "]}";
  }
  Scene load(const std::string& extra, const std::string& object) const {
    return parseSceneText(scene(extra, object), "s.json", m_root.string());
  }
  std::string errorOf(const std::string& extra, const std::string& object) const {
    try {
      load(extra, object);
    } catch (const SceneError& e) {
      return e.what();
    }
    return "(no error)";
  }

  fs::path m_root;
};

const std::string kGltfObject = R"({"type": "mesh", "file": "meshes/tri.gltf", "material": "grey"})";
const std::string kObjObject = R"({"type": "mesh", "file": "meshes/tri.obj"})";

}  // namespace

TEST_F(ReferencedFolders, GltfBufferOutsideTheMeshFolderNeedsTheSceneOptIn) {
  const std::string refused = errorOf("", kGltfObject);
  EXPECT_NE(refused.find("s.json: objects[0].file: "), std::string::npos) << refused;
  EXPECT_NE(refused.find("outside the mesh's folder"), std::string::npos) << refused;
  EXPECT_NE(refused.find("buffers/tri.bin"), std::string::npos) << refused;

  const Scene s = load(R"("referenced_folders": ["buffers"],)", kGltfObject);
  ASSERT_EQ(s.meshes.size(), 1u);
  EXPECT_EQ(s.meshes[0].triangles.size(), 1u);
  EXPECT_EQ(s.meshes[0].positions[1], (Vec3{1, 0, 0}));

  // Another folder allowed is not enough, and neither is `..` out of an allowed folder.
  const std::string other = errorOf(R"("referenced_folders": ["materials"],)", kGltfObject);
  EXPECT_NE(other.find("outside the mesh's folder"), std::string::npos) << other;
  EXPECT_NE(other.find("and the scene's referenced_folders"), std::string::npos) << other;
  writeGltf("tri.gltf", "../buffers/../secret/tri.bin");
  EXPECT_NE(errorOf(R"("referenced_folders": ["buffers"],)", kGltfObject).find("outside the mesh's folder"),
            std::string::npos);
}

// A symbolic link inside an allowed folder counts where it points.
TEST_F(ReferencedFolders, SymlinkOutOfAnAllowedFolderIsRefused) {
  fs::create_symlink(m_root / "secret" / "tri.bin", m_root / "buffers" / "link.bin");
  writeGltf("tri.gltf", "../buffers/link.bin");
  const std::string msg = errorOf(R"("referenced_folders": ["buffers"],)", kGltfObject);
  EXPECT_NE(msg.find("outside the mesh's folder"), std::string::npos) << msg;
  EXPECT_EQ(errorOf(R"("referenced_folders": ["buffers", "secret"],)", kGltfObject), "(no error)");
}

TEST_F(ReferencedFolders, MtlLibraryOutsideTheMeshFolderNeedsTheSceneOptIn) {
  const std::string refused = errorOf("", kObjObject);
  EXPECT_NE(refused.find("outside the mesh's folder"), std::string::npos) << refused;
  EXPECT_NE(refused.find("red.mtl"), std::string::npos) << refused;

  const Scene s = load(R"("referenced_folders": ["materials"],)", kObjObject);
  ASSERT_EQ(s.meshes.size(), 1u);
  const Material& m = s.materials[s.meshes[0].material];
  EXPECT_EQ(m.name, "meshes/tri.obj:red");
  EXPECT_FLOAT_EQ(m.diffuse.r, 0.8f);
}

TEST_F(ReferencedFolders, ImportedGltfUsesTheOptInToo) {
  const std::string object = R"("import": "meshes/tri.gltf",)";
  EXPECT_NE(errorOf(object, "").find("outside the mesh's folder"), std::string::npos);
  EXPECT_EQ(errorOf(std::string(R"("referenced_folders": ["buffers"],)") + object, ""), "(no error)");
}

TEST_F(ReferencedFolders, BadValuesAreLocated) {
  const std::string root = m_root.string();
  EXPECT_EQ(errorOf(R"("referenced_folders": "buffers",)", kGltfObject),
            "s.json: referenced_folders: expected an array, got string");
  EXPECT_EQ(errorOf(R"("referenced_folders": ["buffers", 3],)", kGltfObject),
            "s.json: referenced_folders[1]: expected a string, got number");
  EXPECT_EQ(errorOf(R"("referenced_folders": [""],)", kGltfObject), "s.json: referenced_folders[0]: must not be empty");
  EXPECT_EQ(errorOf(R"("referenced_folders": ["buffers", "nope"],)", kGltfObject),
            "s.json: referenced_folders[1]: '" + root + "/nope' is not a folder");
  EXPECT_EQ(errorOf(R"("referenced_folders": ["buffers/tri.bin"],)", kGltfObject),
            "s.json: referenced_folders[0]: '" + root + "/buffers/tri.bin' is not a folder");
}

// The one call for every reader of referenced files (glTF buffers and images, MTL libraries, textures).
TEST_F(ReferencedFolders, CheckReferencedFileSaysWhy) {
  const std::string mesh = (m_root / "meshes" / "tri.gltf").string();
  const std::string buffers = (m_root / "buffers").string();
  const std::string buffer = (m_root / "meshes" / ".." / "buffers" / "tri.bin").string();
  EXPECT_EQ(checkReferencedFile(buffer, mesh, {}).problem,
            "it refers to '" + buffer + "', outside the mesh's folder '" + (m_root / "meshes").string() + "'");
  EXPECT_EQ(checkReferencedFile(buffer, mesh, {buffers}).problem, "");
  const std::string missing = (m_root / "buffers" / "none.bin").string();
  const ReferencedFileCheck absent = checkReferencedFile(missing, mesh, {buffers});
  EXPECT_TRUE(absent.missing);
  EXPECT_EQ(absent.problem, "it refers to '" + missing + "', which does not exist");
  const ReferencedFileCheck folder = checkReferencedFile(buffers, mesh, {buffers});
  EXPECT_FALSE(folder.missing);
  EXPECT_EQ(folder.problem, "'" + buffers + "' is a directory");
  EXPECT_FALSE(checkReferencedFile(missing, mesh, {}).missing);  // outside first: refused, not merely missing
}
