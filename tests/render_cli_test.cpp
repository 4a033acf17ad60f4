// End-to-end tests of `conetrace render`: flags, outputs, statistics and every kind of bad input.
#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <algorithm>

#include "cli_support.h"
#include "io/image_io.h"

using namespace ct;
using namespace ct::test;

namespace {

using RenderCli = CliTest;

}  // namespace

TEST_F(RenderCli, QuietPrintsNothingButErrors) {
  const std::string scene = writeScene("tiny.json", kTinyScene);
  const RunResult ok = run("render " + quoted(scene) + " -o " + quoted(file("a.png")) + " --quiet");
  ASSERT_EQ(ok.exitCode, 0) << ok.err;
  EXPECT_TRUE(fs::exists(file("a.png")));
  EXPECT_EQ(ok.out, "");
  EXPECT_EQ(ok.err, "");
  // The note that a look does not apply to EXR is not an error either.
  const RunResult exr = run("render " + quoted(scene) + " --exposure 1 -o " + quoted(file("x.exr")) + " -q");
  ASSERT_EQ(exr.exitCode, 0) << exr.err;
  EXPECT_TRUE(fs::exists(file("x.exr")));
  EXPECT_EQ(exr.out, "");
  EXPECT_EQ(exr.err, "");
  const RunResult bad = run("render " + quoted(file("missing.json")) + " -o " + quoted(file("b.png")) + " -q");
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.err.find("cannot open scene file"), std::string::npos) << bad.err;
}

TEST_F(RenderCli, RendersPngAndExrAndWritesStatistics) {
  const std::string scene = writeScene("tiny.json", kTinyScene);
  const RunResult r = run("render " + quoted(scene) + " -o " + quoted(file("a.png")) + " --stats-json " +
                          quoted(file("stats.json")) + " --threads 2");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const Image png = readImage(file("a.png"));
  EXPECT_EQ(png.width, 24);
  EXPECT_EQ(png.height, 16);
  EXPECT_NE(r.out.find("24x16"), std::string::npos) << r.out;  // the summary line
  EXPECT_NE(r.out.find("a.png"), std::string::npos) << r.out;

  std::ifstream in(file("stats.json"));
  const auto j = nlohmann::json::parse(in);
  for (const char* key : {"render_seconds", "setup_seconds", "primary_rays", "shadow_rays", "reflection_rays", "cones",
                          "width", "height", "spp", "threads"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["width"], 24);
  EXPECT_EQ(j["spp"], 2);
  EXPECT_EQ(j["threads"], 2);
  EXPECT_EQ(j["primary_rays"], 24 * 16 * 2);
  EXPECT_GT(j["shadow_rays"].get<int>(), 0);
  EXPECT_EQ(j["glossy_buffer"], 24);  // without the key: 3/8 of cone_buffer (64)
  EXPECT_EQ(j["glossy_grid"], 5);

  // --glossy-buffer and --glossy-grid reach the renderer.
  const RunResult g = run("render " + quoted(scene) + " -o " + quoted(file("g.png")) + " --stats-json " +
                          quoted(file("g.json")) + " --glossy-buffer 48 --glossy-grid 6 -q");
  ASSERT_EQ(g.exitCode, 0) << g.err;
  std::ifstream gin(file("g.json"));
  const auto gj = nlohmann::json::parse(gin);
  EXPECT_EQ(gj["glossy_buffer"], 48);
  EXPECT_EQ(gj["glossy_grid"], 6);

  // Flags override the scene; EXR keeps linear floats.
  const RunResult e = run("render " + quoted(scene) + " -o " + quoted(file("b.exr")) +
                          " --width 8 --height 6 --spp 1 --shadows hard -q");
  ASSERT_EQ(e.exitCode, 0) << e.err;
  const Image exr = readImage(file("b.exr"));
  EXPECT_EQ(exr.width, 8);
  EXPECT_EQ(exr.height, 6);
}

TEST_F(RenderCli, DefaultOutputIsTheSceneNameInTheCurrentFolder) {
  const std::string scene = writeScene("my-scene.json", kTinyScene);
  const RunResult r = run("--version >/dev/null && cd " + quoted(m_dir.string()) + " && " +
                          quoted(CONETRACE_BINARY) + " render my-scene.json -q --width 4 --height 4");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(fs::exists(m_dir / "my-scene.png"));
}

TEST_F(RenderCli, VisibilityAovIsGrey) {
  const std::string scene = writeScene("tiny.json", kTinyScene);
  const RunResult r = run("render " + quoted(scene) + " -o " + quoted(file("v.exr")) + " --aov visibility -q");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const Image v = readImage(file("v.exr"));
  bool someShadow = false, someLit = false;
  for (const Color& c : v.pixels) {
    EXPECT_EQ(c.r, c.g);
    EXPECT_EQ(c.r, c.b);
    EXPECT_GE(c.r, 0.0f);
    EXPECT_LE(c.r, 1.0f);
    someShadow |= c.r < 0.5f;
    someLit |= c.r == 1.0f;
  }
  EXPECT_TRUE(someShadow);
  EXPECT_TRUE(someLit);
}

TEST_F(RenderCli, LookDoesNotChangeVisibilityPng) {
  // Visibility is data, not colour: exposure and tone curve leave its PNG as it is.
  const std::string scene = writeScene("tiny.json", kTinyScene);
  const RunResult plain = run("render " + quoted(scene) + " -o " + quoted(file("v.png")) + " --aov visibility -q");
  ASSERT_EQ(plain.exitCode, 0) << plain.err;
  const RunResult look = run("render " + quoted(scene) + " -o " + quoted(file("l.png")) +
                             " --aov visibility --exposure 2 --tonemap aces -q");
  ASSERT_EQ(look.exitCode, 0) << look.err;
  const Image a = readImage(file("v.png")), b = readImage(file("l.png"));
  ASSERT_EQ(a.pixels.size(), b.pixels.size());
  bool someShadow = false;
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    EXPECT_EQ(a.pixels[i].r, b.pixels[i].r) << i;
    someShadow |= a.pixels[i].r < 0.5f;
  }
  EXPECT_TRUE(someShadow);  // an all-white image would hide a scaled one
}

TEST_F(RenderCli, MalformedJsonReportsLineAndColumnAndWritesNothing) {
  const std::string scene = writeScene("bad.json", "{\n  \"camera\": {\"eye\": [0, 1, 2],,}\n}\n");
  const RunResult r = run("render " + quoted(scene) + " -o " + quoted(file("out.png")));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("bad.json:2:"), std::string::npos) << r.err;
  EXPECT_TRUE(outputs().empty());
}

TEST_F(RenderCli, SemanticErrorNamesTheJsonPathAndWritesNothing) {
  std::string text = kTinyScene;
  text.replace(text.find("\"radius\": 0.5, \"material\""), 13, "\"radius\": -1");
  const std::string scene = writeScene("neg.json", text);
  const RunResult r = run("render " + quoted(scene) + " -o " + quoted(file("out.png")) + " --stats-json " +
                          quoted(file("s.json")));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("objects[1].radius"), std::string::npos) << r.err;
  EXPECT_TRUE(outputs().empty());
  EXPECT_FALSE(fs::exists(file("s.json")));
}

TEST_F(RenderCli, BadFlagsAreRefused) {
  const std::string scene = writeScene("tiny.json", kTinyScene);
  for (const std::string flags : {"--no-such-flag", "--spp 0", "--shadows soft", "--aov depth", "--cone-buffer 2",
                                  "--glossy-buffer 4", "--glossy-grid 0", "--width abc", "--threads 0"}) {
    const RunResult r = run("render " + quoted(scene) + " -o " + quoted(file("out.png")) + " " + flags);
    EXPECT_EQ(r.exitCode, 2) << flags << ": " << r.err;
    EXPECT_FALSE(r.err.empty()) << flags;
  }
  EXPECT_EQ(run("").exitCode, 2);  // no subcommand
  const RunResult typo = run("rendr " + quoted(scene));
  EXPECT_EQ(typo.exitCode, 2);
  EXPECT_NE(typo.err.find("did you mean 'render'"), std::string::npos) << typo.err;
  EXPECT_TRUE(outputs().empty());
}

TEST_F(RenderCli, UnsupportedOrUnwritableOutputWritesNothing) {
  const std::string scene = writeScene("tiny.json", kTinyScene);
  const RunResult ext = run("render " + quoted(scene) + " -o " + quoted(file("out.jpg")));
  EXPECT_EQ(ext.exitCode, 2);
  EXPECT_NE(ext.err.find(".png or .exr"), std::string::npos) << ext.err;
  const RunResult dir = run("render " + quoted(scene) + " -o " + quoted(file("missing/out.png")) + " -q");
  EXPECT_EQ(dir.exitCode, 1);
  EXPECT_NE(dir.err.find("missing"), std::string::npos) << dir.err;
  EXPECT_TRUE(outputs().empty());
}

// Regression: a missing --stats-json folder (or an output that is a folder) was found only after rendering, and
// the image was written although the command failed.
TEST_F(RenderCli, UnwritableStatisticsOrFolderOutputIsRefusedBeforeRendering) {
  const std::string scene = writeScene("tiny.json", kTinyScene);
  const RunResult stats = run("render " + quoted(scene) + " -q -o " + quoted(file("out.png")) + " --stats-json " +
                              quoted(file("missing/stats.json")));
  EXPECT_EQ(stats.exitCode, 1);
  EXPECT_NE(stats.err.find("folder '" + file("missing") + "' does not exist"), std::string::npos) << stats.err;
  EXPECT_EQ(stats.out, "");  // no summary line: nothing was rendered
  EXPECT_TRUE(outputs().empty());
  fs::create_directories(file("taken.png"));
  const RunResult dir = run("render " + quoted(scene) + " -q -o " + quoted(file("taken.png")));
  EXPECT_EQ(dir.exitCode, 1);
  EXPECT_NE(dir.err.find("is a directory"), std::string::npos) << dir.err;
  EXPECT_EQ(dir.out, "");
  EXPECT_TRUE(fs::is_empty(file("taken.png")));
}

TEST_F(RenderCli, HelpAndVersion) {
  const RunResult h = run("render --help");
  EXPECT_EQ(h.exitCode, 0);
  EXPECT_NE(h.out.find("--shadow-samples"), std::string::npos);
  const RunResult v = run("--version");
  EXPECT_EQ(v.exitCode, 0);
  EXPECT_NE(v.out.find("conetrace"), std::string::npos);
}

// Issue 9: --cone-silhouettes chooses the path; the statistics count silhouette edges and fallback triangles.
TEST_F(RenderCli, ConeSilhouettesFlagAndEdgeStatistics) {
  const std::string scene = std::string(CONETRACE_SOURCE_DIR) + "/scenes/bunny-full.json";
  uint64_t edges[2] = {0, 0};
  for (int on = 0; on < 2; ++on) {
    const std::string stats = file(on ? "on.json" : "off.json");
    const RunResult r = run("render " + quoted(scene) + " --width 32 --height 18 --spp 1 --cone-silhouettes " +
                            (on ? "on" : "off") + " -o " + quoted(file("out.png")) + " --stats-json " + quoted(stats));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    std::ifstream in(stats);
    const auto j = nlohmann::json::parse(in);
    for (const char* key : {"cone_primitives", "cone_edges", "cone_fallbacks", "cone_silhouettes"})
      EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_EQ(j["cone_silhouettes"], on ? "on" : "off");
    edges[on] = j["cone_edges"].get<uint64_t>();
    // A second summary line gives the edges per shadow cone when there are any.
    EXPECT_LE(j["shadow_cones"].get<uint64_t>(), j["cones"].get<uint64_t>());
    const std::string each = fmt::format(
        "shadow cones, {:.0f} per cone\n", double(edges[on]) / std::max<double>(1, j["shadow_cones"].get<double>()));
    EXPECT_EQ(r.out.find(each) != std::string::npos, on == 1) << r.out;
    EXPECT_NE(r.out.find(" cones -> "), std::string::npos) << r.out;  // the first line keeps its form
  }
  EXPECT_EQ(edges[0], 0u);
  EXPECT_GT(edges[1], 100u);
  const RunResult bad = run("render " + quoted(scene) + " -o " + quoted(file("x.png")) + " --cone-silhouettes maybe");
  EXPECT_EQ(bad.exitCode, 2);
}
