// Per-pixel, per-sample random streams. Every stream is a pure function of (seed, pixel, sample, dimension), so an
// image does not depend on which thread rendered which tile.
#pragma once

#include <cstdint>

#include "core/math.h"
#include "core/rng.h"

namespace ct {

/// Dimension tags keep the streams of different uses decorrelated.
enum class SampleDim : uint32_t { Pixel = 1, Light = 2, Lobe = 3, GlossyLight = 4 };

class Sampler {
 public:
  Sampler(uint64_t seed, uint32_t px, uint32_t py, uint32_t sampleIndex)
      : m_base(hashWords(seed, (static_cast<uint64_t>(py) << 32) | px, sampleIndex)),
        m_pixelSeed(hashWords(seed, (static_cast<uint64_t>(py) << 32) | px)) {}

  /// Seed of a pixel-wide stream (shared by all samples of the pixel): for stratifying across pixel samples.
  uint64_t pixelSeed(SampleDim dim, uint64_t index = 0) const {
    return hashWords(m_pixelSeed, static_cast<uint64_t>(dim), index);
  }
  /// Seed of a per-sample stream for a dimension and an index (e.g. the light, the bounce).
  uint64_t streamSeed(SampleDim dim, uint64_t index = 0, uint64_t sub = 0) const {
    return hashWords(m_base, static_cast<uint64_t>(dim), index, sub);
  }

 private:
  uint64_t m_base;
  uint64_t m_pixelSeed;
};

}  // namespace ct
