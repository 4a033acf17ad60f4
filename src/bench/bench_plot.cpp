// Log-log RMSE-against-time plots of the bench, drawn by gnuplot (pngcairo, else png). A missing or failing
// gnuplot is reported in the results, never an error.
#include <fmt/core.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "bench/bench_report.h"
#include "io/atomic_file.h"

namespace ct {
namespace {

namespace fs = std::filesystem;

/// Single-quoted for /bin/sh.
std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// Double-quoted for gnuplot (backslash and quote escaped).
std::string gnuplotQuote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

bool runQuiet(const std::string& command) { return std::system((command + " >/dev/null 2>&1").c_str()) == 0; }

/// The gnuplot terminal to use: pngcairo when gnuplot has it, else png; empty when gnuplot does not run.
std::string pickTerminal(const std::string& gnuplot) {
  if (!runQuiet(shellQuote(gnuplot) + " -e " + shellQuote("set terminal pngcairo"))) {
    if (!runQuiet(shellQuote(gnuplot) + " -e " + shellQuote("set terminal png"))) return "";
    return "png";
  }
  return "pngcairo";
}

}  // namespace

void writePlots(BenchResults& results) {
  const BenchConfig& c = results.config;
  if (results.summaries.empty()) return;
  const std::string terminal = pickTerminal(c.gnuplot);
  if (terminal.empty()) {
    results.plotNote = fmt::format("gnuplot ('{}') was not found or does not run: the RMSE-time plots were skipped "
                                   "(install the Debian package gnuplot-nox).",
                                   c.gnuplot);
    return;
  }
  const fs::path dir = fs::path(c.outDir) / "plots";
  std::error_code ec;
  fs::create_directories(dir, ec);
  for (SceneSummary& s : results.summaries) {
    // Data: one file per series, "seconds rmse label".
    std::ostringstream rays, cones, hard;
    for (const BenchRun& r : results.runs) {
      if (r.scene != s.scene || r.group != "paper" || !(r.seconds > 0) || !(r.rmse > 0)) continue;
      if (r.mode == "rays") rays << fmt::format("{:.9g} {:.9g} {}\n", r.seconds, r.rmse, *r.samples);
      if (r.buffer) cones << fmt::format("{:.9g} {:.9g} B{}\n", r.seconds, r.rmse, *r.buffer);
      if (r.mode == "hard") hard << fmt::format("{:.9g} {:.9g} hard\n", r.seconds, r.rmse);
    }
    const std::string base = (dir / s.scene).string();
    try {
      writeTextFileAtomically(base + "-rays.dat", rays.str());
      writeTextFileAtomically(base + "-cone.dat", cones.str());
      writeTextFileAtomically(base + "-hard.dat", hard.str());
      const std::string png = s.scene + "-rmse-time.png";
      const bool glossy = s.info.kind == BenchKind::Glossy;
      std::ostringstream gp;
      gp << "set terminal " << terminal << " size 720,480\n";
      gp << "set output " << gnuplotQuote((fs::path(c.outDir) / png).string()) << "\n";
      gp << "set logscale xy\nset grid\nset key top right\n";
      gp << "set title " << gnuplotQuote(fmt::format("{} ({}): RMSE against render time", s.scene, s.info.figure))
         << "\n";
      gp << "set xlabel \"render seconds (setup excluded)\"\nset ylabel \"RMSE vs reference\"\n";
      std::string plot = fmt::format(
          "plot {0} using 1:2 with linespoints lw 2 pt 7 title {1}, {0} using 1:2:3 with labels offset 1,0.6 "
          "font \",8\" notitle",
          gnuplotQuote(base + "-rays.dat"),
          gnuplotQuote(glossy ? "distributed rays (glossy samples)" : "distributed rays (shadow samples)"));
      if (!cones.str().empty())
        plot += fmt::format(", {0} using 1:2 with points pt 5 ps 1.5 title {1}, {0} using 1:2:3 with labels offset "
                            "1,-0.8 font \",8\" notitle",
                            gnuplotQuote(base + "-cone.dat"),
                            gnuplotQuote(s.coneNote.empty() ? "cone tracing (buffer)" : "stand-in: cone shadows + ray reflections"));
      if (!hard.str().empty())
        plot += fmt::format(", {} using 1:2 with points pt 9 ps 1.5 title {}", gnuplotQuote(base + "-hard.dat"),
                            gnuplotQuote(glossy ? "hard shadows + mirror" : "hard shadows"));
      gp << plot << "\n";
      writeTextFileAtomically(base + ".gp", gp.str());
      if (runQuiet(shellQuote(c.gnuplot) + " " + shellQuote(base + ".gp")) && fs::exists(fs::path(c.outDir) / png))
        s.plotImage = png;
      else
        results.plotNote += fmt::format("gnuplot failed for {} (script: plots/{}.gp). ", s.scene, s.scene);
    } catch (const std::exception& e) {
      results.plotNote += fmt::format("plot for {} skipped: {}. ", s.scene, e.what());
    }
  }
}

}  // namespace ct
