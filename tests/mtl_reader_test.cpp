// Our own MTL reader: the statements read, the defaults, each class of error located as file.mtl:LINE, and an
// OBJ's usemtl of a material its libraries do not define.
#include "scene/mtl_reader.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "scene/mesh_import.h"

using namespace ct;
namespace fs = std::filesystem;

namespace {

/// The message parseMtl throws for `text`, or "" when it parses.
std::string mtlError(const std::string& text) {
  try {
    (void)parseMtl(text, "m.mtl");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST(MtlReader, ReadsMaterialsAndDefaults) {
  const MtlLibrary lib = parseMtl(
      "# comment\r\nnewmtl shiny one\r\n  Kd 0.1 0.2 0.3\nKs 0.5\nNs 40\nKe 2 0 0.5\nd 1\nTr 0\nmap_Kd tex/a b.png  \n"
      "\nnewmtl plain\nillum 2\nKa 1 1 1\nillum 1\n",
      "m.mtl");
  ASSERT_EQ(lib.materials.size(), 2u);
  const MtlMaterial& a = lib.materials[0];
  EXPECT_EQ(a.name, "shiny one");
  EXPECT_EQ(a.kd, Color(0.1f, 0.2f, 0.3f));
  EXPECT_EQ(a.ks, Color(0.5f));  // one value stands for r = g = b
  EXPECT_EQ(a.ke, Color(2, 0, 0.5f));
  EXPECT_FLOAT_EQ(a.ns, 40);
  EXPECT_EQ(a.mapKd.value_or(""), "tex/a b.png");
  const MtlMaterial& b = lib.materials[1];
  EXPECT_EQ(b.name, "plain");
  EXPECT_EQ(b.kd, Color(0.6f));  // MTL's default diffuse, as assimp gave it
  EXPECT_EQ(b.ks, Color(0.0f));
  EXPECT_FLOAT_EQ(b.ns, 0);
  EXPECT_FALSE(b.mapKd.has_value());
  // d 1 and Tr 0 are opaque: only the statements not read are noted, once per kind.
  EXPECT_EQ(lib.ignored, (std::set<std::string>{"MTL statement 'Ka'", "MTL statement 'illum'"}));
}

TEST(MtlReader, TransparencyIsNotedOnce) {
  EXPECT_EQ(parseMtl("newmtl a\nd 0.5\nnewmtl b\nTr 0.25\n", "m.mtl").ignored,
            (std::set<std::string>{"transparency (MTL d/Tr)"}));
}

TEST(MtlReader, EachErrorIsLocated) {
  EXPECT_EQ(mtlError("newmtl a\nKd 0.5 x 0.5\n"), "m.mtl:2: Kd: expected a number, got 'x'");
  EXPECT_EQ(mtlError("newmtl a\n\nKd 1.5 0 0\n"), "m.mtl:3: Kd: 1.5 must lie in [0, 1]");
  EXPECT_EQ(mtlError("newmtl a\nKs 0 -0.1 0\n"), "m.mtl:2: Ks: -0.1 must lie in [0, 1]");
  EXPECT_EQ(mtlError("newmtl a\nKd nan\n"), "m.mtl:2: Kd: nan must lie in [0, 1]");
  EXPECT_EQ(mtlError("newmtl a\nNs -1\n"), "m.mtl:2: Ns: -1 must be finite and >= 0");
  EXPECT_EQ(mtlError("newmtl a\nNs inf\n"), "m.mtl:2: Ns: inf must be finite and >= 0");
  EXPECT_EQ(mtlError("newmtl a\nKe 1 1 -1\n"), "m.mtl:2: Ke: -1 must be finite and >= 0");
  EXPECT_EQ(mtlError("newmtl a\nd 2\n"), "m.mtl:2: d: 2 must lie in [0, 1]");
  EXPECT_EQ(mtlError("newmtl a\nKd 1 1\n"), "m.mtl:2: Kd: expected a number, got ''");
  EXPECT_EQ(mtlError("newmtl a\nNs 5 6\n"), "m.mtl:2: Ns: unexpected '6' at the end of the line");
  EXPECT_EQ(mtlError("Kd 1 1 1\n"), "m.mtl:1: 'Kd' before the first newmtl");
  EXPECT_EQ(mtlError("newmtl\n"), "m.mtl:1: newmtl: missing material name");
  EXPECT_EQ(mtlError("newmtl a\nnewmtl a\n"), "m.mtl:2: newmtl: material 'a' is defined twice");
  EXPECT_EQ(mtlError("newmtl a\nmap_Kd\n"), "m.mtl:2: map_Kd: missing file name");
  EXPECT_EQ(mtlError("newmtl a\nmap_Kd -s 2 2 1 t.png\n"), "m.mtl:2: map_Kd: options ('-s 2 2 1 t.png') are not supported");
}

namespace {

class ObjMaterialImport : public ::testing::Test {
 protected:
  void SetUp() override {
    m_dir = fs::temp_directory_path() / ("conetrace_mtlimport_" + std::to_string(::getpid()));
    fs::create_directories(m_dir / "mesh");
  }
  void TearDown() override { fs::remove_all(m_dir); }
  /// Writes mesh/m.obj (a triangle using `material`, after `mtllib m.mtl`) and mesh/m.mtl = `mtl`.
  std::string write(const std::string& material, const std::string& mtl) const {
    std::ofstream(m_dir / "mesh" / "m.mtl") << mtl;
    std::ofstream(m_dir / "mesh" / "m.obj") << "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl " << material
                                            << "\nf 1 2 3\n";
    return (m_dir / "mesh" / "m.obj").string();
  }
  /// The message importMesh throws for `path` with its materials wanted, or "" when it loads.
  static std::string importError(const std::string& path, MeshFileContents& contents) {
    try {
      (void)importMesh(path, {}, &contents);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return {};
  }
  fs::path m_dir;
};

}  // namespace

TEST_F(ObjMaterialImport, UsemtlMaterialsAreMappedByName) {
  const std::string obj = write("b", "newmtl a\nKd 1 0 0\nnewmtl b\nKd 0 0.5 0\nKs 0.25\nNs 0\nKe 0 0 3\nillum 2\n");
  MeshFileContents contents;
  contents.materialPrefix = "m.obj:";
  EXPECT_EQ(importError(obj, contents), "");
  ASSERT_EQ(contents.materials.size(), 1u);  // only the material a usemtl names
  const Material& b = contents.materials[0];
  EXPECT_EQ(b.name, "m.obj:b");
  EXPECT_EQ(b.diffuse, Color(0, 0.5f, 0));
  EXPECT_EQ(b.specular, Color(0.25f));
  EXPECT_FLOAT_EQ(b.exponent.value_or(0), 1);  // max(Ns, 1)
  EXPECT_EQ(b.emission, Color(0, 0, 3));
  EXPECT_EQ(contents.triangleMaterial, (std::vector<uint32_t>{0}));
  EXPECT_EQ(contents.ignored, (std::set<std::string>{"MTL statement 'illum'"}));
}

TEST_F(ObjMaterialImport, UnknownUsemtlIsLocatedInTheObj) {
  const std::string obj = write("missing", "newmtl a\nKd 1 0 0\n");
  MeshFileContents contents;
  EXPECT_EQ(importError(obj, contents),
            "cannot read '" + obj + "': " + obj + ":5: usemtl 'missing': no such material in 'm.mtl'");
}

TEST_F(ObjMaterialImport, MtlErrorsNameTheMtlFileAndLine) {
  const std::string obj = write("a", "newmtl a\nKd 1 0 0\nNs -3\n");
  MeshFileContents contents;
  const std::string mtl = (m_dir / "mesh" / "m.mtl").string();
  EXPECT_EQ(importError(obj, contents), "cannot read '" + obj + "': " + mtl + ":3: Ns: -3 must be finite and >= 0");
}

TEST_F(ObjMaterialImport, MtlLibraryStaysInTheMeshFolder) {
  std::ofstream(m_dir / "outside.mtl") << "newmtl a\n";
  std::ofstream(m_dir / "mesh" / "m.obj") << "mtllib ../outside.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n";
  MeshFileContents contents;
  const std::string e = importError((m_dir / "mesh" / "m.obj").string(), contents);
  EXPECT_NE(e.find("mtllib '../outside.mtl': it refers to"), std::string::npos) << e;
  EXPECT_NE(e.find("outside the mesh's folder"), std::string::npos) << e;
  fs::remove(m_dir / "outside.mtl");
  std::ofstream(m_dir / "mesh" / "m.obj") << "mtllib gone.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  EXPECT_NE(importError((m_dir / "mesh" / "m.obj").string(), contents).find("mtllib 'gone.mtl'"), std::string::npos);
}

TEST_F(ObjMaterialImport, FacesBeforeUsemtlGetTheDefaultMaterial) {
  std::ofstream(m_dir / "mesh" / "m.mtl") << "newmtl a\nKd 1 0 0\n";
  std::ofstream(m_dir / "mesh" / "m.obj") << "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\n"
                                          << "usemtl a\nf 2 4 3\n";
  MeshFileContents contents;
  EXPECT_EQ(importError((m_dir / "mesh" / "m.obj").string(), contents), "");
  ASSERT_EQ(contents.triangleMaterial.size(), 2u);
  EXPECT_GE(contents.triangleMaterial[0], contents.materials.size());  // the file default (kd 0.6)
  EXPECT_EQ(contents.triangleMaterial[1], 0u);
}

// Regression: an OBJ's lines, points, smoothing groups, free-form geometry and partly given normals were dropped
// without a word. Each is one phrase of the file's warning; object and group names lose nothing and are not named.
TEST_F(ObjMaterialImport, DroppedObjContentIsNamed) {
  write("a", "newmtl a\nKd 1 0 0\nmap_Ks s.png\nmap_Bump b.png\n");
  std::ofstream(m_dir / "mesh" / "m.obj")
      << "mtllib m.mtl\no thing\ng part\ns 1\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 0 0 1\nusemtl a\n"
         "f 1//1 2//1 3//1\nf 2 4 3\nl 1 2\np 3\ncstype bspline\nfoo 1\n";
  MeshFileContents contents;
  EXPECT_EQ(importError((m_dir / "mesh" / "m.obj").string(), contents), "");
  EXPECT_EQ(contents.ignored, (std::set<std::string>{"lines (OBJ l)", "points (OBJ p)",
                                                     "smoothing groups (OBJ s; see smooth_normals)",
                                                     "free-form curves and surfaces",
                                                     "normals (only some face corners name one)", "OBJ statement 'foo'",
                                                     "MTL statement 'map_Ks'", "MTL statement 'map_Bump'"}));
  std::ofstream(m_dir / "mesh" / "m.obj") << "mtllib m.mtl\ns off\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n";
  MeshFileContents quiet;
  EXPECT_EQ(importError((m_dir / "mesh" / "m.obj").string(), quiet), "");
  EXPECT_EQ(quiet.ignored, (std::set<std::string>{"MTL statement 'map_Ks'", "MTL statement 'map_Bump'"}));
}
