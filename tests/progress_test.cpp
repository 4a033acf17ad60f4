// The render's progress reporting: the ETA line and the one-off estimate for long renders.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "render/progress.h"

namespace ct {
namespace {

std::string readAll(std::FILE* f) {
  std::rewind(f);
  std::string s;
  char buf[512];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
  return s;
}

TEST(RenderProgress, EstimatesOnceAfterTwoPercentOfTilesWhenLong) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    // 400 tiles, 2 workers: the estimate waits for max(2 * 2, 400 / 50) = 8 tiles.
    RenderProgress p(false, true, 400, 2, ProgressTiming{1e9, 0.0}, f);
    for (int i = 0; i < 7; ++i) p.tilesDone(1);
    std::fflush(f);
    EXPECT_EQ(readAll(f), "");
    for (int i = 0; i < 20; ++i) p.tilesDone(1);
  }
  std::fflush(f);
  const std::string out = readAll(f);
  EXPECT_NE(out.find("this render will take about"), std::string::npos) << out;
  EXPECT_NE(out.find("first 8 of 400 tiles"), std::string::npos) << out;
  EXPECT_EQ(out.find("this render", out.find("this render") + 1), std::string::npos) << "printed twice: " << out;
  std::fclose(f);
}

TEST(RenderProgress, ShortRendersAndQuietRendersPrintNothing) {
  for (const bool estimate : {true, false}) {
    std::FILE* f = std::tmpfile();
    ASSERT_NE(f, nullptr);
    {
      RenderProgress p(false, estimate, 100, 1, ProgressTiming{1e9, estimate ? 1e9 : 0.0}, f);
      for (int i = 0; i < 100; ++i) p.tilesDone(1);
    }
    std::fflush(f);
    EXPECT_EQ(readAll(f), "");
    std::fclose(f);
  }
}

TEST(RenderProgress, LineShowsPercentAndEta) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    RenderProgress p(true, false, 4, 1, ProgressTiming{0.0, 1e9}, f);
    p.tilesDone(1);
  }
  std::fflush(f);
  const std::string out = readAll(f);
  EXPECT_NE(out.find("rendering  25.0%"), std::string::npos) << out;
  EXPECT_NE(out.find("ETA"), std::string::npos) << out;
  std::fclose(f);
}

}  // namespace
}  // namespace ct
