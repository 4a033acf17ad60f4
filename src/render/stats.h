// Counters a render keeps per thread and sums at the end.
#pragma once

#include <cstdint>

namespace ct {

struct RenderCounters {
  uint64_t primaryRays = 0;
  uint64_t shadowRays = 0;
  uint64_t reflectionRays = 0;
  uint64_t cones = 0;          ///< shadow and reflection cones traced
  uint64_t shadowCones = 0;    ///< shadow cones whose buffer gave the estimate (not those that fell back to rays)
  uint64_t conePrimitives = 0; ///< primitives drawn into cone buffers
  uint64_t coneEdges = 0;      ///< silhouette edges drawn into shadow cone buffers
  uint64_t coneFallbacks = 0;  ///< triangles of silhouette meshes drawn as triangles (cut by the near/far plane)

  RenderCounters& operator+=(const RenderCounters& o) {
    primaryRays += o.primaryRays;
    shadowRays += o.shadowRays;
    reflectionRays += o.reflectionRays;
    cones += o.cones;
    shadowCones += o.shadowCones;
    conePrimitives += o.conePrimitives;
    coneEdges += o.coneEdges;
    coneFallbacks += o.coneFallbacks;
    return *this;
  }
};

}  // namespace ct
