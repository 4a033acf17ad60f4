// The bench's outputs: target checks, results.json, report.md and the gnuplot RMSE-time plots.
#pragma once

#include <string>
#include <vector>

#include "bench/bench.h"

namespace ct {

/// Issue 6's targets (paper scenes only) and issue 9's (the scaling row), with the measured value and "met",
/// "missed", "lower bound below target" or "not measured". Empty for the lights suite.
std::vector<TargetCheck> evaluateTargets(const BenchResults& results);

/// The figures of the headline cone run of a summary (buffer == headline, else the last one); null if none.
const ConeFigures* headlineFigures(const SceneSummary& s, int headlineBuffer);

/// "23.1x" or "more than 5.2x".
std::string speedupText(const ConeFigures& f);

/// A log-log RMSE-time plot per scene (gnuplot, PNG), named in SceneSummary::plotImage. When gnuplot is
/// missing or fails, no plot is made and results.plotNote says why; never throws for that.
void writePlots(BenchResults& results);

/// results.json: settings, one record per run, the per-scene `summary`, scaling, targets, skipped runs.
void writeResultsJson(const BenchResults& results, const std::string& path);

/// report.md: the paper-style table, targets, pictures and per-run tables.
void writeReport(const BenchResults& results, const std::string& path);

}  // namespace ct
