// Human-readable durations for progress lines and reports.
#pragma once

#include <string>

namespace ct {

/// "0:04:59" style h:mm:ss for seconds >= 3600, "4:59" for >= 60, else "12.3 s" (or "4.2 ms").
std::string formatDuration(double seconds);

}  // namespace ct
