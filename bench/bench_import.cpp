// nuScenes import cost on a scaled synthetic fixture in the devkit's layout
// (tests/formats/nuscenes_fixture.*): read + validate tables, build tracks, and
// windows. Reports annotations/s and the process's peak RSS so that the
// v1.0-trainval cost (about 1.17 M annotations, 2.6 M sample_data and ego_pose
// records) can be extrapolated (bench/README.import.md).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <filesystem>

#include "formats/nuscenes_agents.hpp"
#include "formats/nuscenes_reader.hpp"
#include "formats/windows.hpp"
// The fixture writer is a test helper; the benchmark compiles it in directly
// so that the two share one writer of the table layout.
#include "tests/formats/nuscenes_fixture.cpp"  // NOLINT(bugprone-suspicious-include)

namespace {

std::string fixture_root(int scenes, int agents) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("trajfuse_bench_nuscenes_" + std::to_string(scenes) + "x" + std::to_string(agents));
  if (!std::filesystem::exists(dir / "v1.0-bench" / "sample_annotation.json")) {
    trajfuse::test::scaled_nuscenes_fixture(scenes, agents).write(dir.string(), "v1.0-bench");
  }
  return dir.string();
}

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

void BM_ReadNuScenesTables(benchmark::State& state) {
  const std::string root = fixture_root(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const trajfuse::NuScenesImportConfig config;
  std::size_t annotations = 0;
  for (auto _ : state) {
    const auto data = trajfuse::read_nuscenes(root, "v1.0-bench", config);
    annotations = data.annotations.size();
    benchmark::DoNotOptimize(annotations);
  }
  state.counters["annotations"] = static_cast<double>(annotations);
  state.counters["annotations_per_s"] =
      benchmark::Counter(static_cast<double>(annotations), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["peak_rss_mb"] = peak_rss_mb();
}
BENCHMARK(BM_ReadNuScenesTables)->Args({50, 40})->Args({200, 40})->Unit(benchmark::kMillisecond);

void BM_ImportNuScenesToSamples(benchmark::State& state) {
  const std::string root = fixture_root(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const trajfuse::NuScenesImportConfig config;
  std::size_t samples = 0;
  for (auto _ : state) {
    const auto data = trajfuse::read_nuscenes(root, "v1.0-bench", config);
    const auto tracks = trajfuse::build_nuscenes_tracks(data, std::vector<bool>(data.scenes.size(), true), config);
    trajfuse::WindowContext ctx;
    ctx.ego_agent = config.ego_agent;
    samples = trajfuse::build_windows(tracks.tracks, trajfuse::WindowConfig{}, ctx, [](const trajfuse::Sample&) {}).samples;
  }
  state.counters["samples"] = static_cast<double>(samples);
  state.counters["peak_rss_mb"] = peak_rss_mb();
}
BENCHMARK(BM_ImportNuScenesToSamples)->Args({200, 40})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
