// What a render tells the user while it runs: a rate-limited progress line with an ETA (on a terminal), and one
// estimate of the total time after the first tiles when the render will take longer than a minute.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>

namespace ct {

/// When the progress line starts and which renders count as long (tests shorten both).
struct ProgressTiming {
  double lineAfterSeconds = 1;
  double longRenderSeconds = 60;  ///< a render expected to take longer gets an estimate of its total time
};

class RenderProgress {
 public:
  /// `line`: draw the "rendering NN%" line (callers pass true for a terminal); `estimate`: print the long-render
  /// estimate (anywhere, also when stderr is a file). `workers` is the number of threads dealing the tiles.
  RenderProgress(bool line, bool estimate, int totalTiles, int workers, ProgressTiming timing = {},
                 std::FILE* out = stderr);
  ~RenderProgress();  ///< clears the progress line
  RenderProgress(const RenderProgress&) = delete;
  RenderProgress& operator=(const RenderProgress&) = delete;

  /// Thread-safe: `n` more tiles are finished.
  void tilesDone(int n);

 private:
  void maybeEstimate(int done, double t);
  void maybeDrawLine(int done, double t);

  bool m_line, m_estimate;
  int m_total, m_estimateAfter;
  ProgressTiming m_timing;
  std::FILE* m_out;
  std::chrono::steady_clock::time_point m_start;
  std::atomic<int> m_done{0};
  std::mutex m_print;
  double m_lastPrint = 0;
  bool m_printed = false, m_estimated = false;
};

}  // namespace ct
