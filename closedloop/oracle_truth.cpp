#include "closedloop/oracle_truth.hpp"

#include <algorithm>
#include <filesystem>

#include "predictor/errors.hpp"

namespace trajfuse::sim {

namespace {

std::string vehicle_of(const std::string& agent) { return agent.substr(0, agent.find('~')); }

}  // namespace

RecordedFutures::RecordedFutures(const TrackSet& tracks) {
  for (const auto& tr : tracks) {
    auto& pts = points_[vehicle_of(tr.agent)];
    for (const auto& p : tr.points) pts[p.t_ms] = Point2(p.x, p.y);
  }
}

RecordedFutures RecordedFutures::read(const std::string& run_dir) {
  const std::string path = (std::filesystem::path(run_dir) / "tracks.csv").string();
  if (!std::filesystem::is_regular_file(path)) {
    throw InputError("--oracle-truth " + run_dir + ": no tracks.csv there (give a closed-loop run folder)");
  }
  return RecordedFutures(read_tracks_csv(path));
}

std::vector<Point2> RecordedFutures::future(const std::string& vehicle, std::int64_t t_ms, std::int64_t tick_ms,
                                            int horizon, const Point2& now) const {
  std::vector<Point2> out;
  out.reserve(static_cast<std::size_t>(std::max(horizon, 0)));
  Point2 last = now;
  for (int k = 1; k <= horizon; ++k) {
    if (const Point2* p = at(vehicle, t_ms + k * tick_ms)) last = *p;
    out.push_back(last);
  }
  return out;
}

const Point2* RecordedFutures::at(const std::string& vehicle, std::int64_t t_ms) const {
  const auto v = points_.find(vehicle);
  if (v == points_.end()) return nullptr;
  const auto p = v->second.find(t_ms);
  return p == v->second.end() ? nullptr : &p->second;
}

double max_forecast_error(const std::vector<OracleForecast>& forecasts, const TrackSet& tracks, std::int64_t tick_ms) {
  const RecordedFutures truth(tracks);
  double worst = 0.0;
  for (const auto& f : forecasts) {
    for (std::size_t k = 0; k < f.steps.size(); ++k) {
      const Point2* p = truth.at(f.vehicle, f.t_ms + static_cast<std::int64_t>(k + 1) * tick_ms);
      if (p) worst = std::max(worst, (*p - f.steps[k]).norm());
    }
  }
  return worst;
}

}  // namespace trajfuse::sim

#include "predictor/json_io.hpp"
#include "common/child_runner.hpp"
#include "predictor/online_chain.hpp"

namespace trajfuse::sim {

OracleIterationResult iterate_oracle(const OracleIterationRequest& request) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::remove_all(request.work_dir, ec);  // an earlier fixed point is no truth for this one
  fs::create_directories(request.work_dir);
  OracleIterationResult result;
  for (int k = 0; k <= request.max_iterations; ++k) {
    const std::string dir = (fs::path(request.work_dir) / std::to_string(k)).string();
    std::vector<std::string> argv = request.base_argv;
    const OnlineVariant v = k == 0 ? OnlineVariant::none : OnlineVariant::oracle;
    argv.insert(argv.end(), {"--out", dir, "--quiet", "--predictor", to_string(v)});
    if (k > 0) argv.insert(argv.end(), {"--oracle-truth", result.last_dir, "--oracle-iterations", "0"});
    const ChildRun child{
        .name = "oracle iteration " + std::to_string(k), .argv = argv, .log = dir + ".log", .limits = request.limits};
    const ChildOutcome outcome = run_child(child);
    if (!outcome.ok()) throw RuntimeFailure(child_failure(child, outcome));
    result.last_dir = dir;
    if (k == 0) continue;
    result.iterations = k;
    const auto m = read_json_file((fs::path(dir) / "metrics.json").string());
    result.error_m = m.at("oracle_max_error_m").get<double>();
    if (result.error_m <= request.tolerance_m) {
      result.converged = true;
      break;
    }
  }
  // Only the last iteration is the final run's truth; the others (and the logs) go.
  for (const auto& e : fs::directory_iterator(request.work_dir)) {
    if (e.path() != fs::path(result.last_dir)) fs::remove_all(e.path(), ec);
  }
  return result;
}

}  // namespace trajfuse::sim
