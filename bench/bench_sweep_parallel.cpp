// Wall time of one sweep of 4 real `trajfuse simulate` jobs (highway, 40 s
// recorded after 10 s warm-up each) with --jobs 1 and --jobs 2. Target
// (issue 8): --jobs 2 close to twice as fast as --jobs 1 on this 2-core machine.
//
// Each iteration runs `trajfuse sweep` as a real process into a fresh folder
// (compiled scenarios come from the cache, warmed before timing). Run with
//   bench_sweep_parallel --benchmark_repetitions=3 --benchmark_enable_random_interleaving=true
// so that drift in the machine's load hits both settings alike.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace {

namespace fs = std::filesystem;

const fs::path& work_dir() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("trajfuse-bench-sweep-" + std::to_string(::getpid()));
    fs::create_directories(d);
    std::ofstream(d / "bench.yaml") << "name: bench\nscenarios: {highway: " << TRAJFUSE_SOURCE_DIR
                                    << "/scenarios/highway.yaml}\nseeds: [1, 2, 3, 4]\n"
                                       "args: [--duration, \"150\", --warmup, \"10\"]\n"
                                       "summary: {samples: counts.samples}\n";
    return d;
  }();
  return dir;
}

void run_sweep(int jobs, const std::string& out) {
  fs::remove_all(out);
  const std::string cmd = std::string(TRAJFUSE_CLI) + " sweep --config " + (work_dir() / "bench.yaml").string() +
                          " --out " + out + " --jobs " + std::to_string(jobs) + " 2>/dev/null";
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error("sweep failed: " + cmd);
}

void BM_Sweep4Jobs(benchmark::State& state) {
  const int jobs = static_cast<int>(state.range(0));
  static bool warmed = false;
  if (!warmed) {
    run_sweep(1, (work_dir() / "warm").string());  // compiles the scenario once
    warmed = true;
  }
  for (auto _ : state) run_sweep(jobs, (work_dir() / ("out-" + std::to_string(jobs))).string());
  state.counters["jobs_per_s"] = benchmark::Counter(4.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Sweep4Jobs)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  fs::remove_all(work_dir());
  return 0;
}
