// Wall time of one sweep of real `trajfuse simulate` jobs (highway, 10 s
// warm-up) with --jobs 1 and --jobs 2: 4 jobs of 150 s recorded, and 12 jobs
// of 50 s (the same simulated time in all). Target (issue 8): --jobs 2 close
// to twice as fast as --jobs 1 on this 2-core machine. The seeds' jobs differ
// in length (2.2-3.9 s for the 150 s ones), so with 4 jobs on 2 slots the
// last one often runs alone; 12 shorter jobs show the steady state.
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
    const auto write = [&](const std::string& name, const std::string& seeds, const std::string& duration) {
      std::ofstream(d / name) << "name: bench\nscenarios: {highway: " << TRAJFUSE_SOURCE_DIR
                              << "/scenarios/highway.yaml}\nseeds: [" << seeds << "]\n"
                              << "args: [--duration, \"" << duration << "\", --warmup, \"10\"]\n"
                              << "summary: {samples: counts.samples}\n";
    };
    write("bench4.yaml", "1, 2, 3, 4", "150");
    write("bench12.yaml", "1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12", "50");
    return d;
  }();
  return dir;
}

void run_sweep(const std::string& config, int jobs, const std::string& out) {
  fs::remove_all(out);
  const std::string cmd = std::string(TRAJFUSE_CLI) + " sweep --config " + (work_dir() / config).string() +
                          " --out " + out + " --jobs " + std::to_string(jobs) + " 2>/dev/null";
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error("sweep failed: " + cmd);
}

// range(0) = --jobs, range(1) = number of jobs in the sweep (4 or 12).
void BM_Sweep(benchmark::State& state) {
  const int jobs = static_cast<int>(state.range(0));
  const int n = static_cast<int>(state.range(1));
  const std::string config = "bench" + std::to_string(n) + ".yaml";
  static bool warmed = false;
  if (!warmed) {
    run_sweep("bench4.yaml", 1, (work_dir() / "warm").string());  // compiles the scenario once
    warmed = true;
  }
  for (auto _ : state) {
    run_sweep(config, jobs, (work_dir() / ("out-" + std::to_string(jobs) + "-" + std::to_string(n))).string());
  }
  state.counters["jobs_per_s"] = benchmark::Counter(n * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Sweep)->ArgsProduct({{1, 2}, {4, 12}})->ArgNames({"jobs", "n"})->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  fs::remove_all(work_dir());
  return 0;
}
