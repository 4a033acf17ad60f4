// `conetrace cone-view` writes its images (OUT.png, OUT-reflection.png, OUT-depth.png, OUT-silhouettes.png) as
// one set, like render's image and stats: all of them or none.
#include <gtest/gtest.h>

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
