// What the glTF importer reads from the file's JSON itself: the texture coordinate set and KHR_texture_transform of
// a base colour texture (against the extension's own matrix), and one warning phrase per ignored feature.
#include "scene/gltf_json.h"

#include <cmath>

#include "cli_support.h"
#include "io/image_io.h"
#include "scene/gltf_scene.h"
#include "scene/scene_json.h"

using namespace ct;
using namespace ct::test;
using Json = nlohmann::json;

namespace {

/// KHR_texture_transform's definition: uv' = T * R * S * (u, v, 1) with the 3x3 matrices of the extension's spec.
Vec2 specTransform(Vec2 uv, Vec2 offset, double rotation, Vec2 scale) {
  const double c = std::cos(rotation), s = std::sin(rotation);
  const double T[3][3] = {{1, 0, offset.x}, {0, 1, offset.y}, {0, 0, 1}};
  const double R[3][3] = {{c, s, 0}, {-s, c, 0}, {0, 0, 1}};
  const double S[3][3] = {{scale.x, 0, 0}, {0, scale.y, 0}, {0, 0, 1}};
  auto mul = [](const double a[3][3], const double v[3], double out[3]) {
    for (int i = 0; i < 3; ++i) out[i] = a[i][0] * v[0] + a[i][1] * v[1] + a[i][2] * v[2];
  };
  double v0[3] = {uv.x, uv.y, 1}, v1[3], v2[3], v3[3];
  mul(S, v0, v1);
  mul(R, v1, v2);
  mul(T, v2, v3);
  return {float(v3[0]), float(v3[1])};
}

TEST(GltfUvMapping, MatchesTheExtensionsMatrixProduct) {
  const GltfUvMapping m{0, {0.5f, -0.25f}, 0.7f, {2.0f, 3.0f}};
  for (const Vec2 uv : {Vec2{0, 0}, Vec2{1, 0}, Vec2{0, 1}, Vec2{0.3f, 0.8f}, Vec2{-1.5f, 2.5f}}) {
    const Vec2 got = m.apply(uv), want = specTransform(uv, m.offset, m.rotation, m.scale);
    EXPECT_NEAR(got.x, want.x, 1e-6) << uv.x << " " << uv.y;
    EXPECT_NEAR(got.y, want.y, 1e-6) << uv.x << " " << uv.y;
  }
  const Vec2 id = GltfUvMapping{}.apply({0.25f, 0.75f});
  EXPECT_EQ(id.x, 0.25f);
  EXPECT_EQ(id.y, 0.75f);
}

/// Two quads, each in its own mesh and material: quad 0 (x in [0, 1]) has TEXCOORD_0 = 0 everywhere and
/// TEXCOORD_1 = (x, z); quad 1 (x in [2, 3]) has TEXCOORD_0 = (x - 2, z). Both quads lie at y = 0, z in [0, 1].
struct TwoQuads {
  std::string bytes;
  Json views = Json::array(), accessors = Json::array();
  int add(const std::vector<float>& v, const char* type, int components) {
    const size_t offset = bytes.size();
    bytes.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float));
    views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes.size() - offset}});
    accessors.push_back(
        {{"bufferView", views.size() - 1}, {"count", v.size() / components}, {"componentType", 5126}, {"type", type}});
    return int(accessors.size() - 1);
  }
  int addIndices() {
    const size_t offset = bytes.size();
    const uint16_t idx[6] = {0, 1, 2, 0, 2, 3};
    bytes.append(reinterpret_cast<const char*>(idx), sizeof idx);
    views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", sizeof idx}});
    accessors.push_back({{"bufferView", views.size() - 1}, {"count", 6}, {"componentType", 5123}, {"type", "SCALAR"}});
    return int(accessors.size() - 1);
  }
};

/// The file: material "second-set" reads TEXCOORD_1, material "moved" TEXCOORD_0 through `transform`.
Json twoQuadGltf(const fs::path& dir, const Json& transform) {
  TwoQuads b;
  const int p0 = b.add({0, 0, 0, 1, 0, 0, 1, 0, 1, 0, 0, 1}, "VEC3", 3);
  const int zero = b.add({0, 0, 0, 0, 0, 0, 0, 0}, "VEC2", 2);
  const int set1 = b.add({0, 0, 1, 0, 1, 1, 0, 1}, "VEC2", 2);
  const int p1 = b.add({2, 0, 0, 3, 0, 0, 3, 0, 1, 2, 0, 1}, "VEC3", 3);
  const int uv1 = b.add({0, 0, 1, 0, 1, 1, 0, 1}, "VEC2", 2);
  const int idx = b.addIndices();
  b.accessors[p0]["min"] = {0, 0, 0};  // positions need their bounds
  b.accessors[p0]["max"] = {1, 0, 1};
  b.accessors[p1]["min"] = {2, 0, 0};
  b.accessors[p1]["max"] = {3, 0, 1};
  std::ofstream(dir / "q.bin", std::ios::binary) << b.bytes;
  Image texel(2, 2, Color(0.5f));
  writeImage((dir / "t.png").string(), texel);
  Json g = {
      {"asset", {{"version", "2.0"}}},
      {"extensionsUsed", {"KHR_texture_transform"}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0, 1}}}}},
      {"nodes", {{{"mesh", 0}}, {{"mesh", 1}}}},
      {"meshes",
       {{{"primitives", {{{"attributes", {{"POSITION", p0}, {"TEXCOORD_0", zero}, {"TEXCOORD_1", set1}}}, {"indices", idx}, {"material", 0}}}}},
        {{"primitives", {{{"attributes", {{"POSITION", p1}, {"TEXCOORD_0", uv1}}}, {"indices", idx}, {"material", 1}}}}}}},
      {"buffers", {{{"uri", "q.bin"}, {"byteLength", b.bytes.size()}}}},
      {"bufferViews", b.views},
      {"accessors", b.accessors},
      {"images", {{{"uri", "t.png"}}}},
      {"textures", {{{"source", 0}}}},
      {"materials",
       {{{"name", "second-set"}, {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}, {"texCoord", 1}}}, {"metallicFactor", 0}}}},
        {{"name", "moved"},
         {"pbrMetallicRoughness",
          {{"baseColorTexture", {{"index", 0}, {"extensions", {{"KHR_texture_transform", transform}}}}}, {"metallicFactor", 0}}}}}}};
  return g;
}

class GltfJson : public CliTest {};

TEST_F(GltfJson, BaseColourTexturesReadTheirSetThroughTheirTransform) {
  const Json transform = {{"offset", {0.25, -0.5}}, {"rotation", 0.4}, {"scale", {2, 0.5}}};
  std::ofstream(file("q.gltf")) << twoQuadGltf(m_dir, transform).dump();
  const Scene s = loadGltfScene(file("q.gltf"), {});
  ASSERT_EQ(s.meshes.size(), 2u);
  for (const Mesh& m : s.meshes) {
    ASSERT_EQ(m.uvs.size(), m.positions.size());
    const bool moved = s.materials[m.material].name == "q.gltf:moved";
    for (size_t v = 0; v < m.positions.size(); ++v) {
      const Vec3 p = m.positions[v];
      // TEXCOORD_n = (x, z) as stored; the importer's uvs are glTF's (top-left origin), as the file has them.
      const Vec2 stored{moved ? p.x - 2 : p.x, p.z};
      const Vec2 want = moved ? specTransform(stored, {0.25f, -0.5f}, 0.4, {2, 0.5f}) : stored;
      EXPECT_NEAR(m.uvs[v].x, want.x, 1e-6) << moved << " vertex " << v;
      EXPECT_NEAR(m.uvs[v].y, want.y, 1e-6) << moved << " vertex " << v;
    }
  }
  for (const std::string& w : s.warnings) EXPECT_EQ(w.find("KHR_texture_transform"), std::string::npos) << w;

  // The extension's own texCoord overrides the texture's: material "moved" now reads TEXCOORD_1, which quad 1 lacks,
  // so the file has no usable coordinates and its textures are named as ignored.
  Json g = twoQuadGltf(m_dir, {{"texCoord", 1}});
  std::ofstream(file("o.gltf")) << g.dump();
  const Scene o = loadGltfScene(file("o.gltf"), {});
  for (const Mesh& m : o.meshes) EXPECT_TRUE(m.uvs.empty());
  ASSERT_FALSE(o.warnings.empty());
  EXPECT_NE(o.warnings[0].find("base colour textures (a mesh lacks the texture coordinates they read)"),
            std::string::npos) << o.warnings[0];
}

TEST_F(GltfJson, MalformedTransformIsNamedByItsJsonPath) {
  std::ofstream(file("bad.gltf")) << twoQuadGltf(m_dir, {{"scale", {1, "x"}}}).dump();
  try {
    loadGltfScene(file("bad.gltf"), {});
    FAIL() << "no error";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "materials[1].pbrMetallicRoughness.baseColorTexture.extensions.KHR_texture_transform.scale[1]: must "
                  "be a finite number"),
              std::string::npos)
        << e.what();
  }
  std::ofstream(file("set.gltf")) << twoQuadGltf(m_dir, {{"texCoord", -1}}).dump();
  EXPECT_THROW(loadGltfScene(file("set.gltf"), {}), SceneError);
}

TEST_F(GltfJson, IgnoredFeaturesAreNamedWithTheirMaterialsAndMeshes) {
  Json g = twoQuadGltf(m_dir, Json::object());
  g["extensionsUsed"].push_back("KHR_materials_sheen");
  g["materials"][0]["normalTexture"] = {{"index", 0}};
  g["materials"][0]["occlusionTexture"] = {{"index", 0}};
  g["materials"][1]["emissiveTexture"] = {{"index", 0}};
  g["materials"][1]["pbrMetallicRoughness"]["metallicRoughnessTexture"] = {{"index", 0}};
  g["materials"][1]["alphaMode"] = "BLEND";
  g["samplers"] = {{{"wrapS", 33071}}};
  g["textures"][0]["sampler"] = 0;
  g["meshes"][1]["name"] = "tinted";
  g["meshes"][1]["primitives"][0]["attributes"]["COLOR_0"] = g["meshes"][1]["primitives"][0]["attributes"]["POSITION"];
  g["scenes"].push_back({{"name", "alternate"}, {"nodes", {1}}});
  std::ofstream(file("i.gltf")) << g.dump();
  const Scene s = loadGltfScene(file("i.gltf"), {});
  ASSERT_EQ(s.warnings.size(), 2u);  // the ignored features, and no lights
  const std::string& w = s.warnings[0];
  for (const char* phrase :
       {"extensions KHR_materials_sheen", "normal textures (materials 'second-set')",
        "occlusion textures (materials 'second-set')", "emissive textures (materials 'moved')",
        "metallic-roughness textures (materials 'moved')", "alpha mode BLEND (materials 'moved')",
        "texture wrap modes other than repeat (materials 'second-set', 'moved')", "vertex colours (meshes 'tinted')",
        "scenes other than the default one ('alternate')"})
    EXPECT_NE(w.find(phrase), std::string::npos) << phrase << "\n" << w;
  EXPECT_EQ(w.find("KHR_texture_transform"), std::string::npos) << w;
}

}  // namespace
