#include "closedloop/closed_loop_output.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <regex>
#include <sstream>

#include "common/hash.hpp"
#include "common/process.hpp"
#include "formats/csv.hpp"
#include "eval/warnings.hpp"
#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/version.hpp"
#include "closedloop/closed_loop.hpp"
#include "closedloop/closed_loop_config.hpp"
#include "scenario/scenario.hpp"
#include "scenario/sim_config.hpp"

namespace trajfuse::sim {

namespace fs = std::filesystem;

namespace {

using Json = nlohmann::ordered_json;

constexpr const char* kFiles[] = {"manifest.json", "metrics.json", "ego.csv",   "ticks.csv", "tracks.csv",
                                  "collisions.csv", "timing.json",  "ssm.xml",   "sumo.log"};

std::string num(double v) { return format_double(v); }
std::string seconds_text(std::int64_t t_ms) { return num(static_cast<double>(t_ms) / 1000.0); }

Json optional_number(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace

std::optional<double> ReplayCommands::find(const std::string& ego, std::int64_t t_ms) const {
  const auto it = speeds_.find({ego, t_ms});
  if (it == speeds_.end()) return std::nullopt;
  return it->second;
}

ReplayCommands read_replay_commands(const std::string& path) {
  if (!fs::is_regular_file(path)) throw InputError(path + ": cannot read the ego commands to replay");
  const CsvTable csv(path, {"t", "ego", "commanded_speed"});
  ReplayCommands r;
  for (std::size_t i = 0; i < csv.size(); ++i) {
    // Times as ms from their text, as the run wrote them (no rounding in between).
    const auto t = seconds_to_ms(csv.text(i, "t"));
    if (!t) {
      throw InputError(path + ":" + std::to_string(csv.line(i)) + ": column 't': '" + csv.text(i, "t") +
                       "' is not a time in seconds");
    }
    r.add(csv.text(i, "ego"), *t, csv.number(i, "commanded_speed"));
  }
  return r;
}

std::vector<EgoPosition> read_ego_positions(const std::string& path) {
  const CsvTable csv(path, {"t", "ego", "x", "y"});
  std::vector<EgoPosition> out;
  out.reserve(csv.size());
  for (std::size_t i = 0; i < csv.size(); ++i) {
    out.push_back({csv.text(i, "ego"), csv.text(i, "t"), Point2(csv.number(i, "x"), csv.number(i, "y"))});
  }
  return out;
}

ReplayAgreement compare_ego_positions(const std::vector<EgoPosition>& recorded,
                                      const std::vector<EgoPosition>& replayed) {
  std::map<std::pair<std::string, std::string>, Point2> at;
  for (const auto& p : replayed) at[{p.ego, p.t}] = p.position;
  std::map<std::pair<std::string, std::string>, Point2> before;
  for (const auto& p : recorded) before[{p.ego, p.t}] = p.position;
  ReplayAgreement a;
  a.recorded = before.size();
  for (const auto& [key, p] : before) {
    const auto it = at.find(key);
    if (it == at.end()) continue;
    ++a.matched;
    a.largest_difference_m =
        std::max(a.largest_difference_m, std::hypot(it->second.x() - p.x(), it->second.y() - p.y()));
  }
  return a;
}

void fill_true_steps(RunLog& log, const TrackSet& tracks, const ClosedLoopConfig& config, int horizon,
                     std::int64_t tick_ms) {
  std::map<std::string, const Track*> by_agent;
  for (const auto& t : tracks) by_agent[t.agent] = &t;
  std::vector<Point2> truth;
  for (auto& tick : log.ticks) {
    const int steps = static_cast<int>(tick.plan.size());
    const FootprintPath ego{tick.ego_now, tick.ego_heading, tick.plan, tick.ego_length, tick.ego_width};
    for (auto& pair : tick.pairs) {
      truth.assign(static_cast<std::size_t>(steps), pair.now);
      const auto it = by_agent.find(pair.track);
      if (it != by_agent.end()) {
        const auto& pts = it->second->points;
        Point2 last = pair.now;
        for (int k = 1; k <= steps && k <= horizon; ++k) {
          const std::int64_t tk = tick.t_ms + k * tick_ms;
          const auto p = std::lower_bound(pts.begin(), pts.end(), tk,
                                          [](const TrackPoint& q, std::int64_t t) { return q.t_ms < t; });
          if (p != pts.end() && p->t_ms == tk) last = Point2(p->x, p->y);
          truth[static_cast<std::size_t>(k - 1)] = last;
        }
      }
      const FootprintPath other{pair.now, pair.heading, truth, pair.length, pair.width};
      pair.true_step = first_conflict_step(ego, other, config.warnings);
    }
  }
}

SsmExtremes read_ssm_extremes(const std::string& path) {
  SsmExtremes e;
  std::ifstream in(path);
  if (!in) return e;
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  auto scan = [&](const char* tag, bool keep_min, std::optional<double>& out) {
    const std::regex re(std::string("<") + tag + "[^>]*\\bvalue=\"([^\"]+)\"");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it) {
      char* end = nullptr;
      const std::string v = (*it)[1].str();
      const double x = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || !std::isfinite(x)) continue;  // "NA"
      if (!out || (keep_min ? x < *out : x > *out)) out = x;
    }
  };
  scan("minTTC", true, e.min_ttc);
  scan("maxDRAC", false, e.max_drac);
  scan("PET", true, e.min_pet);
  return e;
}

RunFolder::RunFolder(std::string dir) : dir_(std::move(dir)) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (!fs::is_directory(dir_)) throw InputError(dir_ + ": cannot create the output folder: " + ec.message());
  for (const char* f : kFiles) fs::remove(fs::path(dir_) / f, ec);
  fs::remove_all(fs::path(dir_) / "inputs", ec);
}

std::string RunFolder::path(const std::string& name) const { return (fs::path(dir_) / name).string(); }

std::vector<std::string> RunFolder::keep_inputs(const SumoInputs& in, std::uint64_t seed, double step_length) const {
  const fs::path dir = fs::path(dir_) / "inputs";
  fs::create_directories(dir);
  std::vector<std::string> names;
  auto keep = [&](const std::string& file) {
    if (file.empty()) return std::string();
    const std::string name = fs::path(file).filename().string();
    fs::copy_file(file, dir / name, fs::copy_options::overwrite_existing);
    names.push_back(name);
    return name;
  };
  std::string routes, additional;
  const std::string net = keep(in.net);
  for (const auto& r : in.routes) routes += (routes.empty() ? "" : ",") + keep(r);
  for (const auto& a : in.additional) additional += (additional.empty() ? "" : ",") + keep(a);
  if (!in.config.empty()) keep(in.config);
  // For sumo-gui: the same network, traffic and seed (the ego's commands come from ego.csv).
  std::string cfg = "<configuration>\n  <input>\n    <net-file value=\"" + net + "\"/>\n";
  if (!routes.empty()) cfg += "    <route-files value=\"" + routes + "\"/>\n";
  if (!additional.empty()) cfg += "    <additional-files value=\"" + additional + "\"/>\n";
  cfg += "  </input>\n  <time>\n    <step-length value=\"" + num(step_length) + "\"/>\n  </time>\n";
  cfg += "  <random_number>\n    <seed value=\"" + std::to_string(seed) + "\"/>\n  </random_number>\n</configuration>\n";
  write_text_file_atomic((dir / "replay.sumocfg").string(), cfg);
  names.push_back("replay.sumocfg");
  return names;
}

namespace {

// ego.csv, ticks.csv, tracks.csv, collisions.csv; returns the warning ticks
// and the ego's collisions for metrics.json.
std::pair<std::vector<WarningTick>, std::size_t> write_run_csv(const RunFolder& folder, const ClosedLoopConfig& config,
                                                               const RunLog& log, const TrackSet& tracks) {
  const auto path = [&](const char* name) { return folder.path(name); };
  {
    AtomicFileWriter f(path("ego.csv"));
    auto& o = f.stream();
    o << kEgoCsvHeader << '\n';
    for (const auto& r : log.ego_rows) {
      o << seconds_text(r.t_ms) << ',' << r.ego << ',' << num(r.position.x()) << ',' << num(r.position.y()) << ','
        << num(r.heading) << ',' << num(r.speed) << ',' << num(r.accel) << ',' << num(r.commanded_speed) << ','
        << num(r.nominal_accel) << ',' << num(r.chosen_accel) << ',' << (r.warning ? 1 : 0) << ','
        << (r.signal_stop ? 1 : 0) << '\n';
    }
    f.commit();
  }
  std::vector<WarningTick> wticks;
  {
    AtomicFileWriter f(path("ticks.csv"));
    auto& o = f.stream();
    o << kTicksCsvHeader << '\n';
    for (const auto& t : log.ticks) {
      for (const auto& p : t.pairs) {
        const bool warn = is_warning(p.predicted_step, config.tick, config.warnings);
        o << seconds_text(t.t_ms) << ',' << log.ego << ',' << p.other << ',' << num(p.distance) << ','
          << p.predicted_step << ',' << p.true_step << ',' << (warn ? 1 : 0) << '\n';
        wticks.push_back({log.ego, p.other, static_cast<double>(t.t_ms) / 1000.0, p.predicted_step, p.true_step});
      }
    }
    f.commit();
  }
  write_tracks_csv(path("tracks.csv"), tracks);
  std::size_t ego_collisions = 0;
  {
    AtomicFileWriter f(path("collisions.csv"));
    auto& o = f.stream();
    o << kCollisionsCsvHeader << '\n';
    for (const auto& c : log.collisions) {
      o << num(c.t) << ',' << c.collider << ',' << c.victim << ',' << c.type << ',' << c.lane << ',' << num(c.pos)
        << ',' << (c.involves_ego ? 1 : 0) << '\n';
      if (c.involves_ego) ++ego_collisions;
    }
    f.commit();
  }

  return {std::move(wticks), ego_collisions};
}

void write_run_metrics(const RunFolder& folder, const FinishedRun& run, const RunLog& log,
                       const std::vector<WarningTick>& wticks, std::size_t ego_collisions) {
  const ClosedLoopConfig& config = *run.config;
  const ClosedLoopRunOptions& options = *run.options;
  const std::string variant = to_string(options.variant);
  const auto path = [&](const char* name) { return folder.path(name); };
  const SsmExtremes ssm = run.ssm ? read_ssm_extremes(path("ssm.xml")) : SsmExtremes{};
  const WarningMetrics wm = score_warnings(wticks, config.warnings, config.tick, log.ego_time / 3600.0);
  Json m;
  m["format"] = kClosedLoopMetricsFormat;
  m["scenario"] = run.scenario->name;
  m["seed"] = options.seed;
  m["variant"] = variant;
  m["egos"] = log.egos;
  m["ego_distance_m"] = log.ego_distance;
  m["ego_time_s"] = log.ego_time;
  m["collisions"] = ego_collisions;
  m["collisions_all"] = log.collisions.size();
  m["hard_brakes"] = log.hard_brakes;
  m["progress_m"] = log.egos == 0 ? 0.0 : log.ego_distance / static_cast<double>(log.egos);
  m["min_ttc"] = optional_number(ssm.min_ttc);
  m["max_drac"] = optional_number(ssm.max_drac);
  m["min_pet"] = optional_number(ssm.min_pet);
  std::size_t ticks = log.ticks.size();
  m["ticks"] = ticks;
  m["predicted_agents"] = {{"full", log.sources[0]}, {"ekf_short", log.sources[1]},
                           {"cv_short", log.sources[2]}, {"standstill", log.sources[3]}};
  m["warnings"] = warning_metrics_to_json(wm);
  m["ego_events"] = run.event_counts;
  m["oracle_max_error_m"] = optional_number(log.oracle_max_error_m);
  m["oracle_iterations"] = options.oracle_iterations;
  m["replayed"] = !options.replay_commands.empty();
  m["replay_missing_commands"] = log.replay_missing;
  m["tick_cost_us"] = nullptr;  // timings live in timing.json
  write_text_file_atomic(path("metrics.json"), dump_json(m) + "\n");

}

void write_run_timing(const RunFolder& folder, const FinishedRun& run) {
  Json timing;
  timing["format"] = "trajfuse.timing/1";
  Json wall = run.timing;
  wall["total"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - run.total_seconds_start).count();
  timing["wall_seconds"] = wall;
  const auto& c = run.tick_costs_us;
  timing["tick_cost_us"] = c.empty() ? Json(nullptr)
                                     : Json{{"ticks", c.size()},
                                            {"mean", std::accumulate(c.begin(), c.end(), 0.0) / static_cast<double>(c.size())},
                                            {"p50", percentile(c, 0.5)},
                                            {"p99", percentile(c, 0.99)},
                                            {"max", *std::max_element(c.begin(), c.end())}};
  timing["simulated_seconds"] = run.end_s - run.begin_s;
  // A run forked from its study (common/process.hpp) skips loading trajfuse: cheaper, same outputs.
  timing["process"] = is_forked_child() ? "forked" : "exec";
  write_text_file_atomic(folder.path("timing.json"), timing.dump(2) + "\n");

}

void write_run_manifest(const RunFolder& folder, const FinishedRun& run, const RunLog& log) {
  const ClosedLoopConfig& config = *run.config;
  const ClosedLoopRunOptions& options = *run.options;
  const std::string variant = to_string(options.variant);
  const Json scenario_json = scenario_to_json(*run.scenario);
  const Json resolved = {{"scenario", scenario_json},
                         {"sim", sim_config_to_json(*run.sim)},
                         {"closed_loop", closed_loop_config_to_json(config)},
                         {"variant", variant},
                         {"replay", !options.replay_commands.empty()}};
  Json man;
  man["format"] = kClosedLoopRunFormat;
  man["scenario"] = run.scenario->name;
  man["seed"] = options.seed;
  man["variant"] = variant;
  man["provenance"] = {{"trajfuse_version", kVersion},
                       {"git_commit", kGitCommit},
                       {"build_type", kBuildType},
                       {"config_file", options.config_file},
                       {"scenario_file", run.scenario->file},
                       {"baseline_checkpoint", options.baseline_checkpoint},
                       {"fusion_checkpoint", options.fusion_checkpoint},
                       {"external_command", options.external_command},
                       {"replay_commands", options.replay_commands},
                       {"oracle_truth", options.oracle_truth}};
  // Named only when given, so that runs on the built-in settings keep their manifest.
  if (!options.sim_config_file.empty()) man["provenance"]["sim_config_file"] = options.sim_config_file;
  man["config_hash"] = sha256_hex(dump_json(resolved));
  man["sumo_version"] = run.sumo_version;
  man["seeds"] = {{"sumo", options.seed}, {"stressors", options.seed}, {"perception", options.seed}};
  man["sumo_inputs"] = run.inputs;
  std::vector<std::string> files = {"metrics.json", "ego.csv", "ticks.csv", "tracks.csv", "collisions.csv", "timing.json", "sumo.log"};
  if (run.ssm) files.push_back("ssm.xml");
  man["files"] = files;
  man["ego"] = log.ego;
  man["stressors"] = run.stressor_counts;
  man["resolved"] = resolved;
  write_text_file_atomic(folder.path("manifest.json"), man.dump(2) + "\n");
}

}  // namespace

void RunFolder::write(const FinishedRun& run, const RunLog& log, const TrackSet& tracks) const {
  const auto [wticks, ego_collisions] = write_run_csv(*this, *run.config, log, tracks);
  write_run_metrics(*this, run, log, wticks, ego_collisions);
  write_run_timing(*this, run);
  write_run_manifest(*this, run, log);  // last: it marks the run finished
}

}  // namespace trajfuse::sim
