#include "core/duration.h"

#include <fmt/core.h>

#include <cmath>

namespace ct {

std::string formatDuration(double seconds) {
  if (seconds >= 3600) {
    const long s = std::lround(seconds);
    return fmt::format("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60);
  }
  if (seconds >= 60) {
    const long s = std::lround(seconds);
    return fmt::format("{}:{:02}", s / 60, s % 60);
  }
  if (seconds >= 10) return fmt::format("{:.1f} s", seconds);
  if (seconds >= 0.1) return fmt::format("{:.2f} s", seconds);
  return fmt::format("{:.1f} ms", seconds * 1e3);
}

}  // namespace ct
