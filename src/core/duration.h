// Measuring and printing durations for progress lines and reports.
#pragma once

#include <chrono>
#include <string>

namespace ct {

using SteadyClock = std::chrono::steady_clock;

/// Seconds from `t0` until now on the steady clock.
inline double secondsSince(SteadyClock::time_point t0) {
  return std::chrono::duration<double>(SteadyClock::now() - t0).count();
}

/// "0:04:59" style h:mm:ss for seconds >= 3600, "4:59" for >= 60, else "12.3 s" (or "4.2 ms").
std::string formatDuration(double seconds);

}  // namespace ct
