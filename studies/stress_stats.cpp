#include "studies/stress_stats.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "eval/bootstrap.hpp"

namespace trajfuse::sim {

RateInterval wilson_interval(std::int64_t k, std::int64_t n, double z) {
  if (n <= 0) return {0.0, 0.0, 1.0};
  const double nn = static_cast<double>(n), kk = static_cast<double>(k);
  const double z2 = z * z;
  const double centre = (kk + z2 / 2.0) / (nn + z2);
  const double half = z * std::sqrt(kk * (nn - kk) / nn + z2 / 4.0) / (nn + z2);
  return {kk / nn, std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

Crossing rate_crossing(const std::vector<double>& rates, double threshold) {
  for (std::size_t i = 0; i < rates.size(); ++i) {
    if (rates[i] < threshold) continue;
    if (i == 0) return {0.0, "below"};
    // The curve rose from rates[i-1] < threshold to rates[i] >= threshold.
    const double f = (threshold - rates[i - 1]) / (rates[i] - rates[i - 1]);
    return {static_cast<double>(i - 1) + f, "none"};
  }
  return {static_cast<double>(rates.size()), "above"};
}

std::optional<double> position_value(const std::vector<double>& levels, double position) {
  if (levels.empty() || position < 0.0 || position > static_cast<double>(levels.size() - 1)) return std::nullopt;
  const auto i = static_cast<std::size_t>(std::floor(position));
  if (i + 1 >= levels.size()) return levels.back();
  const double f = position - static_cast<double>(i);
  return levels[i] + f * (levels[i + 1] - levels[i]);
}

namespace {

// The rates per level over the seeds `pick` (indices, with repeats).
std::vector<double> rates_of(const std::vector<std::vector<int>>& collided, const std::vector<std::size_t>& pick) {
  std::vector<double> rates;
  for (const auto& level : collided) {
    double sum = 0.0;
    for (std::size_t j : pick) sum += level[j];
    rates.push_back(pick.empty() ? 0.0 : sum / static_cast<double>(pick.size()));
  }
  return rates;
}

std::size_t seed_count(const std::vector<std::vector<int>>& collided) {
  return collided.empty() ? 0 : collided.front().size();
}

// Runs `f(pick)` on the full sample and on `resamples` seeded resamples of the
// seeds (the generator and index draw of eval/bootstrap.hpp).
template <class F>
std::vector<double> resampled(std::size_t n, int resamples, std::uint64_t seed, F f) {
  std::mt19937_64 rng(seed);
  std::vector<double> stats;
  std::vector<std::size_t> pick(n);
  for (int b = 0; b < resamples; ++b) {
    for (std::size_t i = 0; i < n; ++i) pick[i] = static_cast<std::size_t>(uniform_index(rng, n));
    stats.push_back(f(pick));
  }
  std::sort(stats.begin(), stats.end());
  return stats;
}

std::vector<std::size_t> all_seeds(std::size_t n) {
  std::vector<std::size_t> pick(n);
  for (std::size_t i = 0; i < n; ++i) pick[i] = i;
  return pick;
}

}  // namespace

CriticalDifficulty critical_difficulty(const std::vector<std::vector<int>>& collided, int resamples, std::uint64_t seed,
                                       double confidence) {
  CriticalDifficulty c;
  const std::size_t n = seed_count(collided);
  c.seeds = static_cast<int>(n);
  c.estimate = rate_crossing(rates_of(collided, all_seeds(n)));
  c.low = c.high = c.estimate.position;
  if (n == 0 || resamples < 1) return c;
  const auto stats = resampled(n, resamples, seed, [&](const auto& pick) { return rate_crossing(rates_of(collided, pick)).position; });
  c.low = sorted_quantile(stats, (1.0 - confidence) / 2.0);
  c.high = sorted_quantile(stats, (1.0 + confidence) / 2.0);
  return c;
}

std::optional<PairedCritical> paired_critical_difference(const std::vector<std::vector<int>>& a,
                                                         const std::vector<std::vector<int>>& b, int resamples,
                                                         std::uint64_t seed, double confidence) {
  const std::size_t n = seed_count(a);
  if (n == 0 || seed_count(b) != n || a.size() != b.size() || resamples < 1) return std::nullopt;
  auto diff = [&](const std::vector<std::size_t>& pick) {
    return rate_crossing(rates_of(a, pick)).position - rate_crossing(rates_of(b, pick)).position;
  };
  PairedCritical d;
  d.estimate = diff(all_seeds(n));
  const auto stats = resampled(n, resamples, seed, diff);
  d.low = sorted_quantile(stats, (1.0 - confidence) / 2.0);
  d.high = sorted_quantile(stats, (1.0 + confidence) / 2.0);
  return d;
}

std::string critical_verdict(const PairedCritical& d) {
  if (d.low > 0.0) return "better";
  if (d.high < 0.0) return "worse";
  return "no difference";
}

}  // namespace trajfuse::sim
