// `conetrace cone-view` writes its images (OUT.png, OUT-reflection.png, OUT-depth.png, OUT-silhouettes.png) as
// one set, like render's image and stats: all of them or none.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "cli_support.h"

using namespace ct::test;

namespace {

/// A glossy sphere filling the centre pixel, lit by a sphere light: cone-view writes the shadow buffer and the two
/// reflection views.
const char* kGlossyScene = R"({
  "camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "fov": 30},
  "image": {"width": 16, "height": 16},
  "materials": {"gloss": {"diffuse": [0.3, 0.3, 0.3], "specular": [0.5, 0.5, 0.5], "exponent": 20}},
  "lights": [{"type": "sphere", "center": [2, 4, 3], "radius": 0.5, "radiance": [10, 10, 10]}],
  "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "gloss"}]
})";

class ConeViewCli : public CliTest {
 protected:
  RunResult view(const std::string& shellPrefix = "") {
    return run("cone-view " + quoted(writeScene("s.json", kGlossyScene)) + " --pixel 8 8 -o " + quoted(file("v.png")),
               shellPrefix);
  }
};

}  // namespace

TEST_F(ConeViewCli, WritesEveryViewOfAGlossyHit) {
  const RunResult r = view();
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(outputs(), (std::vector<std::string>{"v-depth.png", "v-reflection.png", "v.png"}));
  EXPECT_NE(r.out.find("wrote " + file("v.png")), std::string::npos) << r.out;
}

// The third image cannot be written (its name is a folder): neither of the first two may appear, no temporary
// is left behind, and the exit is 1 with the reason. Before, OUT.png and OUT-reflection.png stayed.
TEST_F(ConeViewCli, FailingLaterWriteLeavesNoEarlierOutput) {
  fs::create_directory(file("v-depth.png"));
  const RunResult r = view();
  EXPECT_EQ(r.exitCode, 1) << r.out;
  EXPECT_NE(r.err.find("cannot write '" + file("v-depth.png") + "'"), std::string::npos) << r.err;
  EXPECT_EQ(outputs(), (std::vector<std::string>{"v-depth.png"}));
  EXPECT_EQ(r.out.find("wrote "), std::string::npos) << r.out;
}

// A write that fails part-way (a file-size limit of 512 bytes, SIGXFSZ ignored: the PNG write fails with EFBIG).
TEST_F(ConeViewCli, ShortWriteLeavesNoOutput) {
  const RunResult r = view(kSmallDisk);
  EXPECT_EQ(r.exitCode, 1) << r.out;
  EXPECT_EQ(outputs(), std::vector<std::string>{});
}

// The reflection view traces the render's cones: the buffer follows glossy_buffer (default 3/8 of the cone buffer)
// and the grid glossy_grid, from the scene or the flags render takes.
TEST_F(ConeViewCli, ReflectionViewUsesTheRendersGlossySettings) {
  const std::string scene = quoted(writeScene("s.json", kGlossyScene));
  const RunResult byDefault = run("cone-view " + scene + " --pixel 8 8 -o " + quoted(file("a.png")));
  ASSERT_EQ(byDefault.exitCode, 0) << byDefault.err;
  EXPECT_NE(byDefault.out.find("buffer 24x24"), std::string::npos) << byDefault.out;  // 3/8 of 64
  EXPECT_NE(byDefault.out.find("in 5x5 cells"), std::string::npos) << byDefault.out;
  const RunResult flags =
      run("cone-view " + scene + " --pixel 8 8 --cone-buffer 32 --glossy-grid 3 -o " + quoted(file("b.png")));
  ASSERT_EQ(flags.exitCode, 0) << flags.err;
  EXPECT_NE(flags.out.find("buffer 12x12"), std::string::npos) << flags.out;  // 3/8 of 32
  EXPECT_NE(flags.out.find("in 3x3 cells"), std::string::npos) << flags.out;
  const RunResult buffer = run("cone-view " + scene + " --pixel 8 8 --glossy-buffer 20 -o " + quoted(file("c.png")));
  ASSERT_EQ(buffer.exitCode, 0) << buffer.err;
  EXPECT_NE(buffer.out.find("buffer 20x20"), std::string::npos) << buffer.out;
}

// A secondary cone carrying more than 1 / (4 M^2) of the pixel (M = glossy_grid) gets one more cell per side than
// its depth's grid (M / 2): a glossy floor whose lobe is filled by a glossy sphere spawns cones on both sides of the
// threshold, and some of them change sides between glossy_grid 5 (threshold 1/100) and 3 (1/36).
TEST_F(ConeViewCli, SecondaryConesAboveAQuarterOfACellsShareGetAFinerGrid) {
  const std::string scene = quoted(writeScene("f.json", R"({
    "camera": {"eye": [0, 1, 4], "look_at": [0, 0, 1], "fov": 30},
    "image": {"width": 16, "height": 16},
    "materials": {"floor": {"diffuse": [0.3, 0.3, 0.3], "specular": [0.6, 0.6, 0.6], "exponent": 20},
                  "gloss": {"diffuse": [0.2, 0.2, 0.2], "specular": [0.7, 0.7, 0.7], "exponent": 40}},
    "lights": [{"type": "sphere", "center": [2, 5, 3], "radius": 0.5, "radiance": [10, 10, 10]}],
    "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "floor"},
                {"type": "sphere", "center": [0, 0.8, -1], "radius": 1.2, "material": "gloss"}]
  })"));
  struct Grids {
    int finer = 0, base = 0;
    std::vector<double> weights;
  };
  // Each secondary line's path weight and grid: the grid must be M / 2 + (weight > 1 / (4 M^2)).
  const auto grids = [&](int M) {
    const RunResult r =
        run("cone-view " + scene + " --pixel 8 12 --glossy-grid " + std::to_string(M) + " -o " + quoted(file("g.png")));
    EXPECT_EQ(r.exitCode, 0) << r.err;
    Grids g;
    for (size_t at = r.out.find("path weight "); at != std::string::npos; at = r.out.find("path weight ", at + 1)) {
      double weight = 0;
      int cells = 0;
      EXPECT_EQ(std::sscanf(r.out.c_str() + at, "path weight %lf, grid %dx", &weight, &cells), 2) << r.out;
      const bool finer = weight > 0.25 / (M * M);
      EXPECT_EQ(cells, std::max(1, M / 2) + (finer ? 1 : 0)) << "path weight " << weight;
      ++(finer ? g.finer : g.base);
      g.weights.push_back(weight);
    }
    return g;
  };
  const Grids five = grids(5), three = grids(3);
  std::printf("glossy_grid 5: %d finer, %d not; glossy_grid 3: %d finer, %d not\n", five.finer, five.base,
              three.finer, three.base);
  EXPECT_GT(five.finer, 0);
  EXPECT_GT(five.base, 0);
  EXPECT_GT(three.finer, 0);
  EXPECT_TRUE(std::any_of(three.weights.begin(), three.weights.end(),
                          [](double w) { return w > 1.0 / 100 && w <= 1.0 / 36; }));
}
