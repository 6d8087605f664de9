#include "closedloop/closed_loop_replay.hpp"

#include <filesystem>

#include "closedloop/closed_loop.hpp"
#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "scenario/scenario.hpp"
#include "scenario/sim_config.hpp"

namespace trajfuse::sim {

namespace fs = std::filesystem;

ReplayOutcome replay_closed_loop(const std::string& run_dir, const std::string& out_dir,
                                 const std::string& cache_dir) {
  const fs::path run(run_dir);
  const std::string manifest_path = (run / "manifest.json").string();
  if (!fs::is_regular_file(manifest_path)) {
    throw InputError("--replay " + run_dir + ": not a finished closed-loop run (no manifest.json)");
  }
  const nlohmann::json m = read_json_file(manifest_path);
  if (m.value("format", std::string()) != kClosedLoopRunFormat || !m.contains("resolved")) {
    throw InputError(manifest_path + ": not a " + std::string(kClosedLoopRunFormat) + " manifest");
  }
  const auto& resolved = m["resolved"];
  const auto& prov = m["provenance"];
  const std::string scenario_file = prov.value("scenario_file", std::string());
  // The resolved JSON is in the YAML files' nesting, so the strict readers take it back.
  Scenario scenario = scenario_from_yaml(resolved.at("scenario").dump(), manifest_path + " (resolved.scenario)",
                                         scenario_file.empty() ? run.string()
                                                               : fs::path(scenario_file).parent_path().string());
  scenario.file = scenario_file;
  const SimConfig sim_config = sim_config_from_yaml(resolved.at("sim").dump(), manifest_path + " (resolved.sim)");
  const ClosedLoopConfig config =
      closed_loop_config_from_yaml(resolved.at("closed_loop").dump(), manifest_path + " (resolved.closed_loop)");

  ClosedLoopRunOptions o;
  o.seed = m.at("seed").get<std::uint64_t>();
  o.variant = parse_online_variant(m.at("variant").get<std::string>());
  o.baseline_checkpoint = prov.value("baseline_checkpoint", std::string());
  o.fusion_checkpoint = prov.value("fusion_checkpoint", std::string());
  o.external_command = prov.value("external_command", std::string());
  o.config_file = prov.value("config_file", std::string());
  o.cache_dir = cache_dir;
  o.out_dir = out_dir;
  o.replay_commands = (run / "ego.csv").string();
  run_closed_loop(scenario, sim_config, config, o);

  ReplayOutcome out;
  out.scenario = m.at("scenario").get<std::string>();
  out.seed = o.seed;
  out.variant = o.variant;
  out.agreement = compare_ego_positions(read_ego_positions(o.replay_commands),
                                        read_ego_positions((fs::path(out_dir) / "ego.csv").string()));
  return out;
}

}  // namespace trajfuse::sim
