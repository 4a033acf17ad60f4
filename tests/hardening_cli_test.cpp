// End-to-end regression tests of issue 12 (hardening) through `conetrace render`: outputs on a full disk, outputs
// that collide or are not regular files, signals during a render, bad mesh and scene files.
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <chrono>
#include <thread>

#include "cli_support.h"

using namespace ct::test;

extern char** environ;

namespace {

using HardeningCli = CliTest;

}  // namespace

// PNG on a full disk: stb ignored write errors, and a truncated PNG was renamed into place with exit 0.
TEST_F(HardeningCli, FullDiskGivesExit1AndNoOutput) {
  for (const char* name : {"out.png", "out.exr"}) {
    SCOPED_TRACE(name);
    const std::string args = "render " + quoted(writeScene("scene.json", kTinyScene)) + " -q --width 64 --height 48 -o " + quoted(file(name));
    const RunResult r = run(args, kSmallDisk);
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_NE(r.err.find("cannot write '" + file(name) + "': File too large"), std::string::npos) << r.err;
    EXPECT_EQ(outputs(), std::vector<std::string>{});
    // Without the limit the same command succeeds, and the file is larger than the limit (the test can fail).
    ASSERT_EQ(run(args).exitCode, 0);
    EXPECT_GT(fs::file_size(file(name)), 512u);
    fs::remove(file(name));
  }
}

// --stats-json failing on a full disk left the image behind (written first), with exit 1.
TEST_F(HardeningCli, FailingStatisticsLeaveNoImage) {
  const std::string args = "render " + quoted(writeScene("scene.json", kTinyScene)) + " -q --width 4 --height 4 -o " + quoted(file("i.png")) +
                           " --stats-json " + quoted(file("s.json"));
  const RunResult r = run(args, kSmallDisk);
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_NE(r.err.find("cannot write '" + file("s.json") + "': File too large"), std::string::npos) << r.err;
  EXPECT_EQ(outputs(), std::vector<std::string>{});
  ASSERT_EQ(run(args).exitCode, 0);
  EXPECT_LT(fs::file_size(file("i.png")), 512u);  // the image alone fits: the statistics are what fails
  EXPECT_GT(fs::file_size(file("s.json")), 512u);
}

// `-o x.png --stats-json x.png`: the image was overwritten by the JSON, exit 0.
TEST_F(HardeningCli, ImageAndStatisticsOnTheSameFileAreRefused) {
  fs::create_directory(file("d"));
  const RunResult r = run("render " + quoted(writeScene("scene.json", kTinyScene)) + " -q -o " + quoted(file("x.png")) + " --stats-json " +
                          quoted(file("d/../x.png")));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("is the same file as the image"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(outputs(), std::vector<std::string>{"d"});
}

// A FIFO named *.png as the output was replaced by a regular file, exit 0.
TEST_F(HardeningCli, NonRegularOutputIsNotReplaced) {
  const std::string fifo = file("pipe.png");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const RunResult r = run("render " + quoted(writeScene("scene.json", kTinyScene)) + " -q -o " + quoted(fifo));
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("is not a regular file"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_fifo(fifo));
}

// SIGINT/SIGTERM during a render end it by the signal, leaving no output and no temporary file.
TEST_F(HardeningCli, SignalStopsARenderAndLeavesNothing) {
  const std::string sceneFile = writeScene("scene.json", kTinyScene);
  for (int sig : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(sig);
    // Far too long to finish (hours): the signal always arrives mid-render.
    std::vector<std::string> args = {CONETRACE_BINARY, "render", sceneFile, "-q", "-o", file("out.png"),
                                     "--stats-json", file("s.json"), "--width", "4096", "--height", "4096",
                                     "--spp", "256", "--threads", "2"};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    ASSERT_EQ(::posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ), 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    ASSERT_EQ(::kill(pid, sig), 0);
    int status = 0;
    pid_t done = 0;
    for (int i = 0; i < 600 && done == 0; ++i) {  // a generous bound (60 s), not a timing assertion
      done = ::waitpid(pid, &status, WNOHANG);
      if (done == 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    if (done == 0) ::kill(pid, SIGKILL), ::waitpid(pid, &status, 0);
    ASSERT_NE(done, 0) << "the render did not stop";
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << status;
    EXPECT_EQ(outputs(), std::vector<std::string>{});
  }
}

// A FIFO as the mesh (or /dev/zero as the scene) blocked forever.
TEST_F(HardeningCli, NonRegularSceneOrMeshFilesAreBadInput) {
  const RunResult zero = run("render /dev/zero -q -o " + quoted(file("z.png")));
  EXPECT_EQ(zero.exitCode, 2);
  EXPECT_NE(zero.err.find("/dev/zero: cannot open scene file: is not a regular file"), std::string::npos) << zero.err;
  ASSERT_EQ(::mkfifo(file("m.ply").c_str(), 0600), 0);
  std::ofstream(file("mesh.json")) << R"({"camera": {"eye": [0, 0, 3], "look_at": [0, 0, 0], "fov": 40},
    "image": {"width": 8, "height": 8}, "materials": {"m": {"diffuse": [1, 1, 1]}},
    "objects": [{"type": "mesh", "file": "m.ply", "material": "m"}]})";
  const RunResult fifo = run("render " + quoted(file("mesh.json")) + " -q -o " + quoted(file("f.png")));
  EXPECT_EQ(fifo.exitCode, 2);
  EXPECT_NE(fifo.err.find("objects[0].file: cannot read '" + file("m.ply") + "': is not a regular file"),
            std::string::npos) << fifo.err;
  EXPECT_FALSE(fs::exists(file("f.png")));
}
