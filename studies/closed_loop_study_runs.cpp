#include "studies/closed_loop_study_runs.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "closedloop/closed_loop.hpp"
#include "formats/csv.hpp"

namespace trajfuse::sim {

namespace fs = std::filesystem;
using nlohmann::json;

std::string run_label(const RunKey& k) { return k.scenario + "/" + k.variant + "/seed-" + std::to_string(k.seed); }

namespace {

// The scenario of a manifest: a name, or an object carrying one.
std::string manifest_scenario(const json& m) {
  const auto& s = m.at("scenario");
  if (s.is_string()) return s.get<std::string>();
  return s.at("name").get<std::string>();
}

std::optional<double> optional_number(const json& j, const char* key) {
  if (!j.contains(key) || j.at(key).is_null()) return std::nullopt;
  return j.at(key).get<double>();
}

RunMetrics read_metrics(const std::string& path) {
  const json j = read_json_file(path);
  try {
    if (j.value("format", std::string()) != kClosedLoopMetricsFormat) {
      throw InputError(path + ": format is not " + std::string(kClosedLoopMetricsFormat));
    }
    RunMetrics m;
    m.key.scenario = j.at("scenario").get<std::string>();
    m.key.variant = j.at("variant").get<std::string>();
    m.key.seed = j.at("seed").get<std::uint64_t>();
    m.egos = j.at("egos").get<int>();
    m.ego_distance_m = j.at("ego_distance_m").get<double>();
    m.ego_time_s = j.at("ego_time_s").get<double>();
    m.collisions = j.at("collisions").get<std::int64_t>();
    m.collisions_all = j.at("collisions_all").get<std::int64_t>();
    m.hard_brakes = j.at("hard_brakes").get<std::int64_t>();
    m.progress_m = j.at("progress_m").get<double>();
    m.min_ttc = optional_number(j, "min_ttc");
    m.max_drac = optional_number(j, "max_drac");
    m.min_pet = optional_number(j, "min_pet");
    m.ticks = j.at("ticks").get<std::int64_t>();
    const json& pa = j.at("predicted_agents");
    m.predicted_agents = {pa.at("full").get<std::int64_t>(), pa.at("ekf_short").get<std::int64_t>(),
                          pa.at("cv_short").get<std::int64_t>(), pa.at("standstill").get<std::int64_t>()};
    return m;
  } catch (const json::exception& e) {
    throw InputError(path + ": " + e.what());
  }
}

}  // namespace

bool run_is_complete(const std::string& dir, const RunKey& expected) {
  const fs::path manifest = fs::path(dir) / "manifest.json";
  std::error_code ec;
  if (!fs::is_regular_file(manifest, ec)) return false;
  try {
    const json m = read_json_file(manifest.string());
    return m.value("format", std::string()) == kClosedLoopRunFormat && manifest_scenario(m) == expected.scenario &&
           m.at("variant").get<std::string>() == expected.variant &&
           m.at("seed").get<std::uint64_t>() == expected.seed;
  } catch (const std::exception&) {
    return false;  // unreadable or foreign: redo the run
  }
}

RunRecord read_run_folder(const std::string& dir) {
  const fs::path d(dir);
  if (!fs::is_regular_file(d / "manifest.json")) {
    throw InputError(dir + ": not a finished closed-loop run (no manifest.json)");
  }
  RunRecord r;
  r.dir = dir;
  r.metrics = read_metrics((d / "metrics.json").string());

  const CsvTable ticks((d / "ticks.csv").string(),
                       {"t", "ego", "other", "distance", "predicted_step", "true_step", "warning"});
  r.ticks.reserve(ticks.size());
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    RunTick t;
    t.t = ticks.number(i, "t");
    t.ego = ticks.text(i, "ego");
    t.other = ticks.text(i, "other");
    t.distance = ticks.number(i, "distance");
    t.predicted_step = ticks.integer(i, "predicted_step");
    t.true_step = ticks.integer(i, "true_step");
    t.warning = ticks.flag(i, "warning");
    r.ticks.push_back(std::move(t));
  }

  const CsvTable col((d / "collisions.csv").string(),
                     {"t", "collider", "victim", "type", "lane", "pos", "involves_ego"});
  for (std::size_t i = 0; i < col.size(); ++i) {
    CollisionRow c;
    c.t = col.number(i, "t");
    c.collider = col.text(i, "collider");
    c.victim = col.text(i, "victim");
    c.type = col.text(i, "type");
    c.lane = col.text(i, "lane");
    c.pos = col.number(i, "pos");
    c.involves_ego = col.flag(i, "involves_ego");
    r.collisions.push_back(std::move(c));
  }

  const CsvTable ego((d / "ego.csv").string(), {"t", "ego"});
  for (std::size_t i = 0; i < ego.size(); ++i) r.egos.insert(ego.text(i, "ego"));
  return r;
}

}  // namespace trajfuse::sim
