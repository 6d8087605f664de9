#include "eval/bootstrap.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace trajfuse {

std::optional<double> relative_improvement(std::span<const double> reference,
                                           std::span<const double> improved) {
  double ref = 0.0, imp = 0.0;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    ref += reference[i];
    imp += improved[i];
  }
  if (ref == 0.0) return std::nullopt;
  return 1.0 - imp / ref;
}

double sorted_quantile(std::span<const double> sorted, double q) {
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  const double frac = pos - static_cast<double>(lo);
  return sorted[lo] + frac * (sorted[hi] - sorted[lo]);
}

std::vector<std::optional<Interval>> bootstrap_relative_improvements(
    std::span<const ImprovementPair> pairs, int resamples, std::uint64_t seed, double confidence) {
  const std::size_t m = pairs.size();
  std::vector<std::optional<Interval>> out(m);
  if (m == 0 || pairs[0].reference.empty()) return out;
  const std::uint64_t n = pairs[0].reference.size();
  std::vector<bool> defined(m, true);
  for (std::size_t p = 0; p < m; ++p) {
    defined[p] = relative_improvement(pairs[p].reference, pairs[p].improved).has_value();
  }
  std::mt19937_64 rng(seed);
  std::vector<std::vector<double>> stats(m);
  for (auto& s : stats) s.reserve(static_cast<std::size_t>(resamples));
  std::vector<double> ref(m), imp(m);
  for (int b = 0; b < resamples; ++b) {
    std::fill(ref.begin(), ref.end(), 0.0);
    std::fill(imp.begin(), imp.end(), 0.0);
    for (std::uint64_t i = 0; i < n; ++i) {
      const std::size_t j = uniform_index(rng, n);
      for (std::size_t p = 0; p < m; ++p) {
        ref[p] += pairs[p].reference[j];
        imp[p] += pairs[p].improved[j];
      }
    }
    for (std::size_t p = 0; p < m; ++p) {
      if (ref[p] == 0.0) defined[p] = false;
      if (defined[p]) stats[p].push_back(1.0 - imp[p] / ref[p]);
    }
  }
  for (std::size_t p = 0; p < m; ++p) {
    if (!defined[p]) continue;
    std::sort(stats[p].begin(), stats[p].end());
    Interval iv;
    iv.estimate = *relative_improvement(pairs[p].reference, pairs[p].improved);
    iv.low = sorted_quantile(stats[p], (1.0 - confidence) / 2.0);
    iv.high = sorted_quantile(stats[p], (1.0 + confidence) / 2.0);
    out[p] = iv;
  }
  return out;
}

std::optional<Interval> bootstrap_relative_improvement(std::span<const double> reference,
                                                       std::span<const double> improved,
                                                       int resamples, std::uint64_t seed,
                                                       double confidence) {
  const ImprovementPair pair{reference, improved};
  return bootstrap_relative_improvements(std::span<const ImprovementPair>(&pair, 1), resamples,
                                         seed, confidence)[0];
}

}  // namespace trajfuse
