#include "sim/simulate.hpp"

#include <unistd.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <optional>

#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/staged_folder.hpp"
#include "predictor/sample_compact.hpp"
#include "predictor/sample_json.hpp"
#include "predictor/version.hpp"
#include "common/child_runner.hpp"
#include "common/cpu_time.hpp"
#include "common/hash.hpp"
#include "sim/ego_sample_filter.hpp"

namespace trajfuse::sim {

namespace fs = std::filesystem;

namespace {

using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

constexpr const char* kManifest = "manifest.json";
constexpr const char* kTracks = "tracks.csv";
constexpr const char* kSamples = "samples.jsonl";
constexpr const char* kCompactSamples = "samples.jsonl.zst";
constexpr const char* kTiming = "timing.json";
constexpr const char* kSumoLog = "sumo.log";

// The lane graph as the windows' map, keeping the cuts of its last answer:
// build_windows asks for the map of a sample just before it emits that
// sample, so the sink finds that sample's cuts here. The compact writer
// checks every cut against the points bit for bit, so a mismatch could only
// cost size, never exactness.
class CutRecordingMap : public MapProvider {
 public:
  explicit CutRecordingMap(const LaneGraph& graph) : graph_(graph) {}
  std::vector<LaneCenterline> lanes_ahead(const TrackPoint& now) const override {
    return graph_.lanes_ahead(now, &last_cuts_);
  }
  const std::vector<LaneCut>& last_cuts() const { return last_cuts_; }

 private:
  const LaneGraph& graph_;
  mutable std::vector<LaneCut> last_cuts_;
};

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

nlohmann::ordered_json sumo_inputs_json(const SumoInputs& in) {
  Json j = Json::object();
  if (!in.cache_key.empty()) {
    j["compiled"] = in.cache_key;
    return j;
  }
  auto entry = [](const std::string& path) {
    return Json{{"file", fs::path(path).filename().string()}, {"sha256", sha256_file(path)}};
  };
  if (!in.config.empty()) j["config"] = entry(in.config);
  if (!in.net.empty()) j["net"] = entry(in.net);
  Json routes = Json::array(), additional = Json::array();
  for (const auto& r : in.routes) routes.push_back(entry(r));
  for (const auto& a : in.additional) additional.push_back(entry(a));
  j["routes"] = routes;
  j["additional"] = additional;
  return j;
}

std::string host_name() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

std::string utc_timestamp() {
  const std::time_t now = std::time(nullptr);
  char buf[32];
  std::tm tm{};
  gmtime_r(&now, &tm);
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

namespace {

// The samples file, written as its windows are built; the sink's own time
// (serialising, compressing, writing) is kept apart from building the windows.
struct SamplesWritten {
  WindowStats stats;
  Clock::duration write_time{};
  double write_cpu = 0.0;
};

SamplesWritten write_samples_file(const SimulateRequest& req, const RunResult& run, const fs::path& out) {
  const Scenario& s = req.scenario;
  WindowContext ctx;
  ctx.seed = req.seed;
  ctx.perception = s.perception;
  const CutRecordingMap lane_map(run.lanes);
  ctx.map = &lane_map;
  if (s.ego) ctx.ego_agent = s.ego->id;
  const char* samples_name = req.compact_samples ? kCompactSamples : kSamples;
  AtomicFileWriter samples((out / samples_name).string());
  std::optional<CompactSampleWriter> compact;
  if (req.compact_samples) {
    compact.emplace(samples.stream(), [&run](const std::string& lane) { return run.lanes.shape(lane); });
  }
  SamplesWritten w;
  // ego.sample_radius: only the targets near the ego, counted as written.
  std::optional<EgoSampleFilter> near_ego;
  if (s.ego && s.ego->sample_radius) near_ego.emplace(run.tracks, s.ego->id, *s.ego->sample_radius);
  WindowStats kept;
  std::string line;  // one JSONL line, reused (predictor/sample_json.hpp)
  w.stats = build_windows(run.tracks, req.config.windows, ctx, [&](const Sample& sample) {
    // Building a city's windows takes minutes (issue 19): an interrupt is seen per sample.
    if (interrupted()) throw_interrupted("while writing the samples");
    if (near_ego) {
      if (!near_ego->keep(sample)) return;
      ++kept.samples;
      ++kept.regimes[static_cast<std::size_t>(regime_from_name(sample.regime))];
    }
    const auto w0 = Clock::now();
    const double c0 = thread_cpu_seconds();
    if (compact) {
      compact->write(sample, lane_map.last_cuts());
    } else {
      write_sample_line(samples.stream(), sample, line);
    }
    w.write_cpu += thread_cpu_seconds() - c0;
    w.write_time += Clock::now() - w0;
  });
  if (near_ego) w.stats = kept;
  const auto w0 = Clock::now();
  const double c0 = thread_cpu_seconds();
  if (compact) compact->finish();
  samples.commit();
  w.write_cpu += thread_cpu_seconds() - c0;
  w.write_time += Clock::now() - w0;
  return w;
}

// When each stage ended, by the wall clock and the thread's CPU clock.
struct StageMarks {
  Clock::time_point t0, t1, t_tracks, t2;
  double cpu1 = 0.0, cpu_tracks = 0.0, cpu2 = 0.0;
};

void write_simulate_timing(const fs::path& out, const RunResult& run, const StageMarks& k, const SamplesWritten& w) {
  const auto& [t0, t1, t_tracks, t2, cpu1, cpu_tracks, cpu2] = k;
  const Clock::duration write_time = w.write_time;
  const double write_cpu = w.write_cpu;
  Json timing;
  timing["format"] = kTimingFormat;
  timing["wall_seconds"] = {{"compile", run.compile_seconds},
                            {"simulate", run.simulate_seconds},
                            {"windows_and_files", std::chrono::duration<double>(t2 - t1).count()},
                            {"stages",
                             {{"sumo_step", run.sumo_step_seconds},
                              {"record", run.record_seconds},
                              {"tracks_csv", seconds(t_tracks - t1)},
                              {"windows", seconds(t2 - t_tracks) - seconds(write_time)},
                              {"samples_write", seconds(write_time)}}},
                            {"total", std::chrono::duration<double>(Clock::now() - t0).count()}};
  // CPU seconds of the same stages: on a shared machine the steadier figure.
  timing["cpu_seconds"] = {{"sumo_step", run.sumo_step_cpu_seconds},
                           {"record", run.record_cpu_seconds},
                           {"tracks_csv", cpu_tracks - cpu1},
                           {"windows", cpu2 - cpu_tracks - write_cpu},
                           {"samples_write", write_cpu}};
  timing["simulated_seconds"] = static_cast<double>(run.end_ms - run.begin_ms) / 1000.0;
  timing["steps"] = run.steps;
  timing["vehicle_steps"] = run.vehicle_steps;
  timing["vehicle_steps_per_second"] =
      run.simulate_seconds > 0 ? static_cast<double>(run.vehicle_steps) / run.simulate_seconds : 0.0;
  timing["compiled_scenario_reused"] = run.inputs.reused;
  timing["host"] = host_name();
  timing["finished_at"] = utc_timestamp();
  write_text_file_atomic((out / kTiming).string(), timing.dump(2) + "\n");

}

void write_simulate_manifest(const SimulateRequest& req, const RunResult& run, const SimulateSummary& summary,
                             const fs::path& out) {
  const Scenario& s = req.scenario;
  const WindowStats& stats = summary.windows;
  const Json scenario_json = scenario_to_json(s);
  const Json config_json = sim_config_to_json(req.config);
  const std::string config_hash =
      sha256_hex(dump_json(Json{{"scenario", scenario_json}, {"config", config_json}}));

  Json m;
  m["format"] = kSimulateFormat;
  m["scenario"] = {{"name", s.name}, {"family", family_name(s.family)}, {"file", s.file}};
  m["seed"] = req.seed;
  m["seeds"] = {{"sumo", req.seed}, {"stressors", req.seed}, {"perception", req.seed}};
  m["sumo"] = {{"version", run.sumo_version}, {"options", run.sumo_options}, {"inputs", sumo_inputs_json(run.inputs)}};
  m["provenance"] = {{"trajfuse_version", kVersion},
                     {"git_commit", kGitCommit},
                     {"build_type", kBuildType},
                     {"config_hash", config_hash},
                     {"config_file", req.config_file}};
  m["time"] = {{"begin", static_cast<double>(run.begin_ms) / 1000.0},
               {"record_start", static_cast<double>(run.record_start_ms) / 1000.0},
               {"end", static_cast<double>(run.end_ms) / 1000.0},
               {"ended_early", run.ended_early}};
  m["files"] = {{"tracks", {{"path", kTracks}, {"format", kTracksCsvFormat}, {"rows", summary.track_points}}},
                {"samples", req.compact_samples
                                ? Json{{"path", kCompactSamples},
                                       {"format", kCompactSamplesFormat},
                                       {"content", kSamplesFormat},
                                       {"count", stats.samples}}
                                : Json{{"path", kSamples}, {"format", kSamplesFormat}, {"count", stats.samples}}},
                {"timing", kTiming},
                {"sumo_log", kSumoLog}};
  m["samples"] = kSamplesFormat;
  m["counts"] = {{"vehicles", run.vehicles},
                 {"tracks", summary.tracks},
                 {"track_points", summary.track_points},
                 {"samples", stats.samples},
                 {"regimes", stats.regimes_to_json()}};
  m["events"] = {{"stressors", run.stressors}, {"collisions", run.collisions}, {"teleports", run.teleports}};
  m["ego"] = s.ego ? Json{{"id", s.ego->id}, {"seen", run.ego_seen}} : Json(nullptr);
  m["resolved"] = {{"scenario", scenario_json}, {"config", config_json}};
  write_text_file_atomic((out / kManifest).string(), m.dump(2) + "\n");
}

}  // namespace

namespace {

SimulateSummary simulate_staged(const SimulateRequest& req) {
  StageMarks k;
  k.t0 = Clock::now();
  const Scenario& s = req.scenario;
  // Built beside the folder and moved in at the end: a failed run keeps the
  // folder's earlier complete run (its manifest) intact.
  StagedFolder staged(req.out_dir);
  const fs::path out(staged.path());

  RunOptions options;
  options.seed = req.seed;
  options.cache_dir = req.cache_dir;
  options.log_path = (out / kSumoLog).string();
  options.progress = req.progress;
  RunResult run = run_scenario(s, req.config, options);

  k.t1 = Clock::now();
  k.cpu1 = thread_cpu_seconds();
  write_tracks_csv((out / kTracks).string(), run.tracks);
  k.t_tracks = Clock::now();
  k.cpu_tracks = thread_cpu_seconds();
  const SamplesWritten written = write_samples_file(req, run, out);
  k.cpu2 = thread_cpu_seconds();
  k.t2 = Clock::now();

  SimulateSummary summary;
  summary.tracks = run.tracks.size();
  summary.track_points = count_points(run.tracks);
  summary.vehicles = run.vehicles;
  summary.windows = written.stats;

  write_simulate_timing(out, run, k, written);
  write_simulate_manifest(req, run, summary, out);
  if (interrupted()) throw_interrupted("after the samples");  // the run is not wanted any more
  staged.commit({kTracks, kSamples, kCompactSamples, kTiming, kSumoLog}, kManifest);

  summary.wall_seconds = std::chrono::duration<double>(Clock::now() - k.t0).count();
  return summary;
}

}  // namespace

SimulateSummary simulate(const SimulateRequest& req) {
  // As trajfuse live (closedloop/live.cpp): SIGINT/SIGTERM end the run
  // between two SUMO steps or two samples, and the unwinding closes SUMO and
  // removes the staging folder.
  return run_interruptible(req.out_dir, [&] { return simulate_staged(req); });
}

}  // namespace trajfuse::sim
