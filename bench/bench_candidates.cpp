// EKF candidate generation cost (issue 2 target: <= 2 us per agent, one core).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "predictor/mode_candidates.hpp"

namespace {

using trajfuse::Point2;

// Varied, realistic histories: speeds 0-30 m/s, braking/accelerating/turning, some noise.
std::vector<std::vector<Point2>> make_histories(int n) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.2);
  std::vector<std::vector<Point2>> out(n);
  for (auto& h : out) {
    double theta = u(rng) * 6.28, v = u(rng) * 30.0;
    const double a = (u(rng) * 2 - 1) * 4.0, omega = (u(rng) * 2 - 1) * 0.5;
    Point2 p(u(rng) * 100, u(rng) * 100);
    for (int i = 0; i < 8; ++i) {
      h.push_back(p + Point2(noise(rng), noise(rng)));
      p += Point2(std::cos(theta), std::sin(theta)) * v * 0.5;
      v = std::max(0.0, v + a * 0.5);
      theta += omega * 0.5;
    }
  }
  return out;
}

void BM_CandidatesOneAgent(benchmark::State& state) {
  const trajfuse::CandidateGenerator gen{trajfuse::PredictorConfig{}};
  const auto histories = make_histories(64);
  trajfuse::CandidateSet set;
  std::size_t i = 0;
  for (auto _ : state) {
    gen.generate(histories[i++ & 63], set);
    benchmark::DoNotOptimize(set.mode_probs.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CandidatesOneAgent);

void BM_CandidatesBatch10k(benchmark::State& state) {
  const trajfuse::CandidateGenerator gen{trajfuse::PredictorConfig{}};
  const auto histories = make_histories(10000);
  std::vector<trajfuse::CandidateSet> out(histories.size());
  for (auto _ : state) {
    for (std::size_t i = 0; i < histories.size(); ++i) gen.generate(histories[i], out[i]);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(histories.size()));
  state.counters["us_per_agent"] = benchmark::Counter(
      static_cast<double>(state.iterations() * histories.size()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert, benchmark::Counter::kIs1000);
}
BENCHMARK(BM_CandidatesBatch10k)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
