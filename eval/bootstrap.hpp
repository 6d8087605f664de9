#pragma once
// Percentile bootstrap of the relative improvement of one error over another,
// 1 - mean(improved) / mean(reference), resampling samples with replacement.
// Deterministic from the seed on every platform: std::mt19937_64 is fully
// specified by the standard, and indices are drawn by rejection sampling
// instead of std::uniform_int_distribution (whose algorithm is not specified).
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace trajfuse {

struct Interval {
  double estimate = 0.0;  // on the full sample
  double low = 0.0;       // percentile (1 - confidence) / 2 of the resampled statistic
  double high = 0.0;      // percentile (1 + confidence) / 2
};

// 1 - sum(improved) / sum(reference); nullopt when sum(reference) == 0.
std::optional<double> relative_improvement(std::span<const double> reference,
                                           std::span<const double> improved);

// Empty reference, or a resample whose reference sum is zero, gives nullopt
// (the statistic is undefined there). Percentiles interpolate linearly between
// order statistics at position q (B - 1), numpy's default.
std::optional<Interval> bootstrap_relative_improvement(std::span<const double> reference,
                                                       std::span<const double> improved,
                                                       int resamples, std::uint64_t seed,
                                                       double confidence);

// Several statistics over the same samples, all from the same resampled
// indices (one draw serves every pair, so ADE and FDE intervals come from
// the same resamples). Every span must have the same length.
struct ImprovementPair {
  std::span<const double> reference;
  std::span<const double> improved;
};
std::vector<std::optional<Interval>> bootstrap_relative_improvements(
    std::span<const ImprovementPair> pairs, int resamples, std::uint64_t seed, double confidence);

// Uniform index in [0, n) from a 64-bit generator (n >= 1): Lemire's
// multiply-and-shift with rejection, exact and almost always division-free
// (a 64-bit division per draw cost more than the rest of the bootstrap).
template <class Rng>
std::uint64_t uniform_index(Rng& rng, std::uint64_t n) {
  __extension__ using u128 = unsigned __int128;
  u128 m = static_cast<u128>(rng()) * n;
  auto low = static_cast<std::uint64_t>(m);
  if (low < n) {
    const std::uint64_t threshold = (0 - n) % n;  // 2^64 mod n
    while (low < threshold) {
      m = static_cast<u128>(rng()) * n;
      low = static_cast<std::uint64_t>(m);
    }
  }
  return static_cast<std::uint64_t>(m >> 64);
}

// Linear-interpolation quantile of sorted values (numpy's default "linear").
double sorted_quantile(std::span<const double> sorted, double q);

}  // namespace trajfuse
