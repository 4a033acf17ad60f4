// Deterministic random numbers: a PCG32 generator seeded by hashing (seed, pixel, sample, dimension),
// so every stream is independent of which thread draws it.
#pragma once

#include <cstdint>

namespace ct {

/// 64-bit finaliser of SplitMix64; a good avalanche hash for seeding.
constexpr uint64_t mix64(uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

/// Hash of several words, order-sensitive.
constexpr uint64_t hashWords(uint64_t a, uint64_t b = 0, uint64_t c = 0, uint64_t d = 0) {
  return mix64(mix64(mix64(mix64(a) ^ b) ^ c) ^ d);
}

/// PCG32 (O'Neill 2014), XSH-RR output.
class Rng {
 public:
  explicit Rng(uint64_t seed = 0, uint64_t stream = 0) { reseed(seed, stream); }

  void reseed(uint64_t seed, uint64_t stream = 0) {
    m_state = 0;
    m_inc = (stream << 1u) | 1u;
    nextU32();
    m_state += seed;
    nextU32();
  }

  uint32_t nextU32() {
    const uint64_t old = m_state;
    m_state = old * 6364136223846793005ull + m_inc;
    const auto xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
    const auto rot = static_cast<uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((~rot + 1u) & 31u));
  }

  /// Uniform in [0, 1), never 1.
  float nextFloat() { return static_cast<float>(nextU32() >> 8) * 0x1p-24f; }
  /// Uniform in [0, 1) with 53 bits.
  double nextDouble() {
    const uint64_t hi = nextU32() >> 5, lo = nextU32() >> 6;
    return static_cast<double>((hi << 26) | lo) * 0x1p-53;
  }

 private:
  uint64_t m_state = 0;
  uint64_t m_inc = 1;
};

}  // namespace ct
