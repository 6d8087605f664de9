// trajfuse closed-loop: scenarios x seeds x predictor variants in closed loop
// (studies/closed_loop_study.hpp), one run in this process (closedloop/closed_loop.hpp),
// or the replay of a recorded run's ego commands (docs/closed_loop.md).
#include "apps/command.hpp"

#ifdef TRAJFUSE_WITH_SUMO
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/online_chain.hpp"
#include "apps/self_executable.hpp"
#include "closedloop/closed_loop.hpp"
#include "studies/closed_loop_study.hpp"
#include "studies/closed_loop_study_runs.hpp"
#include "closedloop/oracle_truth.hpp"
#include "scenario/scenario.hpp"
#include "scenario/scenario_overrides.hpp"
#include "scenario/sim_config.hpp"

namespace trajfuse::cli {

namespace {

namespace fs = std::filesystem;

struct ClosedLoopOptions {
  std::vector<std::string> scenarios;
  std::string seeds;
  std::vector<std::string> variants;
  std::string out;
  int jobs = 1;
  std::string config;
  std::string baseline_checkpoint, fusion_checkpoint, external;
  std::string cache_dir;
  std::optional<double> duration;
  std::vector<std::string> sets;  // --set key.path=value, as simulate's
  std::string replay;
  std::string oracle_truth;
  int oracle_iterations = 10;
  bool quiet = false;
};

// The ego positions of an ego.csv by (ego, time text).
std::map<std::pair<std::string, std::string>, std::pair<double, double>> ego_positions(const std::string& path) {
  std::map<std::pair<std::string, std::string>, std::pair<double, double>> out;
  const std::string text = read_text_file(path);
  std::size_t pos = text.find('\n');
  while (pos != std::string::npos && pos + 1 < text.size()) {
    const std::size_t end = text.find('\n', pos + 1);
    const std::string line = text.substr(pos + 1, end == std::string::npos ? std::string::npos : end - pos - 1);
    pos = end;
    const auto f = sim::split_csv_line(line);
    if (f.size() < 4) continue;
    out[{f[1], f[0]}] = {std::stod(f[2]), std::stod(f[3])};
  }
  return out;
}

// Replays RUNDIR's ego commands on the same scenario, config and seed, headless.
int run_replay(const ClosedLoopOptions& opt) {
  if (!opt.scenarios.empty() || !opt.seeds.empty() || !opt.variants.empty() || !opt.config.empty() ||
      !opt.baseline_checkpoint.empty() || !opt.fusion_checkpoint.empty() || !opt.external.empty() || opt.duration ||
      !opt.sets.empty()) {
    throw InputError("--replay takes its scenario, seed, variant and config from the run folder: give only --out "
                     "(and --cache-dir)");
  }
  const fs::path run(opt.replay);
  const std::string manifest_path = (run / "manifest.json").string();
  if (!fs::is_regular_file(manifest_path)) {
    throw InputError("--replay " + opt.replay + ": not a finished closed-loop run (no manifest.json)");
  }
  const nlohmann::json m = read_json_file(manifest_path);
  if (m.value("format", std::string()) != sim::kClosedLoopRunFormat || !m.contains("resolved")) {
    throw InputError(manifest_path + ": not a " + std::string(sim::kClosedLoopRunFormat) + " manifest");
  }
  const auto& resolved = m["resolved"];
  const auto& prov = m["provenance"];
  const std::string scenario_file = prov.value("scenario_file", std::string());
  // The resolved JSON is in the YAML files' nesting, so the strict readers take it back.
  sim::Scenario scenario = sim::scenario_from_yaml(resolved.at("scenario").dump(), manifest_path + " (resolved.scenario)",
                                                   scenario_file.empty() ? run.string()
                                                                         : fs::path(scenario_file).parent_path().string());
  scenario.file = scenario_file;
  const sim::SimConfig sim_config = sim::sim_config_from_yaml(resolved.at("sim").dump(), manifest_path + " (resolved.sim)");
  const sim::ClosedLoopConfig config =
      sim::closed_loop_config_from_yaml(resolved.at("closed_loop").dump(), manifest_path + " (resolved.closed_loop)");

  sim::ClosedLoopRunOptions o;
  o.seed = m.at("seed").get<std::uint64_t>();
  o.variant = parse_online_variant(m.at("variant").get<std::string>());
  o.baseline_checkpoint = prov.value("baseline_checkpoint", std::string());
  o.fusion_checkpoint = prov.value("fusion_checkpoint", std::string());
  o.external_command = prov.value("external_command", std::string());
  o.config_file = prov.value("config_file", std::string());
  o.cache_dir = opt.cache_dir;
  o.out_dir = opt.out;
  o.replay_commands = (run / "ego.csv").string();
  sim::run_closed_loop(scenario, sim_config, config, o);

  // How closely the replayed ego followed the recording.
  const auto before = ego_positions((run / "ego.csv").string());
  const auto after = ego_positions((fs::path(opt.out) / "ego.csv").string());
  double worst = 0.0;
  std::size_t matched = 0;
  for (const auto& [key, p] : before) {
    const auto it = after.find(key);
    if (it == after.end()) continue;
    ++matched;
    worst = std::max(worst, std::hypot(it->second.first - p.first, it->second.second - p.second));
  }
  std::cout << "replayed " << m.at("scenario").get<std::string>() << " seed " << o.seed << " (" << to_string(o.variant)
            << "): " << matched << " of " << before.size() << " ego steps matched, largest position difference "
            << format_double(worst) << " m -> " << opt.out << "\n";
  return 0;
}

// The truth of an oracle run: iterated recorded-truth runs (closedloop/oracle_truth.hpp)
// in OUT/oracle_iterations/; only the last one, the final run's truth, is kept.
std::string oracle_fixed_point(const ClosedLoopOptions& opt, const sim::PlannedRun& r, sim::ClosedLoopRunOptions& o) {
  sim::OracleIterationRequest req;
  req.base_argv = {self_executable(), "closed-loop", "--scenario", r.scenario_file, "--seeds", std::to_string(r.key.seed)};
  if (!opt.config.empty()) req.base_argv.insert(req.base_argv.end(), {"--config", opt.config});
  if (opt.duration) req.base_argv.insert(req.base_argv.end(), {"--duration", format_double(*opt.duration)});
  if (!opt.cache_dir.empty()) req.base_argv.insert(req.base_argv.end(), {"--cache-dir", opt.cache_dir});
  for (const auto& text : opt.sets) req.base_argv.insert(req.base_argv.end(), {"--set", text});
  req.work_dir = (fs::path(opt.out) / "oracle_iterations").string();
  req.max_iterations = opt.oracle_iterations;
  std::error_code ec;
  fs::remove_all(req.work_dir, ec);
  const sim::OracleIterationResult res = sim::iterate_oracle(req);
  for (const auto& e : fs::directory_iterator(req.work_dir)) {
    if (e.path() != fs::path(res.last_dir)) fs::remove_all(e.path(), ec);
  }
  o.oracle_iterations = res.iterations + 1;  // the run about to be made is one more
  if (!res.converged && !opt.quiet) {
    std::cerr << "trajfuse closed-loop: " << sim::run_label(r.key) << ": the oracle did not reach its fixed point in "
              << res.iterations << " iterations (forecast error " << format_double(res.error_m)
              << " m); the run uses the last one\n";
  }
  return res.last_dir;
}

int run_closed_loop_command(const ClosedLoopOptions& opt) {
  if (!opt.replay.empty()) return run_replay(opt);
  if (opt.scenarios.empty()) throw InputError("--scenario: required (or --replay RUNDIR)");
  if (opt.seeds.empty()) throw InputError("--seeds: required, e.g. --seeds 1..20");
  if (opt.variants.empty()) throw InputError("--predictor: required, e.g. --predictor cv,baseline,fused");

  sim::StudyRequest req;
  req.scenario_files = opt.scenarios;
  req.seeds = opt.seeds;
  req.variants = opt.variants;
  req.out_dir = opt.out;
  req.jobs = opt.jobs;
  req.config_file = opt.config;
  req.baseline_checkpoint = opt.baseline_checkpoint;
  req.fusion_checkpoint = opt.fusion_checkpoint;
  req.external_command = opt.external;
  req.cache_dir = opt.cache_dir;
  req.duration = opt.duration;
  req.sets = opt.sets;
  req.executable = self_executable();
  if (!opt.quiet) req.progress = [](const std::string& line) { std::cerr << "trajfuse closed-loop: " << line << '\n'; };
  const sim::StudyPlan plan = sim::plan_study(req);  // everything validated before anything runs

  if (!opt.oracle_truth.empty() && (!sim::is_single_run(plan) || plan.runs.front().key.variant != "oracle")) {
    throw InputError("--oracle-truth: only for a single run (one scenario, one seed) of the variant oracle");
  }
  if (sim::is_single_run(plan)) {
    const sim::PlannedRun& r = plan.runs.front();
    sim::ClosedLoopRunOptions o;
    o.seed = r.key.seed;
    o.variant = parse_online_variant(r.key.variant);
    if (r.key.variant == "baseline" || r.key.variant == "fused") o.baseline_checkpoint = opt.baseline_checkpoint;
    if (r.key.variant == "fused") o.fusion_checkpoint = opt.fusion_checkpoint;
    if (r.key.variant == "external") o.external_command = opt.external;
    o.cache_dir = opt.cache_dir;
    o.out_dir = opt.out;
    o.config_file = opt.config;
    o.duration = opt.duration;
    o.oracle_truth = opt.oracle_truth;
    if (r.key.variant == "oracle" && opt.oracle_truth.empty() && opt.oracle_iterations > 0) {
      o.oracle_truth = oracle_fixed_point(opt, r, o);
    }
    std::vector<sim::ScenarioOverride> overrides;
    for (const auto& text : opt.sets) overrides.push_back(sim::parse_override(text));
    sim::run_closed_loop(sim::load_scenario_with_overrides(r.scenario_file, overrides), sim::SimConfig{}, plan.config, o);
    if (!opt.quiet) std::cerr << "trajfuse closed-loop: " << sim::run_label(r.key) << " -> " << opt.out << '\n';
    return 0;
  }

  const sim::StudyOutcome outcome = sim::run_study(req, plan);
  for (const auto& f : outcome.failures) std::cerr << "trajfuse closed-loop: " << f << '\n';
  std::cout << "closed-loop study: " << outcome.planned << " runs (" << outcome.reused << " kept from before, "
            << outcome.ran << " run now, " << outcome.failed << " failed) -> "
            << (fs::path(opt.out) / "closed_loop.md").string() << "\n";
  if (outcome.failed > 0) {
    throw RuntimeFailure(std::to_string(outcome.failed) + " of " + std::to_string(outcome.planned) +
                         " runs failed (each named above with its rerun command); the others are kept and "
                         "aggregated in " + opt.out);
  }
  return 0;
}

}  // namespace

void add_closed_loop_command(CLI::App& app, CommandSet& commands) {
  auto opt = std::make_shared<ClosedLoopOptions>();
  CLI::App* sub = app.add_subcommand(
      "closed-loop", "scenarios x seeds x predictor variants in closed loop -> collisions, warnings, report");
  sub->add_option("--scenario", opt->scenarios, "scenario YAML file(s), comma-separated (scenarios/conflict_*.yaml)")
      ->delimiter(',');
  sub->add_option("--seeds", opt->seeds, "seed N or inclusive range A..B, the same for every variant (paired)");
  sub->add_option("--predictor", opt->variants,
                  "online variant(s), comma-separated: none, cv, ekf_mean, baseline, fused, external, oracle")
      ->delimiter(',');
  sub->add_option("--out", opt->out, "output folder (a run folder for one run, else the study folder)")->required();
  sub->add_option("--jobs", opt->jobs, "runs at once, each its own process (default 1)");
  sub->add_option("--config", opt->config, "closed-loop config YAML (default: built-in, = configs/closed_loop.yaml)");
  sub->add_option("--baseline-checkpoint", opt->baseline_checkpoint,
                  "context_net checkpoint (trajfuse train-baseline) for baseline and fused");
  sub->add_option("--fusion-checkpoint", opt->fusion_checkpoint, "fusion checkpoint (trajfuse train-fusion) for fused");
  sub->add_option("--external", opt->external, "command of the external predictor (docs/external_predictor.md)");
  sub->add_option("--cache-dir", opt->cache_dir,
                  "where compiled scenarios are kept (default: $TRAJFUSE_CACHE_DIR or ~/.cache/trajfuse)");
  sub->add_option_function<double>(
      "--duration", [opt](double v) { opt->duration = v; }, "simulated seconds, overriding the scenarios'");
  sub->add_option("--set", opt->sets, "override a scenario key, e.g. --set stressors.ego_events.0.gap=6 (repeatable)");
  sub->add_option("--replay", opt->replay, "a run folder: replay its recorded ego commands headless into --out");
  sub->add_option("--oracle-truth", opt->oracle_truth,
                  "oracle only: an earlier run folder of the same scenario and seed whose tracks are the truth");
  sub->add_option("--oracle-iterations", opt->oracle_iterations,
                  "oracle only: at most this many recorded-truth iterations to its fixed point (default 10; 0: "
                  "the saveState look-ahead)");
  sub->add_flag("--quiet", opt->quiet, "no progress lines");
  commands.add(sub, [opt] { return run_closed_loop_command(*opt); });
}

}  // namespace trajfuse::cli

#else  // built without the SUMO harness (TRAJFUSE_WITH_SUMO=OFF)
#include "predictor/errors.hpp"

namespace trajfuse::cli {
void add_closed_loop_command(CLI::App& app, CommandSet& commands) {
  CLI::App* sub = app.add_subcommand("closed-loop", "closed-loop study in SUMO (needs SUMO)");
  sub->allow_extras();
  commands.add(sub, []() -> int { throw RuntimeFailure("this trajfuse was built without SUMO (TRAJFUSE_WITH_SUMO=OFF)"); });
}
}  // namespace trajfuse::cli
#endif
