// The statistics of a finished render as one JSON object: what `render --stats-json` writes and what the Python
// module returns as its stats dict.
#pragma once

#include <nlohmann/json.hpp>

#include "render/renderer.h"

namespace ct {

/// render_seconds, setup_seconds, the ray and cone counters, the image size, threads and every setting used
/// (`aov` is "color" or "visibility").
nlohmann::ordered_json renderStatsJson(const RenderSettings& rs, const RenderResult& result, Aov aov);

}  // namespace ct
