#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "scene/scene_json.h"

using namespace ct;
using Json = nlohmann::ordered_json;

namespace {

const std::string kData = CONETRACE_TEST_DATA;

/// A valid scene using every object and light type; tests break one thing at a time.
Json baseScene() {
  return Json::parse(R"({
    "camera": {"eye": [0, 1, 5], "look_at": [0, 1, 0], "fov": 40},
    "image": {"width": 64, "height": 48},
    "materials": {"red": {"diffuse": [0.8, 0.1, 0.1]},
                  "mirror": {"specular": [0.9, 0.9, 0.9]},
                  "glossy": {"diffuse": [0.1, 0.1, 0.1], "specular": [0.5, 0.5, 0.5], "exponent": 50}},
    "lights": [{"type": "point", "position": [0, 5, 0], "intensity": [10, 10, 10]},
               {"type": "sphere", "center": [2, 4, 0], "radius": 0.5, "radiance": [5, 5, 5]}],
    "objects": [
      {"type": "sphere", "center": [0, 1, 0], "radius": 1, "material": "red"},
      {"type": "plane", "point": [0, 0, 0], "normal": [0, 2, 0], "material": "glossy"},
      {"type": "quad", "origin": [-1, 0, -1], "edge1": [2, 0, 0], "edge2": [0, 0, 2], "material": "mirror"},
      {"type": "triangles", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]],
       "indices": [[0, 1, 2], [1, 3, 2]], "material": "red"},
      {"type": "mesh", "file": "tetra.obj", "material": "red",
       "transform": {"scale": 2, "rotate": [0, 0, 0], "translate": [0, 0, 0]}}
    ]
  })");
}

Scene parse(const Json& j) { return parseSceneText(j.dump(2), "t.json", kData); }

std::string errorOfText(const std::string& text) {
  try {
    parseSceneText(text, "t.json", kData);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "(no error)";
}
std::string errorOf(const Json& j) { return errorOfText(j.dump(2)); }

/// The message is exactly "t.json: <path>: ..." and contains `fragment` after the prefix.
testing::AssertionResult hasError(const Json& j, const std::string& path, const std::string& fragment) {
  const std::string msg = errorOf(j);
  const std::string prefix = "t.json: " + path + ": ";
  if (msg.rfind(prefix, 0) != 0) return testing::AssertionFailure() << "wrong path; message: " << msg;
  if (msg.find(fragment, prefix.size()) == std::string::npos)
    return testing::AssertionFailure() << "missing '" << fragment << "'; message: " << msg;
  return testing::AssertionSuccess();
}

Json with(Json j, const std::string& pointer, Json value) {
  j[Json::json_pointer(pointer)] = std::move(value);
  return j;
}
Json without(Json j, const std::string& pointer) {
  const Json::json_pointer p(pointer);
  j[p.parent_pointer()].erase(p.back());
  return j;
}

bool near(const Vec3& a, const Vec3& b, float tol = 1e-5f) { return length(a - b) <= tol; }

}  // namespace

// ---- valid input --------------------------------------------------------------------------------------------

TEST(SceneJson, FullValidScene) {
  const Scene s = parse(baseScene());
  EXPECT_EQ(s.sourcePath, "t.json");
  EXPECT_EQ(s.camera.eye, (Vec3{0, 1, 5}));
  EXPECT_EQ(s.camera.fovDeg, 40);
  EXPECT_EQ(s.render.width, 64);
  EXPECT_EQ(s.render.height, 48);
  ASSERT_EQ(s.materials.size(), 3u);  // file order
  EXPECT_EQ(s.materials[0].name, "red");
  EXPECT_EQ(s.materials[1].name, "mirror");
  EXPECT_EQ(s.materials[2].name, "glossy");
  EXPECT_FALSE(s.materials[1].exponent.has_value());
  EXPECT_EQ(s.materials[1].type(), Material::Type::Mirror);
  EXPECT_EQ(s.materials[2].exponent.value_or(0), 50);
  ASSERT_EQ(s.lights.size(), 2u);
  EXPECT_EQ(s.lights[0].type, Light::Type::Point);
  EXPECT_EQ(s.lights[0].power, (Color{10, 10, 10}));
  EXPECT_EQ(s.lights[1].type, Light::Type::Sphere);
  EXPECT_EQ(s.lights[1].position, (Vec3{2, 4, 0}));
  EXPECT_EQ(s.lights[1].radius, 0.5f);
  EXPECT_EQ(s.lights[1].objectIndex, 1);
  ASSERT_EQ(s.spheres.size(), 1u);
  EXPECT_EQ(s.spheres[0].objectIndex, 0);
  EXPECT_EQ(s.spheres[0].material, 0u);
  ASSERT_EQ(s.planes.size(), 1u);
  EXPECT_EQ(s.planes[0].normal, (Vec3{0, 1, 0}));  // normalised
  EXPECT_EQ(s.planes[0].objectIndex, 1);
  EXPECT_EQ(s.planes[0].material, 2u);
  ASSERT_EQ(s.meshes.size(), 3u);
  EXPECT_EQ(s.meshes[0].objectIndex, 2);
  EXPECT_EQ(s.meshes[0].material, 1u);
  EXPECT_EQ(s.meshes[1].objectIndex, 3);
  EXPECT_EQ(s.meshes[2].objectIndex, 4);
  EXPECT_EQ(s.meshes[2].source, kData + "/tetra.obj");
  EXPECT_EQ(s.triangleCount(), 2u + 2u + 4u);
}

TEST(SceneJson, DefaultsApplied) {
  const Scene s = parse(Json::parse(R"({"camera": {"eye": [0, 0, 0], "look_at": [0, 0, -1], "fov": 30},
      "image": {"width": 10, "height": 20}, "materials": {"m": {}}, "objects": []})"));
  const RenderSettings d;
  EXPECT_EQ(s.render.width, 10);
  EXPECT_EQ(s.render.height, 20);
  EXPECT_EQ(s.render.spp, d.spp);
  EXPECT_EQ(s.render.shadows, defaultShadowMode());
  EXPECT_EQ(s.render.reflections, defaultReflectionMode());
  EXPECT_EQ(s.render.shadowSamples, 16);
  EXPECT_EQ(s.render.glossySamples, 16);
  EXPECT_EQ(s.render.coneBuffer, 64);
  EXPECT_EQ(s.render.maxDepth, 3);
  EXPECT_EQ(s.render.seed, 0u);
  EXPECT_EQ(s.camera.up, (Vec3{0, 1, 0}));
  EXPECT_TRUE(s.background.isBlack());
  EXPECT_TRUE(s.ambient.isBlack());
  EXPECT_TRUE(s.lights.empty());
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_TRUE(s.materials[0].diffuse.isBlack());
  EXPECT_TRUE(s.materials[0].specular.isBlack());
  EXPECT_FALSE(s.materials[0].exponent.has_value());
  EXPECT_TRUE(s.spheres.empty() && s.planes.empty() && s.meshes.empty());
}

TEST(SceneJson, RenderSettingsParsed) {
  Json j = baseScene();
  j["render"] = Json::parse(R"({"spp": 2.0, "shadows": "cone", "reflections": "rays", "shadow_samples": 7,
      "glossy_samples": 9, "cone_buffer": 32, "glossy_buffer": 48, "glossy_grid": 6, "max_depth": 0,
      "seed": 18446744073709551615})");
  j["background"] = {0.1, 0.2, 0.3};
  j["ambient"] = {0.5, 0, 0};
  const Scene s = parse(j);
  EXPECT_EQ(s.render.spp, 2);  // an integral float is an integer
  EXPECT_EQ(s.render.shadows, ShadowMode::Cone);
  EXPECT_EQ(s.render.reflections, ReflectionMode::Rays);
  EXPECT_EQ(s.render.shadowSamples, 7);
  EXPECT_EQ(s.render.glossySamples, 9);
  EXPECT_EQ(s.render.coneBuffer, 32);
  EXPECT_EQ(s.render.glossyBuffer, 48);
  EXPECT_EQ(s.render.glossyGrid, 6);
  EXPECT_EQ(s.render.maxDepth, 0);
  EXPECT_EQ(s.render.seed, 18446744073709551615ull);
  EXPECT_EQ(s.background, (Color{0.1f, 0.2f, 0.3f}));
  EXPECT_EQ(s.ambient, (Color{0.5f, 0, 0}));
}

TEST(SceneJson, QuadBecomesTwoTriangleMesh) {
  const Scene s = parse(baseScene());
  const Mesh& q = s.meshes[0];
  EXPECT_EQ(q.source, "quad");
  ASSERT_EQ(q.positions.size(), 4u);
  EXPECT_EQ(q.positions[0], (Vec3{-1, 0, -1}));  // origin
  EXPECT_EQ(q.positions[1], (Vec3{1, 0, -1}));   // origin + e1
  EXPECT_EQ(q.positions[2], (Vec3{1, 0, 1}));    // origin + e1 + e2
  EXPECT_EQ(q.positions[3], (Vec3{-1, 0, 1}));   // origin + e2
  ASSERT_EQ(q.triangles.size(), 2u);
  EXPECT_EQ(q.triangles[0], (std::array<uint32_t, 3>{0, 1, 2}));
  EXPECT_EQ(q.triangles[1], (std::array<uint32_t, 3>{0, 2, 3}));
  EXPECT_TRUE(q.normals.empty());
}

TEST(SceneJson, InlineTrianglesBecomeMesh) {
  const Scene s = parse(baseScene());
  const Mesh& t = s.meshes[1];
  EXPECT_EQ(t.source, "triangles");
  ASSERT_EQ(t.positions.size(), 4u);
  EXPECT_EQ(t.positions[3], (Vec3{1, 1, 0}));
  ASSERT_EQ(t.triangles.size(), 2u);
  EXPECT_EQ(t.triangles[1], (std::array<uint32_t, 3>{1, 3, 2}));
  EXPECT_TRUE(t.normals.empty());
}

TEST(SceneJson, MeshTransformOrderScaleRotateXYZTranslate) {
  // tetra.obj has vertices 0, x, y, z. S = diag(2,1,1), R = Ry(90) Rx(90), T = (0,0,5):
  // x -> (2,0,0) -> (0,0,-2) -> (0,0,3); y -> (0,0,1) -> (1,0,0) -> (1,0,5); z -> (0,-1,0) -> (0,-1,5).
  // Rotating before scaling would put x at (0,0,4); rotating about y before x would put y at (0,0,6).
  const Json j = with(baseScene(), "/objects/4/transform",
                      Json::parse(R"({"scale": [2, 1, 1], "rotate": [90, 90, 0], "translate": [0, 0, 5]})"));
  const Scene s = parse(j);
  const Mesh& m = s.meshes[2];
  ASSERT_EQ(m.positions.size(), 4u);
  for (const Vec3& expected : {Vec3{0, 0, 5}, Vec3{0, 0, 3}, Vec3{1, 0, 5}, Vec3{0, -1, 5}}) {
    bool found = false;
    for (const Vec3& p : m.positions) found = found || near(p, expected);
    EXPECT_TRUE(found) << expected.x << " " << expected.y << " " << expected.z;
  }
}

TEST(SceneJson, TransformKeysAreOptionalAndScaleMayBeANumber) {
  Json j = without(baseScene(), "/objects/4/transform");
  EXPECT_EQ(parse(j).meshes[2].positions.size(), 4u);
  j = with(baseScene(), "/objects/4/transform", Json::parse(R"({"translate": [0, 3, 0]})"));
  bool found = false;
  const Scene s = parse(j);
  for (const Vec3& p : s.meshes[2].positions) found = found || p == Vec3{1, 3, 0};
  EXPECT_TRUE(found);
}

TEST(SceneJson, LoadSceneFileResolvesMeshesRelativeToTheFile) {
  const std::string path = kData + "/scenes/tetra_scene.json";
  const Scene s = loadSceneFile(path);
  EXPECT_EQ(s.sourcePath, path);
  ASSERT_EQ(s.meshes.size(), 1u);
  bool found = false;  // scale 2, translate (1,0,0): vertex z=(0,0,1) -> (1,0,2)
  for (const Vec3& p : s.meshes[0].positions) found = found || p == Vec3{1, 0, 2};
  EXPECT_TRUE(found);
}

TEST(SceneJson, LoadSceneFileMissingFile) {
  try {
    loadSceneFile(kData + "/scenes/nope.json");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()), kData + "/scenes/nope.json: cannot open scene file");
  }
}

TEST(SceneJson, ObjectsMayBeEmptyButNotMissing) {
  EXPECT_EQ(errorOf(with(baseScene(), "/objects", Json::array())), "(no error)");
  EXPECT_TRUE(hasError(without(baseScene(), "/objects"), "objects", "missing required key"));
}

TEST(SceneJson, EditDistance) {
  EXPECT_EQ(editDistance("", ""), 0u);
  EXPECT_EQ(editDistance("kitten", "sitting"), 3u);
  EXPECT_EQ(editDistance("shadow_sample", "shadow_samples"), 1u);
  EXPECT_EQ(editDistance("abc", ""), 3u);
}

// ---- syntax errors ------------------------------------------------------------------------------------------

TEST(SceneJsonErrors, SyntaxErrorReportsLineAndColumn) {
  // Line 2 is `  "camera": {"fov": tru}`; the parser gives up at the '}' in column 24.
  EXPECT_EQ(errorOfText("{\n  \"camera\": {\"fov\": tru}\n}"),
            "t.json:2:24: syntax error while parsing value - invalid literal; last read: '\"fov\": tru}'");
  // Missing comma on line 3: the unexpected string literal "fov" ends in column 9.
  const std::string msg = errorOfText("{\n\"camera\": {\n  \"eye\" [0, 0, 1]\n}\n}");
  EXPECT_EQ(msg.rfind("t.json:3:9: syntax error while parsing object separator", 0), 0u) << msg;
}

TEST(SceneJsonErrors, SyntaxErrorAtEndOfInput) {
  const std::string msg = errorOfText("{\"camera\": {},\n");
  EXPECT_EQ(msg.rfind("t.json:2:1: ", 0), 0u) << msg;
  EXPECT_NE(msg.find("unexpected end of input"), std::string::npos) << msg;
}

TEST(SceneJsonErrors, OverflowingNumberIsRejectedWithItsPosition) {
  // 1e999 does not fit a double (it would be inf): reported at its first character, line 2 column 12.
  EXPECT_EQ(errorOfText("{\n  \"a\": [1, 1e999]}"), "t.json:2:12: number overflow parsing '1e999'");
}

TEST(SceneJsonErrors, NumberBeyondFloatRangeIsRejected) {
  EXPECT_TRUE(hasError(with(baseScene(), "/objects/0/radius", 1e300), "objects[0].radius", "out of range"));
}

TEST(SceneJsonErrors, DuplicateKey) {
  const std::string text = baseScene().dump();
  const std::string dup = text.substr(0, text.find("\"fov\"")) + "\"fov\": 10, " + text.substr(text.find("\"fov\""));
  EXPECT_EQ(errorOfText(dup), "t.json: camera.fov: duplicate key");
  const size_t at = text.find("\"radius\"", text.find("\"objects\""));  // the sphere object's radius
  const std::string dup2 = text.substr(0, at) + "\"radius\": 3, " + text.substr(at);
  EXPECT_EQ(errorOfText(dup2), "t.json: objects[0].radius: duplicate key");
}

// ---- semantic errors ----------------------------------------------------------------------------------------

TEST(SceneJsonErrors, UnknownKeyAtEveryLevelSuggestsClosest) {
  Json j = baseScene();
  j["render"] = {{"shadow_sample", 4}};
  EXPECT_EQ(errorOf(j), "t.json: render.shadow_sample: unknown key 'shadow_sample'; did you mean 'shadow_samples'?");
  j = baseScene();
  j["objekts"] = Json::array();
  EXPECT_TRUE(hasError(j, "objekts", "unknown key 'objekts'; did you mean 'objects'?"));
  EXPECT_TRUE(hasError(with(baseScene(), "/camera/FOV", 3), "camera.FOV", "did you mean 'fov'?"));
  EXPECT_TRUE(hasError(with(baseScene(), "/image/depth", 3), "image.depth", "unknown key 'depth'"));
  EXPECT_TRUE(hasError(with(baseScene(), "/materials/red/difuse", Json::array({1, 1, 1})), "materials.red.difuse",
                       "did you mean 'diffuse'?"));
  EXPECT_TRUE(hasError(with(baseScene(), "/lights/1/radiance_", 1), "lights[1].radiance_", "did you mean 'radiance'?"));
  EXPECT_TRUE(hasError(with(baseScene(), "/objects/0/radus", 1), "objects[0].radus", "did you mean 'radius'?"));
  // A key valid for another object type is unknown here.
  EXPECT_TRUE(hasError(with(baseScene(), "/objects/0/normal", Json::array({0, 1, 0})), "objects[0].normal",
                       "unknown key 'normal'"));
  EXPECT_TRUE(hasError(with(baseScene(), "/objects/4/transform/scal", 1), "objects[4].transform.scal",
                       "did you mean 'scale'?"));
  // Nothing close: the valid keys are listed.
  EXPECT_TRUE(hasError(with(baseScene(), "/image/zzzzzzzz", 1), "image.zzzzzzzz", "valid keys are width, height"));
}

TEST(SceneJsonErrors, WrongType) {
  EXPECT_EQ(errorOf(with(baseScene(), "/camera/fov", "40")), "t.json: camera.fov: expected a number, got string");
  EXPECT_TRUE(hasError(with(baseScene(), "/image", Json::array()), "image", "expected an object, got array"));
  EXPECT_TRUE(hasError(with(baseScene(), "/objects", Json::object()), "objects", "expected an array, got object"));
  EXPECT_TRUE(hasError(with(baseScene(), "/camera/eye/1", "x"), "camera.eye[1]", "expected a number, got string"));
  EXPECT_TRUE(hasError(with(baseScene(), "/render", Json{{"shadows", 3}}), "render.shadows", "expected a string, got number"));
  EXPECT_TRUE(hasError(with(baseScene(), "/objects/0/material", true), "objects[0].material", "expected a string, got boolean"));
  EXPECT_TRUE(hasError(with(baseScene(), "/materials/red", 1), "materials.red", "expected an object, got number"));
  EXPECT_EQ(errorOfText("[1, 2]"), "t.json: (root): expected an object, got array");
}

TEST(SceneJsonErrors, MissingRequiredKey) {
  EXPECT_TRUE(hasError(without(baseScene(), "/camera"), "camera", "missing required key"));
  EXPECT_EQ(errorOf(without(baseScene(), "/camera/fov")), "t.json: camera.fov: missing required key");
  EXPECT_TRUE(hasError(without(baseScene(), "/camera/eye"), "camera.eye", "missing required key"));
  EXPECT_TRUE(hasError(without(baseScene(), "/image/height"), "image.height", "missing required key"));
  EXPECT_TRUE(hasError(without(baseScene(), "/image"), "image", "missing required key"));
  EXPECT_TRUE(hasError(without(baseScene(), "/objects/0/radius"), "objects[0].radius", "missing required key"));
  EXPECT_TRUE(hasError(without(baseScene(), "/objects/2/material"), "objects[2].material", "missing required key"));
  EXPECT_TRUE(hasError(without(baseScene(), "/objects/1/type"), "objects[1].type", "missing required key"));
  EXPECT_TRUE(hasError(without(baseScene(), "/lights/0/position"), "lights[0].position", "missing required key"));
  EXPECT_TRUE(hasError(without(baseScene(), "/objects/4/file"), "objects[4].file", "missing required key"));
}

TEST(SceneJsonErrors, NonPositiveRadius) {
  EXPECT_EQ(errorOf(with(baseScene(), "/objects/0/radius", -1)), "t.json: objects[0].radius: must be > 0, got -1");
  EXPECT_TRUE(hasError(with(baseScene(), "/objects/0/radius", 0), "objects[0].radius", "must be > 0, got 0"));
  EXPECT_TRUE(hasError(with(baseScene(), "/lights/1/radius", 0.0), "lights[1].radius", "must be > 0"));
  EXPECT_TRUE(hasError(with(baseScene(), "/lights/1/radius", -2), "lights[1].radius", "must be > 0, got -2"));
}

TEST(SceneJsonErrors, ZeroLengthPlaneNormal) {
  EXPECT_TRUE(hasError(with(baseScene(), "/objects/1/normal", Json::array({0, 0, 0})), "objects[1].normal",
                       "must be a non-zero"));
}

TEST(SceneJsonErrors, DegenerateQuad) {
  EXPECT_TRUE(hasError(with(baseScene(), "/objects/2/edge1", Json::array({0, 0, 0})), "objects[2].edge1",
                       "must be a non-zero"));
  EXPECT_TRUE(hasError(with(baseScene(), "/objects/2/edge2", Json::array({0, 0, 0})), "objects[2].edge2",
                       "must be a non-zero"));
  EXPECT_TRUE(hasError(with(baseScene(), "/objects/2/edge2", Json::array({-4, 0, 0})), "objects[2].edge2",
                       "parallel to edge1"));
}

TEST(SceneJsonErrors, UnknownMaterial) {
  EXPECT_EQ(errorOf(with(baseScene(), "/objects/0/material", "rde")),
            "t.json: objects[0].material: unknown material 'rde'; did you mean 'red'?");
  EXPECT_TRUE(hasError(with(baseScene(), "/objects/3/material", "zzzzzzzz"), "objects[3].material",
                       "unknown material 'zzzzzzzz'; defined materials are red, mirror, glossy"));
  EXPECT_TRUE(hasError(without(baseScene(), "/materials"), "objects[0].material", "no materials are defined"));
}

TEST(SceneJsonErrors, UnknownObjectAndLightType) {
  EXPECT_TRUE(hasError(with(baseScene(), "/objects/0/type", "sphre"), "objects[0].type",
                       "unknown object type 'sphre'; did you mean 'sphere'?"));
  EXPECT_TRUE(hasError(with(baseScene(), "/objects/0/type", "teapot"), "objects[0].type",
                       "expected one of sphere, plane, quad, triangles, mesh"));
  EXPECT_TRUE(hasError(with(baseScene(), "/lights/0/type", "laser"), "lights[0].type",
                       "unknown light type 'laser'; expected one of point, sphere, quad, disk, sun, spot"));
}

TEST(SceneJsonErrors, UnknownShadowAndReflectionMode) {
  EXPECT_TRUE(hasError(with(baseScene(), "/render", Json{{"shadows", "soft"}}), "render.shadows",
                       "unknown shadow mode 'soft'; expected one of hard, rays, cone"));
  EXPECT_TRUE(hasError(with(baseScene(), "/render", Json{{"shadows", "cones"}}), "render.shadows", "did you mean 'cone'?"));
  EXPECT_TRUE(hasError(with(baseScene(), "/render", Json{{"reflections", "glossy"}}), "render.reflections",
                       "unknown reflection mode 'glossy'; expected one of mirror, rays, cone"));
}

TEST(SceneJsonErrors, MeshFileMissingOrUnreadable) {
  EXPECT_EQ(errorOf(with(baseScene(), "/objects/4/file", "missing.ply")),
            "t.json: objects[4].file: cannot read '" + kData + "/missing.ply': no such file");
  EXPECT_TRUE(hasError(with(baseScene(), "/objects/4/file", "garbage.ply"), "objects[4].file",
                       "cannot read '" + kData + "/garbage.ply': "));
  EXPECT_TRUE(hasError(with(baseScene(), "/objects/4/file", "no_faces.ply"), "objects[4].file", "contains no triangles"));
  EXPECT_TRUE(hasError(with(baseScene(), "/objects/4/file", "nan_vertex.ply"), "objects[4].file", "is not finite"));
  EXPECT_TRUE(hasError(with(baseScene(), "/objects/4/file", ""), "objects[4].file", "must not be empty"));
}

TEST(SceneJsonErrors, TriangleIndexOutOfRange) {
  EXPECT_EQ(errorOf(with(baseScene(), "/objects/3/indices/1/2", 9)),
            "t.json: objects[3].indices[1][2]: index 9 out of range (4 vertices)");
  EXPECT_TRUE(hasError(with(baseScene(), "/objects/3/indices/0/0", -1), "objects[3].indices[0][0]",
                       "index -1 out of range (4 vertices)"));
  EXPECT_TRUE(hasError(with(baseScene(), "/objects/3/indices", Json::array()), "objects[3].indices",
                       "at least one triangle"));
}

TEST(SceneJsonErrors, VectorOfWrongLength) {
  EXPECT_EQ(errorOf(with(baseScene(), "/camera/eye", Json::array({0, 1}))),
            "t.json: camera.eye: expected an array of 3 numbers, got 2 element(s)");
  EXPECT_TRUE(hasError(with(baseScene(), "/objects/3/vertices/1", Json::array({1, 2, 3, 4})), "objects[3].vertices[1]",
                       "expected an array of 3 numbers, got 4"));
  EXPECT_TRUE(hasError(with(baseScene(), "/objects/3/indices/0", Json::array({0, 1})), "objects[3].indices[0]",
                       "expected an array of 3 vertex indices, got 2"));
  EXPECT_TRUE(hasError(with(baseScene(), "/materials/red/diffuse", 0.5), "materials.red.diffuse",
                       "expected an array of 3 numbers, got number"));
  EXPECT_TRUE(hasError(with(baseScene(), "/objects/4/transform/rotate", Json::array({90})),
                       "objects[4].transform.rotate", "got 1 element(s)"));
}

TEST(SceneJsonErrors, IntegersMustBeIntegers) {
  EXPECT_EQ(errorOf(with(baseScene(), "/render", Json{{"spp", 2.5}})), "t.json: render.spp: expected an integer, got 2.5");
  EXPECT_TRUE(hasError(with(baseScene(), "/image/width", 64.5), "image.width", "expected an integer, got 64.5"));
  EXPECT_TRUE(hasError(with(baseScene(), "/objects/3/indices/0/1", 0.5), "objects[3].indices[0][1]",
                       "expected an integer, got 0.5"));
  EXPECT_TRUE(hasError(with(baseScene(), "/render", Json{{"seed", -1}}), "render.seed", "must be an unsigned integer, got -1"));
  EXPECT_TRUE(hasError(with(baseScene(), "/render", Json{{"seed", 1.5}}), "render.seed", "must be an unsigned integer"));
}

TEST(SceneJsonErrors, RangeChecks) {
  struct Case { const char* pointer; Json value; const char* path; const char* fragment; };
  const Case cases[] = {
      {"/image/width", 0, "image.width", "must be in [1, 16384], got 0"},
      {"/image/height", 16385, "image.height", "must be in [1, 16384], got 16385"},
      {"/render/spp", 0, "render.spp", "must be in [1, 65536], got 0"},
      {"/render/shadow_samples", 0, "render.shadow_samples", "must be in [1, 65536], got 0"},
      {"/render/shadow_samples", 65537, "render.shadow_samples", "must be in [1, 65536], got 65537"},
      {"/render/glossy_samples", 70000, "render.glossy_samples", "must be in [1, 65536], got 70000"},
      {"/render/cone_buffer", 3, "render.cone_buffer", "must be in [4, 256], got 3"},
      {"/render/cone_buffer", 257, "render.cone_buffer", "must be in [4, 256], got 257"},
      {"/render/glossy_buffer", 7, "render.glossy_buffer", "must be in [8, 256], got 7"},
      {"/render/glossy_grid", 0, "render.glossy_grid", "must be in [1, 256], got 0"},
      {"/render/max_depth", -1, "render.max_depth", "must be in [0, 64], got -1"},
      {"/render/max_depth", 65, "render.max_depth", "must be in [0, 64], got 65"},
      {"/camera/fov", 0, "camera.fov", "must be in [0.001, 180), got 0"},
      {"/camera/fov", 180, "camera.fov", "must be in [0.001, 180), got 180"},
      {"/materials/glossy/exponent", 0, "materials.glossy.exponent", "must be > 0, got 0"},
      {"/materials/red/diffuse/1", -0.1, "materials.red.diffuse[1]", "must be >= 0, got -0.1"},
      {"/materials/mirror/specular/2", -1, "materials.mirror.specular[2]", "must be >= 0, got -1"},
      {"/lights/0/intensity/2", -1, "lights[0].intensity[2]", "must be >= 0, got -1"},
      {"/lights/1/radiance/0", -1, "lights[1].radiance[0]", "must be >= 0, got -1"},
      {"/ambient", Json::array({-1, 0, 0}), "ambient[0]", "must be >= 0, got -1"},
      {"/background", Json::array({0, 0, -1}), "background[2]", "must be >= 0, got -1"},
      {"/objects/4/transform/scale", 0, "objects[4].transform.scale", "must be non-zero"},
      {"/objects/4/transform/scale", Json::array({1, 0, 1}), "objects[4].transform.scale[1]", "must be non-zero"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.pointer);
    EXPECT_TRUE(hasError(with(baseScene(), c.pointer, c.value), c.path, c.fragment));
  }
  // The bounds themselves are accepted.
  Json j = baseScene();
  j["image"] = {{"width", 16384}, {"height", 1}};
  j["render"] = Json::parse(R"({"spp": 1, "shadow_samples": 65536, "glossy_samples": 1, "cone_buffer": 256,
                               "max_depth": 64})");
  EXPECT_EQ(errorOf(j), "(no error)");
}

TEST(SceneJsonErrors, CameraGeometry) {
  EXPECT_EQ(errorOf(with(baseScene(), "/camera/look_at", Json::array({0, 1, 5}))),
            "t.json: camera.look_at: must differ from camera.eye");
  EXPECT_TRUE(hasError(with(baseScene(), "/camera/up", Json::array({0, 0, -3})), "camera.up",
                       "must not be parallel to the view direction"));
  EXPECT_TRUE(hasError(with(baseScene(), "/camera/up", Json::array({0, 0, 0})), "camera.up", "must be a non-zero"));
  EXPECT_EQ(errorOf(with(baseScene(), "/camera/up", Json::array({0, 0.5, 0.1}))), "(no error)");
}

// ---- the documentation's examples ---------------------------------------------------------------------------

TEST(SceneFormatDoc, ExamplesParse) {
  const std::string docPath = std::string(CONETRACE_SOURCE_DIR) + "/docs/scene-format.md";
  std::ifstream in(docPath);
  ASSERT_TRUE(in) << docPath;
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  int examples = 0;
  for (size_t at = doc.find("```json\n"); at != std::string::npos; at = doc.find("```json\n", at)) {
    at += 8;
    const size_t end = doc.find("```", at);
    ASSERT_NE(end, std::string::npos);
    const std::string name = "example " + std::to_string(++examples);
    Scene s;
    EXPECT_NO_THROW(s = parseSceneText(doc.substr(at, end - at), name, std::string(CONETRACE_SOURCE_DIR) + "/scenes"));
    EXPECT_FALSE(s.spheres.empty() && s.meshes.empty()) << name;
    at = end;
  }
  EXPECT_EQ(examples, 3);
}
