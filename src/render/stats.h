// Counters a render keeps per thread and sums at the end.
#pragma once

#include <cstdint>

namespace ct {

struct RenderCounters {
  uint64_t primaryRays = 0;
  uint64_t shadowRays = 0;
  uint64_t reflectionRays = 0;
  uint64_t cones = 0;          ///< shadow and reflection cones traced
  uint64_t conePrimitives = 0; ///< primitives drawn into cone buffers

  RenderCounters& operator+=(const RenderCounters& o) {
    primaryRays += o.primaryRays;
    shadowRays += o.shadowRays;
    reflectionRays += o.reflectionRays;
    cones += o.cones;
    conePrimitives += o.conePrimitives;
    return *this;
  }
};

}  // namespace ct
