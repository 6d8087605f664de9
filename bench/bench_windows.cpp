// Window building at city scale (issue 19): N vehicles on a 1 km x 1 km
// grid of streets for 60 s at 2 Hz, no map, against the same windows
// written as JSONL text. The neighbour search is what grows with N: with
// the grid index the cost per sample should stay flat as N grows.
#include <benchmark/benchmark.h>

#include <cmath>

#include "formats/windows.hpp"
#include "predictor/json_io.hpp"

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

}  // namespace

BENCHMARK_MAIN();
