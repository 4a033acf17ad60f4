// Stratified and low-discrepancy point sets in [0,1)^d for the distributed-ray-tracing baseline:
// jittered grids, 1-D jittered strata and an Owen-scrambled Sobol (0,2)-sequence.
// All routines are deterministic functions of (n, seed) and allocate nothing.
#pragma once

#include <cstdint>

#include "core/math.h"

namespace ct {

/// n points in [0,1)^2, stratified, deterministic for (n, seed), written to out[0..n). n >= 0. No allocation.
/// When n = 4^j: the Owen-scrambled Sobol (0,2j,2)-net, which holds exactly one point in each cell of the
/// k x k grid (k = 2^j) and in every other elementary interval of volume 1/n. When n = k*k otherwise: a jittered
/// k x k grid, point i in cell (i % k, i / k) (row-major). Otherwise the first n points of the Owen-scrambled Sobol
/// (0,2)-sequence (sobolOwen2D), which holds the (0,m,2)-net property of its first 2^m points (m = floor(log2 n)).
void stratifiedPoints2D(int n, uint64_t seed, Vec2* out);

/// 1-D jittered strata: out[i] uniform in [i/n, (i+1)/n), i in [0, n). Deterministic for (n, seed).
void stratifiedPoints1D(int n, uint64_t seed, float* out);

/// Jittered k x k grid: out[i] uniform in cell (i % k, i / k) of the grid, i in [0, k*k). k >= 0.
void jitteredGrid2D(int k, uint64_t seed, Vec2* out);

/// Point `index` of the first two Sobol dimensions (van der Corput and the Pascal-matrix dimension, together a
/// (0,2)-sequence in base 2), each dimension Owen-scrambled (nested uniform scrambling) by a hash seeded from
/// `seed` (Laine & Karras 2011; Burley 2020, "Practical Hash-based Owen Scrambling"). Coordinates in [0,1),
/// quantized to 24 bits. The first 2^m points (and every aligned block of 2^m) form a (0,m,2)-net.
Vec2 sobolOwen2D(uint32_t index, uint64_t seed);

/// out[i] = sobolOwen2D(i, seed) for i in [0, n).
void sobolPoints2D(int n, uint64_t seed, Vec2* out);

/// Nested uniform scramble of a 32-bit fixed-point coordinate x (a fraction x / 2^32): bit j (counting from the
/// most significant) is flipped by a hash of the seed and the bits above it only, so every dyadic interval is
/// mapped onto a dyadic interval of the same length (the property that preserves nets).
uint32_t owenScramble(uint32_t x, uint32_t seed);

}  // namespace ct
