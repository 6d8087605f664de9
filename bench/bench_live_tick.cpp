// trajfuse live's per-tick prediction chain (issue 19 item 3) without SUMO:
// N synthetic vehicles with 9-point pieces (what the live recorder keeps) on
// parallel streets 30 m apart, one vehicle every 40 m at 8-14 m/s, so each
// has a handful of neighbours within 50 m as in city traffic. One iteration
// is one LiveTicker::tick: live samples (histories, neighbours; no lane map
// here), baseline, EKF candidates, fusion. Arg 0: N; Arg 1: the baseline
// (0 cv, 1 context_net of the default shape), the fusion network of the
// default shape, both with seeded weights (the cost does not depend on them);
// Arg 2: 0 free flow, 1 congested (the same N packed 10x denser, Density).
#include <benchmark/benchmark.h>

#include <cmath>

#include "closedloop/live_pipeline.hpp"
#include "closedloop/live_tick.hpp"
#include "predictor/context_net.hpp"
#include "predictor/baseline_cv.hpp"

namespace {

using namespace trajfuse;
using namespace trajfuse::sim;

constexpr std::int64_t kTick = 500;
constexpr std::int64_t kNow = 100 * kTick;

// How tightly the vehicles are packed: free flow (one every 40 m on streets
// 30 m apart, about 6 neighbours within 50 m) or congested (one every 8 m,
// a standing queue's spacing, on streets 15 m apart: about 60 neighbours).
// The same vehicles otherwise (speeds, curves), so only the density differs.
struct Density {
  double spacing, street_gap;
};
constexpr Density kFree{40.0, 30.0};
constexpr Density kCongested{8.0, 15.0};

TrackSet make_tracks(int n, const Density& density, std::vector<std::string>& vehicles) {
  TrackSet tracks;
  const int per_street = static_cast<int>(1000.0 / density.spacing);  // 1 km streets
  for (int i = 0; i < n; ++i) {
    Track t;
    t.source = "sumo";
    t.scene = "bench/1";
    t.agent = "veh" + std::to_string(i);
    const int street = i / per_street;
    const double y = density.street_gap * street;
    const double x0 = density.spacing * (i % per_street);
    const double v = 8.0 + 6.0 * ((i * 37) % 100) / 100.0;
    const double a = ((i * 13) % 7 - 3) * 0.3;  // some accelerate, some brake
    for (int k = 0; k < 9; ++k) {
      TrackPoint p;
      p.t_ms = kNow - (8 - k) * kTick;
      const double s = 0.5 * k;
      p.x = x0 + v * s + 0.5 * a * s * s;
      p.y = y + 0.02 * s * s * ((i % 3) - 1);  // a slight curve on a third of them
      p.heading = 0.0;
      p.speed = v + a * s;
      p.length = 4.5;
      p.width = 1.8;
      t.points.push_back(p);
    }
    tracks.push_back(std::move(t));
    vehicles.push_back("veh" + std::to_string(i));
  }
  return tracks;
}

ContextNetModel context_net_model() {
  ContextNetModel m;  // the defaults of configs/context_net.yaml
  const int F = m.config.encoder.length();
  m.stats.mean.assign(F, 0.0);
  m.stats.std.assign(F, 1.0);
  std::vector<int> sizes = {F};
  sizes.insert(sizes.end(), m.config.hidden.begin(), m.config.hidden.end());
  sizes.push_back(m.config.output_size());
  m.network = DenseNetwork<double>(sizes);
  m.network.initialize(1);
  return m;
}

FusionModel fusion_model() {
  FusionModel m;  // the defaults of configs/fusion.yaml
  const int F = m.layout().length();
  m.stats.mean.assign(F, 0.0);
  m.stats.std.assign(F, 1.0);
  std::vector<int> sizes = {F};
  sizes.insert(sizes.end(), m.fusion.hidden.begin(), m.fusion.hidden.end());
  sizes.push_back(kNumFusionCandidates);
  m.network = DenseNetwork<double>(sizes);
  m.network.initialize(7);
  return m;
}

void BM_LiveTick(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bool context_net = state.range(1) == 1;
  const bool congested = state.range(2) == 1;
  std::unique_ptr<Predictor> baseline;
  if (context_net) {
    baseline = std::make_unique<ContextNetPredictor>(context_net_model());
  } else {
    baseline = std::make_unique<ConstantVelocityPredictor>();
  }
  auto chain = std::make_unique<OnlineChain>(OnlineVariant::fused, PredictorConfig{}, std::move(baseline), fusion_model());
  LiveTicker ticker(std::move(chain), WindowConfig{}, WindowContext{}, WarningConfig{}, LiveSelection{});
  std::vector<std::string> vehicles;
  const TrackSet tracks = make_tracks(n, congested ? kCongested : kFree, vehicles);
  LiveStageSeconds sum;
  std::size_t predicted = 0, neighbours = 0;
  for (auto _ : state) {
    const LiveTickOutput& out = ticker.tick(kNow, tracks, vehicles);
    predicted += out.predictions.size();
    sum.context += out.seconds.context;
    sum.baseline += out.seconds.baseline;
    sum.candidates += out.seconds.candidates;
    sum.fusion += out.seconds.fusion;
    if (neighbours == 0) {
      for (const auto& s : out.samples) neighbours += s.neighbors.size();
    }
    benchmark::DoNotOptimize(out.predictions.data());
  }
  if (predicted != static_cast<std::size_t>(n) * state.iterations()) state.SkipWithError("not every vehicle predicted");
  state.SetLabel(std::string(context_net ? "fused, context_net baseline" : "fused, cv baseline") +
                 (congested ? ", congested" : ", free flow"));
  state.SetItemsProcessed(static_cast<std::int64_t>(predicted));
  const double per = 1e6 / static_cast<double>(predicted);
  state.counters["us_per_vehicle"] = benchmark::Counter(static_cast<double>(predicted),
                                                        benchmark::Counter::kIsRate | benchmark::Counter::kInvert,
                                                        benchmark::Counter::kIs1000);
  state.counters["context_us"] = sum.context * per;
  state.counters["baseline_us"] = sum.baseline * per;
  state.counters["candidates_us"] = sum.candidates * per;
  state.counters["fusion_us"] = sum.fusion * per;
  state.counters["neighbours"] = static_cast<double>(neighbours) / n;
}
BENCHMARK(BM_LiveTick)
    ->ArgsProduct({{100, 1000, 5000}, {0, 1}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The pipelined mode's own cost (closedloop/live_pipeline.hpp): one tick's
// hand-over to the worker thread and the wait for the one before, with no
// work in it, so what is left is the two threads' wake-ups. SUMO and the
// chain are what fill the 0.5 s in a real run; this is what the pipeline adds.
void BM_TickPipelineHandOff(benchmark::State& state) {
  std::size_t done = 0;
  TickPipeline pipeline([&done](std::size_t) { ++done; });
  std::size_t k = 0;
  for (auto _ : state) {
    pipeline.submit(k);
    k = 1 - k;
  }
  pipeline.drain();
  if (done != static_cast<std::size_t>(state.iterations())) state.SkipWithError("a tick was lost");
}
BENCHMARK(BM_TickPipelineHandOff)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
