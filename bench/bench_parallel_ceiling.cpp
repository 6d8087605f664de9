// What two processes at once can gain on this machine at all: the ceiling
// for `trajfuse sweep --jobs 2` (issue #8 asks for close to 2x over --jobs 1).
// Each benchmark runs the same fixed workload in 1 or 2 forked processes at
// once and reports the wall time; the speed-up of two processes is
// 2 x time(1) / time(2). Two workloads bracket what a sweep job does:
//   compute  a dependent integer multiply chain (no memory traffic);
//   memory   a random walk over a 256 MiB permutation (every step a cache and
//            TLB miss: what SUMO's pointer-heavy network and vehicle
//            structures and the samples' JSON trees do, in the extreme).
// Run on an otherwise idle machine:
//   bench_parallel_ceiling --benchmark_repetitions=3 --benchmark_enable_random_interleaving=true
#include <benchmark/benchmark.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

namespace {

std::uint64_t compute_work() {
  std::uint64_t x = 1;
  for (std::uint64_t i = 0; i < 400'000'000ULL; ++i) x = x * 6364136223846793005ULL + 1442695040888963407ULL;
  return x;
}

// A single cycle over n slots (Sattolo's shuffle), walked `steps` times.
const std::vector<std::uint32_t>& permutation() {
  static const std::vector<std::uint32_t> p = [] {
    const std::size_t n = (256u << 20) / sizeof(std::uint32_t);
    std::vector<std::uint32_t> v(n);
    std::iota(v.begin(), v.end(), 0u);
    std::mt19937_64 rng(7);
    for (std::size_t i = n - 1; i > 0; --i) std::swap(v[i], v[std::uniform_int_distribution<std::size_t>(0, i - 1)(rng)]);
    return v;
  }();
  return p;
}

std::uint64_t memory_work() {
  const auto& p = permutation();
  std::uint32_t at = 0;
  std::uint64_t sum = 0;
  for (int i = 0; i < 20'000'000; ++i) {
    at = p[at];
    sum += at;
  }
  return sum;
}

// Runs `work` in `processes` forked children at once and waits for all.
template <typename Work>
void run_in_processes(int processes, Work work) {
  std::vector<pid_t> pids;
  for (int i = 0; i < processes; ++i) {
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
      volatile std::uint64_t r = work();
      (void)r;
      ::_exit(0);
    }
    pids.push_back(pid);
  }
  for (pid_t pid : pids) {
    int status = 0;
    ::waitpid(pid, &status, 0);
  }
}

void BM_Compute(benchmark::State& state) {
  for (auto _ : state) run_in_processes(static_cast<int>(state.range(0)), compute_work);
}
void BM_Memory(benchmark::State& state) {
  (void)permutation();  // built once in the parent, shared copy-on-write by the children
  for (auto _ : state) run_in_processes(static_cast<int>(state.range(0)), memory_work);
}
BENCHMARK(BM_Compute)->Arg(1)->Arg(2)->ArgName("processes")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_Memory)->Arg(1)->Arg(2)->ArgName("processes")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
