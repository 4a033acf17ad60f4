// The bench's derived figures as pure functions: equal-quality speed-up, log-log interpolation of a
// distributed-ray sweep at a given time, and the content hash that keys the reference cache.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/duration.h"

namespace ct {

/// One point of a distributed-ray sweep.
struct SweepPoint {
  int samples = 0;
  double seconds = 0;  ///< render time, > 0
  double rmse = 0;     ///< against the reference, >= 0
};

struct EqualQuality {
  double speedup = 0;           ///< t(cheapest run with rmse <= target) / t(cone)
  bool lowerBound = false;      ///< no run reached the target: speedup = t(slowest run) / t(cone), "more than"
  std::optional<int> samples;   ///< the run that reached it (empty for a lower bound)
};

/// Equal-quality speed-up of a run taking `seconds` with error `rmse` against a sweep: the time of the
/// cheapest sweep run whose RMSE is at or below `rmse`, divided by `seconds`. When none reaches it, the largest
/// sweep time divided by `seconds`, flagged as a lower bound. Throws std::invalid_argument for an empty sweep
/// or seconds <= 0.
EqualQuality equalQualitySpeedup(const std::vector<SweepPoint>& sweep, double seconds, double rmse);

/// The equal-quality speed-up between the two sweep runs that bracket `rmse`: in sample order, the first run whose
/// RMSE is at or below it and the run before it, whose RMSE is above it, with the time at which the RMSE falls to
/// `rmse` interpolated linearly in (log t, log rmse) between them (`speedup`). Unlike equalQualitySpeedup it does
/// not round up to the run that reaches the RMSE; where the RMSE falls with the samples, the run that misses it
/// gives a lower bound and the one that reaches it an upper one.
struct BracketedEqualQuality {
  double speedup = 0;  ///< interpolated time / seconds
  EqualQuality below;  ///< the run of fewer samples (RMSE above `rmse`): its time / seconds
  EqualQuality above;  ///< the run of more samples (RMSE at or below `rmse`): its time / seconds
};
/// Empty when no run reaches `rmse`, or the first that does has the fewest samples (none misses it). Runs with
/// seconds or RMSE <= 0 are left out. Throws std::invalid_argument for seconds <= 0.
std::optional<BracketedEqualQuality> bracketedEqualQuality(const std::vector<SweepPoint>& sweep, double seconds,
                                                           double rmse);

/// A sweep's time as a fixed cost plus a cost per sample, t = fixed + perSample n, fitted to its runs (samples and
/// seconds > 0) by least squares of the relative residuals (timing noise is relative, so the small runs pin the
/// fixed cost). Empty for fewer than two distinct sample counts, or where the fit gives a negative fixed cost or a
/// cost per sample <= 0 (the runs' timing noise exceeds what they tell apart).
struct AffineTime {
  double fixed = 0, perSample = 0;
};
std::optional<AffineTime> fitAffineTime(const std::vector<SweepPoint>& sweep);

/// The equal-quality figure of a noise model, for sweeps of an unbiased estimator (distributed rays) scored against
/// a reference of `referenceSamples` samples drawn from other random streams: a run of n samples has
/// E[rmse^2] = V (1/n + 1/referenceSamples), and a deterministic run with bias B (a cone) E[rmse^2] = B^2 +
/// V / referenceSamples. V comes from the sweep's run of most samples, B^2 from the cone's RMSE less the
/// reference's own noise; the rays then need n = V / B^2 samples, their time from fitAffineTime (proportional to n
/// from the largest run where it gives none). Unlike equalQualitySpeedup it neither rounds to a sweep point nor
/// counts the reference's noise as the cone's error.
inline constexpr double kNoiseModelTolerance = 0.15;
struct ModelEqualQuality {
  double speedup = 0;  ///< t(rays at n samples) / t(cone)
  double samples = 0;  ///< n
};
/// Empty when the sweep has fewer than two runs with samples, seconds and rmse > 0, when its two runs of most
/// samples give V apart by more than kNoiseModelTolerance (its error is not noise falling as 1/n), or when the
/// cone's RMSE is within the reference's own noise (B^2 <= 0: the reference cannot tell the cone's error). Throws
/// std::invalid_argument for seconds <= 0 or referenceSamples <= 0.
std::optional<ModelEqualQuality> noiseModelSpeedup(const std::vector<SweepPoint>& sweep, double seconds, double rmse,
                                                   int referenceSamples);

struct Interpolated {
  double value = 0;
  bool extrapolated = false;  ///< `at` lay outside the sweep's time range: the end segment was extended
};

/// The sweep's RMSE at time `at`, interpolated linearly in (log t, log rmse) between the two sweep points
/// around `at` (sorted by time); outside the range the nearest end segment is extended (flagged). A single
/// point gives its own RMSE. Points with seconds <= 0 or rmse <= 0 are ignored (log undefined); if none is
/// left, returns 0. Throws std::invalid_argument for at <= 0.
Interpolated rmseAtTime(const std::vector<SweepPoint>& sweep, double at);

/// The ray count whose time would be `at`, interpolated log-log in (seconds, samples) as rmseAtTime, rounded
/// and clamped to [1, maxSamples]. Throws std::invalid_argument for an empty sweep or at <= 0.
int samplesAtTime(const std::vector<SweepPoint>& sweep, double at, int maxSamples);

/// 64-bit FNV-1a of `bytes`, continuing from `h` (start with kFnvOffset). Order-sensitive.
inline constexpr uint64_t kFnvOffset = 14695981039346656037ull;
uint64_t fnv1a64(const std::string& bytes, uint64_t h = kFnvOffset);

/// Least-squares slope of y against x (at least two distinct x): the exponent of a power law fitted in log-log.
double leastSquaresSlope(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace ct
