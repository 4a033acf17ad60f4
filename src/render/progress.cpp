#include "render/progress.h"

#include <fmt/core.h>

#include <algorithm>

#include "core/duration.h"

namespace ct {

RenderProgress::RenderProgress(bool line, bool estimate, int totalTiles, int workers, ProgressTiming timing,
                               std::FILE* out)
    : m_line(line),
      m_estimate(estimate),
      m_total(std::max(1, totalTiles)),
      // Tiles are dealt in a scattered order (TileRenderer), so the first 2 % sample the whole image; at least two
      // per worker so that every thread has finished one.
      m_estimateAfter(std::max(2 * std::max(1, workers), (totalTiles + 49) / 50)),
      m_timing(timing),
      m_out(out),
      m_start(SteadyClock::now()) {}

RenderProgress::~RenderProgress() {
  if (m_printed) fmt::print(m_out, "\r{:60}\r", "");
}

void RenderProgress::tilesDone(int n) {
  const int done = m_done += n;
  if (!m_line && !m_estimate) return;
  const double t = secondsSince(m_start);
  std::unique_lock lock(m_print, std::try_to_lock);
  if (!lock.owns_lock()) return;  // another worker is printing; the next tile will update
  maybeEstimate(done, t);
  maybeDrawLine(done, t);
}

void RenderProgress::maybeEstimate(int done, double t) {
  if (!m_estimate || m_estimated || done < m_estimateAfter || done >= m_total) return;
  m_estimated = true;
  const double total = t * m_total / done;
  if (total <= m_timing.longRenderSeconds) return;
  if (m_printed) fmt::print(m_out, "\r{:60}\r", "");
  fmt::print(m_out, "conetrace: this render will take about {} (estimated from the first {} of {} tiles)\n",
             formatDuration(total), done, m_total);
}

void RenderProgress::maybeDrawLine(int done, double t) {
  if (!m_line || t < m_timing.lineAfterSeconds) return;
  if (m_printed && t - m_lastPrint < 0.25 && done != m_total) return;
  m_lastPrint = t;
  const double eta = t * (m_total - done) / std::max(1, done);
  fmt::print(m_out, "\rrendering {:5.1f}%  {} elapsed, ETA {}   ", 100.0 * done / m_total, formatDuration(t),
             formatDuration(eta));
  m_printed = true;
}

}  // namespace ct
