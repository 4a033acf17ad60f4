// Running the built `conetrace` binary from tests: a fresh temporary folder per test, captured output, exit code.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <set>
#include <string>
#include <vector>

namespace ct::test {

namespace fs = std::filesystem;

struct RunResult {
  int exitCode = -1;
  std::string out, err;
};

/// Single-quotes a string for the shell.
inline std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// A small scene that renders in milliseconds: a plane, a sphere, one sphere light, soft shadows by rays.
inline const char* kTinyScene = R"({
  "camera": {"eye": [0, 2, 5], "look_at": [0, 0.5, 0], "fov": 40},
  "image": {"width": 24, "height": 16},
  "render": {"spp": 2, "shadows": "rays", "shadow_samples": 4},
  "materials": {"white": {"diffuse": [0.8, 0.8, 0.8]}},
  "lights": [{"type": "sphere", "center": [1, 4, 1], "radius": 0.5, "radiance": [10, 10, 10]}],
  "objects": [
    {"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "white"},
    {"type": "sphere", "center": [0, 0.5, 0], "radius": 0.5, "material": "white"}
  ]
})";

/// A shell prefix for run(): a file-size limit of 512 bytes (ulimit -f counts 512-byte blocks) with SIGXFSZ ignored,
/// so that every write beyond it fails with EFBIG, as writes on a full disk fail with ENOSPC.
inline const std::string kSmallDisk = "trap '' XFSZ; ulimit -f 1; ";

/// Base fixture: m_dir is a fresh folder removed after the test; run() executes the binary.
class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    m_dir = fs::temp_directory_path() /
            ("conetrace_cli_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name());
    fs::remove_all(m_dir);
    fs::create_directories(m_dir);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(m_dir, ec);
  }
  std::string file(const std::string& name) const { return (m_dir / name).string(); }

  /// Writes an input of the test (a scene) into the test folder and returns its path; outputs() leaves it out.
  std::string writeScene(const std::string& name, const std::string& text) {
    m_inputs.insert(name);
    const std::string path = file(name);
    std::ofstream(path) << text;
    return path;
  }
  /// The sorted names in the test folder other than the inputs and the captured stderr: outputs and temporaries.
  std::vector<std::string> outputs() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(m_dir))
      if (const std::string n = e.path().filename().string(); n != "stderr.txt" && !m_inputs.count(n)) names.push_back(n);
    std::sort(names.begin(), names.end());
    return names;
  }

  /// Runs `conetrace <args>` (args already quoted), capturing stdout and stderr and the exit code. `shellPrefix`
  /// runs first in the same shell (e.g. "ulimit -f 1; "), which then execs the binary.
  RunResult run(const std::string& args, const std::string& shellPrefix = "") const {
    RunResult r;
    const std::string errFile = file("stderr.txt");
    const std::string cmd = (shellPrefix.empty() ? "" : shellPrefix + "exec ") + quoted(CONETRACE_BINARY) + " " + args + " 2>" + quoted(errFile);
    FILE* p = ::popen(cmd.c_str(), "r");
    if (!p) return r;
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
    const int status = ::pclose(p);
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::ifstream in(errFile);
    std::ostringstream ss;
    ss << in.rdbuf();
    r.err = ss.str();
    return r;
  }

  fs::path m_dir;
  std::set<std::string> m_inputs;
};

}  // namespace ct::test
