#pragma once
// Random numbers for stressors, reproducible from the scenario seed on any
// standard library: std::mt19937_64's output sequence is fixed by the C++
// standard, and the conversions to uniform, Poisson and choices are our own
// (the std:: distributions are implementation-defined).
#include <cmath>
#include <cstdint>
#include <random>
#include <string_view>

#include "predictor/fnv1a.hpp"


namespace trajfuse::sim {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : gen_(seed) {}
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(gen_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform index in [0, n), n > 0.
  std::size_t index(std::size_t n) {
    return static_cast<std::size_t>(uniform() * static_cast<double>(n)) % n;
  }
  // Poisson count with mean `lambda` (Knuth's method; lambda is small here).
  int poisson(double lambda) {
    if (lambda <= 0) return 0;
    const double limit = std::exp(-lambda);
    int k = 0;
    for (double p = uniform(); p > limit; p *= uniform()) ++k;
    return k;
  }

 private:
  std::mt19937_64 gen_;
};

using trajfuse::mix64;  // predictor/fnv1a.hpp

// A number in [0, 1) fixed by (seed, salt, name): whether a vehicle belongs to
// a stressor's chosen share does not depend on when or in which order it is asked.
inline double stable_unit(std::uint64_t seed, std::string_view salt, std::string_view name) {
  const std::uint64_t h = mix64(seed ^ fnv1a64(name, fnv1a64(salt)));
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

}  // namespace trajfuse::sim
