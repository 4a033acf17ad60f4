// Exposure and tone curves: against their formulas, and end to end through `conetrace render`.
#include "core/tone_map.h"

#include <cmath>

#include "cli_support.h"
#include "io/image_io.h"
#include "scene/scene_json.h"

using namespace ct;
using namespace ct::test;

namespace {

double acesFormula(double x) { return std::clamp(x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0); }

double hableFormula(double x) {
  const double A = 0.15, B = 0.50, C = 0.10, D = 0.20, E = 0.02, F = 0.30;
  auto h = [&](double v) { return (v * (A * v + C * B) + D * E) / (v * (A * v + B) + D * F) - E / F; };
  return std::clamp(h(x) / h(11.2), 0.0, 1.0);
}

}  // namespace

TEST(ToneMap, CurvesFollowTheirFormulas) {
  for (double x : {0.0, 0.01, 0.18, 0.5, 1.0, 2.0, 4.0, 11.2, 100.0}) {
    EXPECT_NEAR(toneCurve(ToneCurve::Clamp, float(x)), std::min(x, 1.0), 1e-7) << x;
    EXPECT_NEAR(toneCurve(ToneCurve::Aces, float(x)), acesFormula(x), 1e-6) << x;
    EXPECT_NEAR(toneCurve(ToneCurve::Filmic, float(x)), hableFormula(x), 1e-6) << x;
  }
  // Anchors: the curves start at black, filmic reaches white at its white point, ACES compresses highlights.
  EXPECT_NEAR(toneCurve(ToneCurve::Filmic, 0), 0.0f, 1e-7);
  EXPECT_NEAR(toneCurve(ToneCurve::Filmic, 11.2f), 1.0f, 1e-6);
  EXPECT_LT(toneCurve(ToneCurve::Aces, 1.0f), 0.81f);
  EXPECT_GT(toneCurve(ToneCurve::Aces, 1.0f), 0.79f);
  for (ToneCurve c : {ToneCurve::Clamp, ToneCurve::Aces, ToneCurve::Filmic}) {
    EXPECT_EQ(toneCurve(c, std::nanf("")), 0.0f);
    EXPECT_NEAR(toneCurve(c, -1.0f), 0.0f, 1e-7);  // negative radiance is black
    float previous = 0;
    for (float x = 0; x < 20; x += 0.05f) {  // monotone, within [0, 1]
      const float y = toneCurve(c, x);
      EXPECT_GE(y, previous) << toString(c) << " at " << x;
      EXPECT_LE(y, 1.0f);
      previous = y;
    }
  }
}

TEST(ToneMap, ExposureScalesByPowersOfTwo) {
  const Color c{0.1f, 0.2f, 0.05f};
  const Color up = applyLook({2, ToneCurve::Clamp}, c);
  EXPECT_FLOAT_EQ(up.r, 0.4f);
  EXPECT_FLOAT_EQ(up.g, 0.8f);
  EXPECT_FLOAT_EQ(up.b, 0.2f);
  const Color down = applyLook({-1, ToneCurve::Aces}, Color(3.0f));
  EXPECT_NEAR(down.r, acesFormula(1.5), 1e-6);
  EXPECT_EQ(applyLook({}, Color(2.0f)), Color(1.0f));  // the default look is the old clamp
}

TEST(ToneMap, NamesRoundTrip) {
  for (const std::string& name : toneCurveNames()) EXPECT_EQ(toString(*parseToneCurve(name)), name);
  EXPECT_FALSE(parseToneCurve("reinhard"));
}

TEST(ToneMap, SceneImageKeys) {
  const std::string head = R"({"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "fov": 40},
    "image": {"width": 4, "height": 4)";
  const std::string tail = R"(}, "objects": []})";
  const Scene s = parseSceneText(head + R"(, "exposure": -1.5, "tonemap": "filmic")" + tail, "s.json", "");
  EXPECT_EQ(s.look.exposureEv, -1.5f);
  EXPECT_EQ(s.look.curve, ToneCurve::Filmic);
  EXPECT_TRUE(parseSceneText(head + tail, "s.json", "").look.isIdentity());
  try {
    parseSceneText(head + R"(, "tonemap": "filmik")" + tail, "s.json", "");
    FAIL() << "accepted an unknown tone curve";
  } catch (const SceneError& e) {
    EXPECT_STREQ(e.what(), "s.json: image.tonemap: unknown tone curve 'filmik'; did you mean 'filmic'?");
  }
  EXPECT_THROW(parseSceneText(head + R"(, "exposure": 100)" + tail, "s.json", ""), SceneError);
}

namespace {

// A grey plane lit by ambient light only: every pixel has the same known linear value kd * ambient = 0.3.
const char* kFlatScene = R"({
  "camera": {"eye": [0, 1, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "fov": 40},
  "image": {"width": 6, "height": 4},
  "ambient": [1, 1, 1],
  "materials": {"grey": {"diffuse": [0.3, 0.3, 0.3]}},
  "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "grey"}]
})";

class ToneMapCli : public CliTest {};

}  // namespace

TEST_F(ToneMapCli, PngGetsExposureAndCurveExrStaysLinear) {
  const std::string scene = file("flat.json");
  std::ofstream(scene) << kFlatScene;
  auto renderPng = [&](const std::string& flags, const std::string& name) {
    const RunResult r = run("render " + quoted(scene) + " -q -o " + quoted(file(name)) + " " + flags);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return readImage(file(name)).at(3, 2).r;
  };
  const float q = 1.0f / 255;  // one 8-bit step, in encoded units; compare in encoded space
  EXPECT_NEAR(linearToSrgb(renderPng("", "plain.png")), linearToSrgb(0.3f), q);
  EXPECT_NEAR(linearToSrgb(renderPng("--exposure 1", "ev1.png")), linearToSrgb(0.6f), q);
  EXPECT_NEAR(linearToSrgb(renderPng("--exposure 2", "ev2.png")), 1.0f, q);  // 1.2 clamps to white
  EXPECT_NEAR(linearToSrgb(renderPng("--exposure 2 --tonemap aces", "aces.png")), linearToSrgb(float(acesFormula(1.2))), q);
  EXPECT_NEAR(linearToSrgb(renderPng("--tonemap filmic", "filmic.png")), linearToSrgb(float(hableFormula(0.3))), q);

  const RunResult e = run("render " + quoted(scene) + " -o " + quoted(file("lin.exr")) + " --exposure 3");
  ASSERT_EQ(e.exitCode, 0) << e.err;
  EXPECT_NE(e.err.find("PNG output only"), std::string::npos) << e.err;
  EXPECT_NEAR(readImage(file("lin.exr")).at(3, 2).r, 0.3f, 1e-6);

  EXPECT_EQ(run("render " + quoted(scene) + " -q --tonemap reinhard -o " + quoted(file("x.png"))).exitCode, 2);
  EXPECT_EQ(run("render " + quoted(scene) + " -q --exposure nan -o " + quoted(file("x.png"))).exitCode, 2);
  EXPECT_EQ(run("render " + quoted(scene) + " -q --exposure 65 -o " + quoted(file("x.png"))).exitCode, 2);
  EXPECT_FALSE(fs::exists(file("x.png")));
}
