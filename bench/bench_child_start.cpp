// What starting a child run costs: a real `trajfuse closed-loop` study of 8
// short runs (stress_lead_brake, seeds 1..4, cv and ekf_mean, 25 s, one at a
// time) whose runs are forks of the study process (the default,
// common/process.hpp) or exec'd trajfuse processes (TRAJFUSE_CHILD_EXEC=1);
// and, for scale, one bare `trajfuse --version` (loading the binary and
// libsumo's 223 shared libraries, nothing else). Counters: CPU seconds of all
// child processes (user + system, getrusage RUSAGE_CHILDREN) per run. Run with
//   bench_child_start --benchmark_repetitions=3 --benchmark_enable_random_interleaving=true
// so that drift in the machine's load hits both modes alike.
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace {

namespace fs = std::filesystem;

constexpr int kRuns = 8;  // seeds 1..4 x {cv, ekf_mean}

const fs::path& work_dir() {
  static const fs::path dir = fs::temp_directory_path() / ("trajfuse-bench-child-" + std::to_string(::getpid()));
  return dir;
}

double children_cpu_seconds() {
  rusage u{};
  ::getrusage(RUSAGE_CHILDREN, &u);
  const auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) * 1e-6; };
  return s(u.ru_utime) + s(u.ru_stime);
}

void run(const std::string& command) {
  if (std::system(command.c_str()) != 0) throw std::runtime_error("failed: " + command);
}

std::string study(bool exec, const fs::path& out) {
  return std::string(exec ? "TRAJFUSE_CHILD_EXEC=1 " : "") + TRAJFUSE_CLI + " closed-loop --scenario " +
         TRAJFUSE_SOURCE_DIR + "/scenarios/stress_lead_brake.yaml --seeds 1..4 --predictor cv,ekf_mean" +
         " --duration 25 --jobs 1 --quiet --cache-dir " + (work_dir() / "cache").string() + " --out " + out.string() +
         " > /dev/null";
}

// range(0): 0 forked runs, 1 exec'd runs.
void BM_ClosedLoopStudyRuns(benchmark::State& state) {
  const bool exec = state.range(0) == 1;
  const fs::path out = work_dir() / (exec ? "exec" : "forked");
  static bool warmed = false;
  if (!warmed) {
    run(study(false, work_dir() / "warm"));  // compiles the scenario into the cache once
    warmed = true;
  }
  double cpu = 0.0;
  for (auto _ : state) {
    fs::remove_all(out);
    const double before = children_cpu_seconds();
    run(study(exec, out));
    cpu += children_cpu_seconds() - before;
  }
  state.SetLabel(exec ? "exec" : "forked");
  state.counters["cpu_s_per_run"] = cpu / static_cast<double>(state.iterations() * kRuns);
  state.counters["runs_per_s"] = benchmark::Counter(static_cast<double>(state.iterations() * kRuns),
                                                    benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ClosedLoopStudyRuns)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

void BM_TrajfuseVersion(benchmark::State& state) {
  double cpu = 0.0;
  for (auto _ : state) {
    const double before = children_cpu_seconds();
    run(std::string(TRAJFUSE_CLI) + " --version > /dev/null");
    cpu += children_cpu_seconds() - before;
  }
  state.counters["cpu_s"] = cpu / static_cast<double>(state.iterations());
}
BENCHMARK(BM_TrajfuseVersion)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
