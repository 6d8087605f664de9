#pragma once
// The numbers of `trajfuse stress` (docs/stress.md): the collision rate of a
// (family, level, variant) with its Wilson 95 % interval, the critical
// difficulty of a variant (where its collision-rate curve crosses 50 %,
// interpolated linearly between levels) and a percentile bootstrap of it over
// seeds, paired between variants (every resample draws the same seeds for
// both, and for every level). Pure functions on counts: hand-checkable.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace trajfuse::sim {

struct RateInterval {
  double rate = 0.0, low = 0.0, high = 0.0;
};

// Wilson score interval of k successes in n trials at normal quantile z
// (1.959964 for 95 %): centre (k + z^2/2) / (n + z^2), half-width
// z sqrt(k (n - k) / n + z^2 / 4) / (n + z^2). n = 0 gives [0, 1].
RateInterval wilson_interval(std::int64_t k, std::int64_t n, double z = 1.959963984540054);

// Where a rate curve crosses `threshold`, in level positions 0..L-1 (levels
// ordered easy to hard): the first level whose rate is >= threshold, linearly
// interpolated from the level before it. Censored ends: a curve already at the
// threshold at the easiest level gives position 0 ("below": the variant fails
// from the start); one that never reaches it gives position L ("above": it
// survives every level).
struct Crossing {
  double position = 0.0;
  std::string censored = "none";  // none | below | above
};
Crossing rate_crossing(const std::vector<double>& rates, double threshold = 0.5);

// A position in level units: interpolated between the level values (position
// L, "above the hardest", has no value).
std::optional<double> position_value(const std::vector<double>& levels, double position);

// collided[level][seed]: 1 when that run had an ego collision (the seeds in
// the same order at every level). The critical position on all seeds and the
// percentile bootstrap over seeds.
struct CriticalDifficulty {
  Crossing estimate;
  double low = 0.0, high = 0.0;  // positions
  int seeds = 0;
};
CriticalDifficulty critical_difficulty(const std::vector<std::vector<int>>& collided, int resamples, std::uint64_t seed,
                                       double confidence);

// Variant a minus variant b in critical position, paired over seeds (same
// resampled seeds for both, at every level). nullopt without seeds.
struct PairedCritical {
  double estimate = 0.0, low = 0.0, high = 0.0;
};
std::optional<PairedCritical> paired_critical_difference(const std::vector<std::vector<int>>& a,
                                                         const std::vector<std::vector<int>>& b, int resamples,
                                                         std::uint64_t seed, double confidence);

// "a better", "a worse" or "no difference": whether the interval of a - b
// lies above 0, below 0 or covers it (a higher critical difficulty is better).
std::string critical_verdict(const PairedCritical& d);

}  // namespace trajfuse::sim
