#include "closedloop/live.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "closedloop/live_pipeline.hpp"
#include "common/child_runner.hpp"
#include "common/cpu_time.hpp"
#include "common/hash.hpp"
#include "formats/csv_field.hpp"
#include "predictor/checkpoint.hpp"
#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/staged_folder.hpp"
#include "predictor/version.hpp"
#include "sim/simulate.hpp"

namespace trajfuse::sim {

namespace fs = std::filesystem;

namespace {

using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

constexpr const char* kManifest = "manifest.json";
constexpr const char* kPredictions = "predictions.jsonl.zst";
constexpr const char* kWarnings = "warnings.csv";
constexpr const char* kSummary = "summary.json";
constexpr const char* kTiming = "timing.json";
constexpr const char* kSumoLog = "sumo.log";

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// One tick's row of timing.json (seconds) and counts.
struct TickRow {
  double t = 0.0;
  std::size_t present = 0, predicted = 0, warnings = 0;
  double sumo_step = 0.0, state_read = 0.0;
  double gather = 0.0;  // copying the tracks out of the recorder (SUMO thread; in stages.context too)
  LiveStageSeconds stages;
  // CPU seconds, per thread: the SUMO thread's steps, state read and track
  // copy; the prediction thread's chain (context, chain, warnings) and
  // output (one thread for both in serial mode).
  double cpu_sumo = 0.0, cpu_read = 0.0, cpu_gather = 0.0, cpu_predict = 0.0, cpu_output = 0.0;
  double tick_wall = 0.0;  // the SUMO thread's period for this tick (LiveRun::on_tick)
  double wait = 0.0;       // of it, waiting for the prediction thread (pipelined)
  double cpu_sumo_thread() const { return cpu_sumo + cpu_read + cpu_gather; }
  double cpu_predict_thread() const { return cpu_predict + cpu_output; }
  double all() const {
    return sumo_step + state_read + stages.chain() + stages.warnings + stages.output;
  }
};

const std::vector<std::string> kStageNames = {"sumo_step", "state_read", "context", "baseline", "candidates",
                                              "fusion",    "warnings",   "output",  "all",      "tick_wall",
                                              "wait"};

double stage_of(const TickRow& r, std::size_t k) {
  const double v[] = {r.sumo_step,          r.state_read,      r.stages.context,
                      r.stages.baseline,    r.stages.candidates, r.stages.fusion,
                      r.stages.warnings,    r.stages.output,   r.all(), r.tick_wall, r.wait};
  return v[k];
}

// Nearest-rank p95 of `v` (sorted here).
double p95(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(v.size())));
  return v[std::max<std::size_t>(rank, 1) - 1];
}

Json timing_json(const std::vector<TickRow>& rows, std::size_t predictions, const LiveRequest& req) {
  Json stages = Json::object();
  for (std::size_t k = 0; k < kStageNames.size(); ++k) {
    std::vector<double> v;
    double total = 0.0;
    for (const auto& r : rows) {
      v.push_back(stage_of(r, k));
      total += v.back();
    }
    stages[kStageNames[k]] = {{"total_s", total},
                              {"mean_ms", rows.empty() ? 0.0 : 1e3 * total / static_cast<double>(rows.size())},
                              {"p95_ms", 1e3 * p95(v)}};
  }
  double chain = 0.0, all = 0.0;
  std::size_t real_time = 0, real_time_wall = 0;
  for (const auto& r : rows) {
    chain += r.stages.chain();
    all += r.all();
    if (r.all() <= req.sim.windows.dt) ++real_time;
    if (r.tick_wall <= req.sim.windows.dt) ++real_time_wall;
  }
  Json t;
  t["format"] = kLiveTimingFormat;
  t["state_read"] = to_string(req.state_read);
  t["pipeline"] = req.pipeline ? "on" : "off";
  t["stages"] = stages;
  // The prediction chain: context build + baseline + candidates + fusion.
  t["chain_us_per_prediction"] = predictions ? 1e6 * chain / static_cast<double>(predictions) : 0.0;
  t["all_stages_us_per_prediction"] = predictions ? 1e6 * all / static_cast<double>(predictions) : 0.0;
  t["ticks_within_real_time"] = real_time;  // the stages' sum <= the tick (dt) of wall time
  t["ticks_within_real_time_tick_wall"] = real_time_wall;  // the tick's own wall time (tick_wall) <= dt
  // On a shared machine the wall times include waiting for a core: the CPU
  // seconds of the same work are the steadier figure.
  double cs = 0, cr = 0, cg = 0, cp = 0, co = 0;
  std::vector<double> per_tick_cpu, sumo_thread, predict_thread, longer;
  for (const auto& r : rows) {
    cs += r.cpu_sumo;
    cr += r.cpu_read;
    cg += r.cpu_gather;
    cp += r.cpu_predict;
    co += r.cpu_output;
    per_tick_cpu.push_back(r.cpu_sumo_thread() + r.cpu_predict_thread());
    sumo_thread.push_back(r.cpu_sumo_thread());
    predict_thread.push_back(r.cpu_predict_thread());
    longer.push_back(std::max(r.cpu_sumo_thread(), r.cpu_predict_thread()));
  }
  t["cpu_seconds"] = {{"sumo_step", cs}, {"state_read", cr}, {"gather", cg}, {"predict", cp}, {"output", co},
                      {"all", cs + cr + cg + cp + co},
                      {"all_p95_ms", 1e3 * p95(per_tick_cpu)},
                      {"predict_us_per_prediction", predictions ? 1e6 * cp / static_cast<double>(predictions) : 0.0}};
  // Per thread and tick: the SUMO thread (steps, read, copy) and the
  // prediction thread (chain, output); pipelined, a tick's period is bounded
  // by the longer of the two, not their sum.
  auto mean_p95 = [&](const std::vector<double>& v) {
    double sum = 0.0;
    for (const double x : v) sum += x;
    return Json{{"mean_ms", v.empty() ? 0.0 : 1e3 * sum / static_cast<double>(v.size())}, {"p95_ms", 1e3 * p95(v)}};
  };
  t["cpu_per_tick"] = {{"sumo_thread", mean_p95(sumo_thread)},
                       {"predict_thread", mean_p95(predict_thread)},
                       {"longer_thread", mean_p95(longer)},
                       {"both", mean_p95(per_tick_cpu)}};
  Json columns = {"t", "present", "predicted", "warnings"};
  for (const auto& n : kStageNames) columns.push_back(n + "_ms");
  for (const char* n : {"cpu_sumo_step_ms", "cpu_state_read_ms", "cpu_gather_ms", "cpu_predict_ms", "cpu_output_ms"}) {
    columns.push_back(n);
  }
  Json table = Json::array();
  for (const auto& r : rows) {
    Json row = {r.t, r.present, r.predicted, r.warnings};
    for (std::size_t k = 0; k < kStageNames.size(); ++k) row.push_back(1e3 * stage_of(r, k));
    for (const double c : {r.cpu_sumo, r.cpu_read, r.cpu_gather, r.cpu_predict, r.cpu_output}) row.push_back(1e3 * c);
    table.push_back(std::move(row));
  }
  t["per_tick"] = {{"columns", columns}, {"rows", table}};
  t["host"] = host_name();
  t["finished_at"] = utc_timestamp();
  return t;
}

Json summary_json(const std::vector<TickRow>& rows, std::size_t predictions, std::size_t warnings) {
  auto stats = [&](auto field) {
    if (rows.empty()) return Json{{"min", 0}, {"mean", 0.0}, {"max", 0}};
    std::size_t lo = field(rows.front()), hi = lo, sum = 0;
    for (const auto& r : rows) {
      lo = std::min(lo, field(r));
      hi = std::max(hi, field(r));
      sum += field(r);
    }
    return Json{{"min", lo}, {"mean", static_cast<double>(sum) / static_cast<double>(rows.size())}, {"max", hi}};
  };
  Json s;
  s["format"] = kLiveSummaryFormat;
  s["ticks"] = rows.size();
  s["first_tick"] = rows.empty() ? Json(nullptr) : Json(rows.front().t);
  s["last_tick"] = rows.empty() ? Json(nullptr) : Json(rows.back().t);
  s["vehicles_per_tick"] = stats([](const TickRow& r) { return r.present; });
  s["predicted_per_tick"] = stats([](const TickRow& r) { return r.predicted; });
  s["predictions"] = predictions;
  s["warnings"] = warnings;
  return s;
}

// What live sees of the recorder at a tick: the current piece of every
// vehicle on the road, copied (only the last points are kept, recorder.hpp).
void gather_tracks(const RecordingTick& rt, TrackSet& tracks, std::vector<std::string>& vehicles) {
  tracks.clear();
  vehicles.clear();
  for (const auto& id : *rt.ids) {
    const Track* t = rt.recorder->current_track(id);
    if (t == nullptr || t->points.empty() || t->points.back().t_ms != rt.t_ms) continue;
    tracks.push_back(*t);
    vehicles.push_back(id);
  }
}

// manifest.json: what ran (scenario, seeds, SUMO, configs, models) and what it gave.
Json manifest_json(const LiveRequest& req, const RunResult& run, const LiveSummary& summary, const Json& baseline) {
  const Json scenario_json = scenario_to_json(req.scenario);
  const Json sim_json = sim_config_to_json(req.sim);
  const Json config_json = closed_loop_config_to_json(req.config);
  const Json predictor_json = predictor_config_to_json(req.predictor);
  const Json resolved = {{"scenario", scenario_json}, {"sim", sim_json}, {"closed_loop", config_json},
                         {"predictor", predictor_json}};
  Json m;
  m["format"] = kLiveFormat;
  m["scenario"] = {{"name", req.scenario.name}, {"family", family_name(req.scenario.family)}, {"file", req.scenario.file}};
  m["seed"] = req.seed;
  m["seeds"] = {{"sumo", req.seed}, {"stressors", req.seed}, {"perception", req.seed}};
  m["sumo"] = {{"version", run.sumo_version}, {"options", run.sumo_options}, {"inputs", sumo_inputs_json(run.inputs)}};
  m["provenance"] = {{"trajfuse_version", kVersion},
                     {"git_commit", kGitCommit},
                     {"build_type", kBuildType},
                     {"config_hash", sha256_hex(dump_json(resolved))},
                     {"config_file", req.config_file},
                     {"sim_config_file", req.sim_config_file},
                     {"predictor_config_file", req.predictor_config_file},
                     {"baseline_config_file", req.baseline_config_file}};
  m["predictor"] = {{"variant", to_string(req.variant)},
                    {"baseline", baseline},
                    {"baseline_checkpoint_sha256", req.baseline_options.checkpoint.empty()
                                                       ? Json(nullptr) : Json(sha256_file(req.baseline_options.checkpoint))},
                    {"fusion_checkpoint_sha256",
                     req.fusion_checkpoint.empty() ? Json(nullptr) : Json(sha256_file(req.fusion_checkpoint))}};
  m["selection"] = req.selection.egos.empty()
                       ? Json{{"egos", Json::array()}, {"radius", nullptr}}
                       : Json{{"egos", req.selection.egos}, {"radius", req.selection.radius}};
  m["time"] = {{"begin", static_cast<double>(run.begin_ms) / 1000.0},
               {"record_start", static_cast<double>(run.record_start_ms) / 1000.0},
               {"end", static_cast<double>(run.end_ms) / 1000.0},
               {"ended_early", run.ended_early}};
  m["files"] = {{"predictions", {{"path", kPredictions}, {"format", kLivePredictionsFormat}, {"count", summary.predictions}}},
                {"warnings", {{"path", kWarnings}, {"count", summary.warnings}}},
                {"summary", kSummary},
                {"timing", kTiming},
                {"sumo_log", kSumoLog}};
  m["counts"] = {{"ticks", summary.ticks}, {"predictions", summary.predictions}, {"warnings", summary.warnings},
                 {"vehicles", run.vehicles}, {"teleports", run.teleports}, {"collisions", run.collisions}};
  m["resolved"] = resolved;
  return m;
}

}  // namespace

std::unique_ptr<OnlineChain> make_live_chain(const LiveRequest& r) {
  if (r.variant == OnlineVariant::oracle || r.variant == OnlineVariant::external) {
    throw InputError("--predictor " + to_string(r.variant) +
                     " is not for live (use --baseline external for an external baseline)");
  }
  std::unique_ptr<Predictor> baseline;
  std::optional<FusionModel> fusion;
  if (r.variant == OnlineVariant::baseline || r.variant == OnlineVariant::fused) {
    BaselineOptions b = r.baseline_options;
    b.external.dt = r.predictor.dt;
    b.external.history = r.predictor.history;
    if (r.baseline == "context_net" && b.checkpoint.empty()) {
      throw InputError("--baseline context_net needs a checkpoint (--baseline-checkpoint)");
    }
    baseline = make_predictor(r.baseline, b);
  }
  if (r.variant == OnlineVariant::fused) {
    if (r.fusion_checkpoint.empty()) {
      throw InputError("--predictor fused needs a fusion checkpoint (--fusion-checkpoint; trajfuse train-fusion "
                       "makes one, none is shipped), or choose --predictor baseline, ekf_mean or cv");
    }
    fusion = load_checkpoint(r.fusion_checkpoint);
  }
  return std::make_unique<OnlineChain>(r.variant, r.predictor, std::move(baseline), std::move(fusion));
}

namespace {

// One tick handed from the SUMO thread to the prediction: the tracks copied
// out of the recorder (which the next SUMO step changes) and the SUMO side's
// timings.
struct TickSlot {
  std::int64_t t_ms = 0;
  const LaneGraph* lanes = nullptr;
  TrackSet tracks;
  std::vector<std::string> vehicles;
  TickRow row;
};

// The run's state across ticks. on_tick runs on the SUMO thread (inside
// run_scenario's loop); predict(slot) runs the chain and the output, on the
// same thread (serial) or on the pipeline's worker (live_pipeline.hpp). Only
// predict touches the ticker, writer, warnings and rows, so the two threads
// share nothing but the slots, handed over under the pipeline's lock.
class LiveRun {
 public:
  LiveRun(LiveTicker& ticker, LivePredictionWriter& writer, bool pipelined)
      : ticker_(ticker), writer_(writer) {
    if (pipelined) pipeline_ = std::make_unique<TickPipeline>([this](std::size_t k) { predict(slots_[k]); });
  }

  void on_tick(const RecordingTick& rt) {
    const auto in_hook = Clock::now();
    TickSlot& slot = slots_[next_];
    TickRow& row = slot.row;
    row = TickRow{};
    slot.t_ms = rt.t_ms;
    slot.lanes = rt.lanes;  // the run's lane graph, built when SUMO started
    row.t = static_cast<double>(rt.t_ms) / 1000.0;
    row.sumo_step = rt.sumo_step_seconds;  // this tick's (run.hpp)
    row.state_read = rt.record_seconds;
    row.cpu_sumo = rt.sumo_step_cpu_seconds;
    row.cpu_read = rt.record_cpu_seconds;
    const double c0 = thread_cpu_seconds();
    gather_tracks(rt, slot.tracks, slot.vehicles);
    row.gather = since(in_hook);
    row.cpu_gather = thread_cpu_seconds() - c0;
    double wait = 0.0;
    if (pipeline_) {
      wait = pipeline_->submit(next_);
      next_ = 1 - next_;  // the other slot is free: the worker finished it before this submit returned
    } else {
      predict(slot);
    }
    // The tick's wall time: from the SUMO thread's previous return to the
    // loop to this one (SUMO's steps, the read, the copy, and the prediction
    // in serial mode or the wait for the worker when pipelined).
    const auto now = Clock::now();
    tick_wall_.push_back(have_last_ ? std::chrono::duration<double>(now - last_return_).count()
                                    : row.sumo_step + row.state_read + std::chrono::duration<double>(now - in_hook).count());
    waits_.push_back(wait);
    last_return_ = now;
    have_last_ = true;
  }

  // After run_scenario: the last tick's prediction, and every tick's wall time.
  void finish() {
    if (pipeline_) {
      pipeline_->drain();
      pipeline_.reset();
    }
    for (std::size_t k = 0; k < rows_.size() && k < tick_wall_.size(); ++k) {
      rows_[k].tick_wall = tick_wall_[k];
      rows_[k].wait = waits_[k];
    }
  }

  const std::vector<TickRow>& rows() const { return rows_; }
  std::size_t warnings() const { return warnings_; }
  const std::string& warnings_csv() const { return warnings_csv_; }

 private:
  void predict(TickSlot& slot) {
    TickRow row = slot.row;
    const double c0 = thread_cpu_seconds();
    ticker_.set_map(slot.lanes);
    const LiveTickOutput& tick = ticker_.tick(slot.t_ms, slot.tracks, slot.vehicles);
    row.stages = tick.seconds;
    row.stages.context += row.gather;
    const double c1 = thread_cpu_seconds();
    row.cpu_predict = c1 - c0;
    const auto w0 = Clock::now();
    writer_.write(tick);
    for (const auto& w : tick.warnings) {
      warnings_csv_ += format_double(row.t) + ",";
      append_csv_field(warnings_csv_, w.ego);  // SUMO ids may hold commas: quoted as RFC 4180
      warnings_csv_ += ",";
      append_csv_field(warnings_csv_, w.other);
      warnings_csv_ += "," + std::to_string(w.predicted_step) + "," + format_double(w.distance) + "\n";
    }
    row.stages.output = since(w0);
    row.cpu_output = thread_cpu_seconds() - c1;
    row.present = tick.present;
    row.predicted = tick.predictions.size();
    row.warnings = tick.warnings.size();
    warnings_ += tick.warnings.size();
    rows_.push_back(row);
  }

  LiveTicker& ticker_;
  LivePredictionWriter& writer_;
  TickSlot slots_[2];
  std::size_t next_ = 0;
  std::vector<TickRow> rows_;
  std::size_t warnings_ = 0;
  std::string warnings_csv_ = "t,ego,other,predicted_step,distance\n";
  std::vector<double> tick_wall_, waits_;  // SUMO thread's, merged into the rows by finish()
  Clock::time_point last_return_;
  bool have_last_ = false;
  std::unique_ptr<TickPipeline> pipeline_;  // last: destroyed (joined) first
};

}  // namespace

namespace {

LiveSummary run_live_staged(const LiveRequest& req) {
  const auto t0 = Clock::now();
  StagedFolder staged(req.out_dir);  // the output folder is checked before any work
  const fs::path out(staged.path());
  std::unique_ptr<OnlineChain> chain = make_live_chain(req);
  WindowConfig windows = req.sim.windows;
  windows.history = req.predictor.history;
  WindowContext context;
  context.seed = req.seed;
  context.perception = req.scenario.perception;
  LiveTicker ticker(std::move(chain), windows, context, req.config.warnings, req.selection);

  AtomicFileWriter predictions_file((out / kPredictions).string());
  const Json header = {{"variant", to_string(req.variant)},
                       {"baseline", req.variant == OnlineVariant::baseline || req.variant == OnlineVariant::fused
                                        ? Json(req.baseline) : Json(nullptr)},
                       {"dt", req.predictor.dt},
                       {"horizon", req.predictor.horizon},
                       {"frame", "world"}};
  LivePredictionWriter writer(predictions_file.stream(), header);

  RunOptions ro;
  ro.seed = req.seed;
  ro.cache_dir = req.cache_dir;
  ro.log_path = (out / kSumoLog).string();
  ro.progress = req.progress;
  ro.state_read = req.state_read;
  ro.sumo_args = req.sumo_args;
  // The history, the neighbours' histories and the perception latency, plus one.
  const auto latency_ticks = static_cast<std::size_t>(std::ceil(req.scenario.perception.latency / windows.dt));
  ro.keep_last = static_cast<std::size_t>(std::max(windows.history, windows.neighbor_history)) + latency_ticks + 1;
  RunResult run;
  LiveRun live(ticker, writer, req.pipeline);
  ro.on_tick = [&live](const RecordingTick& rt) { live.on_tick(rt); };
  run = run_scenario(req.scenario, req.sim, ro);
  live.finish();
  writer.finish();
  predictions_file.commit();
  write_text_file_atomic((out / kWarnings).string(), live.warnings_csv());

  const std::vector<TickRow>& rows = live.rows();
  LiveSummary summary;
  summary.ticks = rows.size();
  summary.predictions = writer.records();
  summary.warnings = live.warnings();
  for (const auto& r : rows) summary.max_vehicles = std::max(summary.max_vehicles, r.present);

  write_text_file_atomic((out / kSummary).string(),
                         summary_json(rows, summary.predictions, summary.warnings).dump(2) + "\n");
  Json timing = timing_json(rows, summary.predictions, req);
  timing["wall_seconds"] = {{"compile", run.compile_seconds}, {"simulate_and_predict", run.simulate_seconds},
                            {"total", since(t0)}};
  write_text_file_atomic((out / kTiming).string(), timing.dump(2) + "\n");

  const Json m = manifest_json(req, run, summary, header["baseline"]);
  write_text_file_atomic((out / kManifest).string(), m.dump(2) + "\n");
  if (interrupted()) throw_interrupted("after the last tick");  // the run is not wanted any more
  staged.commit({kPredictions, kWarnings, kSummary, kTiming, kSumoLog}, kManifest);
  summary.wall_seconds = since(t0);
  return summary;
}

}  // namespace

LiveSummary run_live(const LiveRequest& req) {
  // Held before the staging folder exists: from then on SIGINT/SIGTERM end
  // the run between two SUMO steps (sim/run.cpp), and the unwinding closes
  // SUMO, joins the pipeline's worker and removes the staging folder.
  return run_interruptible(req.out_dir, [&] { return run_live_staged(req); });
}

}  // namespace trajfuse::sim
