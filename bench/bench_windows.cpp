// Window building at city scale (issue 19): N vehicles on a 1 km x 1 km
// grid of streets for 60 s at 2 Hz, no map, against the same windows
// written as JSONL text. The neighbour search is what grows with N: with
// the grid index the cost per sample should stay flat as N grows.
#include <benchmark/benchmark.h>

#include <time.h>

#include <cmath>

#include "formats/windows.hpp"
#include "predictor/json_io.hpp"
#include "predictor/sample_json.hpp"

namespace {

trajfuse::TrackSet city_tracks(int vehicles) {
  trajfuse::TrackSet tracks;
  for (int v = 0; v < vehicles; ++v) {
    trajfuse::Track tr;
    tr.source = "bench";
    tr.scene = "city";
    tr.agent = "v" + std::to_string(100000 + v);
    // Street v % 20, going east or north, spread along it by the vehicle index.
    const double street = 50.0 * (v % 20), offset = 997.0 * v / vehicles;
    const bool east = (v / 20) % 2 == 0;
    for (int k = 0; k < 120; ++k) {
      trajfuse::TrackPoint p;
      p.t_ms = 500 * k;
      const double s = std::fmod(offset + 6.0 * k, 1000.0);
      p.x = east ? s : street;
      p.y = east ? street : s;
      p.heading = east ? 0.0 : 1.5707963267948966;
      p.speed = 12.0;
      p.length = 4.5;
      p.width = 1.8;
      tr.points.push_back(p);
    }
    tracks.push_back(std::move(tr));
  }
  return tracks;
}

void BM_BuildWindows(benchmark::State& state) {
  const auto tracks = city_tracks(static_cast<int>(state.range(0)));
  std::size_t samples = 0, neighbours = 0;
  for (auto _ : state) {
    samples = neighbours = 0;
    trajfuse::build_windows(tracks, {}, {}, [&](const trajfuse::Sample& s) {
      ++samples;
      neighbours += s.neighbors.size();
    });
  }
  state.counters["samples"] = static_cast<double>(samples);
  state.counters["neighbours_per_sample"] = static_cast<double>(neighbours) / static_cast<double>(samples);
  state.counters["per_sample"] = benchmark::Counter(static_cast<double>(samples) * static_cast<double>(state.iterations()),
                                                    benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_BuildWindows)->Arg(200)->Arg(800)->Arg(3200)->Unit(benchmark::kMillisecond);

void BM_BuildWindowsAndJsonl(benchmark::State& state) {
  const auto tracks = city_tracks(static_cast<int>(state.range(0)));
  std::size_t samples = 0, bytes = 0;
  for (auto _ : state) {
    samples = bytes = 0;
    trajfuse::build_windows(tracks, {}, {}, [&](const trajfuse::Sample& s) {
      ++samples;
      bytes += trajfuse::dump_json(trajfuse::sample_to_json(s)).size() + 1;
    });
  }
  state.counters["bytes_per_sample"] = static_cast<double>(bytes) / static_cast<double>(samples);
  state.counters["per_sample"] = benchmark::Counter(static_cast<double>(samples) * static_cast<double>(state.iterations()),
                                                    benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_BuildWindowsAndJsonl)->Arg(800)->Unit(benchmark::kMillisecond);

// The serialiser alone (issue 19): the windows of 800 vehicles, each given
// four lane centrelines of 15 points as on a city map (city_tracks has no
// map), turned into JSON text by the tree path (sample_to_json + dump_json)
// and by the direct one (predictor/sample_json.hpp). BM_SerialiseTreeVsDirect
// times both in every iteration, so the ratio is of one moment of a shared
// machine.
const std::vector<trajfuse::Sample>& serialiser_samples() {
  static const std::vector<trajfuse::Sample> samples = [] {
    std::vector<trajfuse::Sample> out;
    trajfuse::build_windows(city_tracks(800), {}, {}, [&](const trajfuse::Sample& s) {
      if (out.size() >= 20000) return;
      trajfuse::Sample x = s;
      for (int lane = 0; lane < 4; ++lane) {
        trajfuse::LaneCenterline c{x.agent + "_" + std::to_string(lane), {}};
        for (int k = 0; k < 15; ++k) c.points.emplace_back(x.history.back().x() + 2.0 * k / 3.0, x.t * 0.7 + lane * 3.2);
        x.map.push_back(std::move(c));
      }
      out.push_back(std::move(x));
    });
    return out;
  }();
  return samples;
}

std::size_t serialise_tree(const std::vector<trajfuse::Sample>& samples) {
  std::size_t bytes = 0;
  for (const auto& s : samples) bytes += trajfuse::dump_json(trajfuse::sample_to_json(s)).size() + 1;
  return bytes;
}

std::size_t serialise_direct(const std::vector<trajfuse::Sample>& samples, std::string& line) {
  std::size_t bytes = 0;
  for (const auto& s : samples) {
    line.clear();
    trajfuse::append_sample_json(line, s);
    line.push_back('\n');
    bytes += line.size();
  }
  return bytes;
}

void per_sample_counters(benchmark::State& state, std::size_t samples, std::size_t bytes) {
  state.counters["bytes_per_sample"] = static_cast<double>(bytes) / static_cast<double>(samples);
  state.counters["per_sample"] = benchmark::Counter(static_cast<double>(samples) * static_cast<double>(state.iterations()),
                                                    benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_SerialiseTree(benchmark::State& state) {
  const auto& samples = serialiser_samples();
  std::size_t bytes = 0;
  for (auto _ : state) benchmark::DoNotOptimize(bytes = serialise_tree(samples));
  per_sample_counters(state, samples.size(), bytes);
}
BENCHMARK(BM_SerialiseTree)->Unit(benchmark::kMillisecond);

void BM_SerialiseDirect(benchmark::State& state) {
  const auto& samples = serialiser_samples();
  std::string line;
  std::size_t bytes = 0;
  for (auto _ : state) benchmark::DoNotOptimize(bytes = serialise_direct(samples, line));
  per_sample_counters(state, samples.size(), bytes);
}
BENCHMARK(BM_SerialiseDirect)->Unit(benchmark::kMillisecond);

double thread_cpu() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void BM_SerialiseTreeVsDirect(benchmark::State& state) {
  // Thread CPU time, not wall time: on a shared machine waiting for a core
  // would land in whichever half of the iteration it happened in.
  const auto& samples = serialiser_samples();
  std::string line;
  double tree_s = 0.0, direct_s = 0.0;
  for (auto _ : state) {
    const double t0 = thread_cpu();
    const std::size_t a = serialise_tree(samples);
    const double t1 = thread_cpu();
    const std::size_t b = serialise_direct(samples, line);
    const double t2 = thread_cpu();
    if (a != b) state.SkipWithError("the two serialisers wrote different lengths");
    tree_s += t1 - t0;
    direct_s += t2 - t1;
  }
  const double n = static_cast<double>(samples.size()) * static_cast<double>(state.iterations());
  state.counters["tree_us_per_sample"] = 1e6 * tree_s / n;
  state.counters["direct_us_per_sample"] = 1e6 * direct_s / n;
  state.counters["tree_over_direct"] = tree_s / direct_s;
}
BENCHMARK(BM_SerialiseTreeVsDirect)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
