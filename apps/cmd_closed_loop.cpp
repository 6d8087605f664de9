// trajfuse closed-loop: scenarios x seeds x predictor variants in closed loop
// (studies/closed_loop_study.hpp), one run in this process (closedloop/closed_loop.hpp),
// or the replay of a recorded run's ego commands (docs/closed_loop.md).
#include "apps/command.hpp"

#ifdef TRAJFUSE_WITH_SUMO
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/online_chain.hpp"
#include "apps/self_executable.hpp"
#include "closedloop/closed_loop.hpp"
#include "closedloop/closed_loop_replay.hpp"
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
  std::string sim_config;
  std::string baseline_checkpoint, fusion_checkpoint, external;
  std::string cache_dir;
  std::optional<double> duration;
  std::vector<std::string> sets;  // --set key.path=value, as simulate's
  std::string replay;
  std::string oracle_truth;
  int oracle_iterations = 10;
  bool oracle_iterations_given = false;  // passed on to a study's oracle runs only when given
  double run_timeout = sim::kDefaultChildTimeout;  // s per child run (study runs, oracle iterations)
  bool quiet = false;
};

// Replays RUNDIR's ego commands on the same scenario, config and seed, headless.
int run_replay(const ClosedLoopOptions& opt) {
  if (!opt.scenarios.empty() || !opt.seeds.empty() || !opt.variants.empty() || !opt.config.empty() ||
      !opt.sim_config.empty() || !opt.baseline_checkpoint.empty() || !opt.fusion_checkpoint.empty() ||
      !opt.external.empty() || opt.duration || !opt.sets.empty()) {
    throw InputError("--replay takes its scenario, seed, variant and config from the run folder: give only --out "
                     "(and --cache-dir)");
  }
  const sim::ReplayOutcome r = sim::replay_closed_loop(opt.replay, opt.out, opt.cache_dir);
  std::cout << "replayed " << r.scenario << " seed " << r.seed << " (" << to_string(r.variant)
            << "): " << r.agreement.matched << " of " << r.agreement.recorded
            << " ego steps matched, largest position difference " << format_double(r.agreement.largest_difference_m)
            << " m -> " << opt.out << "\n";
  return 0;
}

// The truth of an oracle run: iterated recorded-truth runs (closedloop/oracle_truth.hpp)
// in OUT/oracle_iterations/, each a child given this command's own options.
std::string oracle_fixed_point(const ClosedLoopOptions& opt, const sim::PlannedRun& r, sim::ClosedLoopRunOptions& o) {
  sim::OracleIterationRequest req;
  req.base_argv = {self_executable(), "closed-loop", "--scenario", r.scenario_file, "--seeds", std::to_string(r.key.seed)};
  if (!opt.config.empty()) req.base_argv.insert(req.base_argv.end(), {"--config", opt.config});
  if (!opt.sim_config.empty()) req.base_argv.insert(req.base_argv.end(), {"--sim-config", opt.sim_config});
  if (opt.duration) req.base_argv.insert(req.base_argv.end(), {"--duration", format_double(*opt.duration)});
  if (!opt.cache_dir.empty()) req.base_argv.insert(req.base_argv.end(), {"--cache-dir", opt.cache_dir});
  for (const auto& text : opt.sets) req.base_argv.insert(req.base_argv.end(), {"--set", text});
  req.work_dir = (fs::path(opt.out) / "oracle_iterations").string();
  req.max_iterations = opt.oracle_iterations;
  req.limits.timeout = opt.run_timeout;
  const sim::OracleIterationResult res = sim::iterate_oracle(req);
  o.oracle_iterations = res.iterations + 1;  // the run about to be made is one more
  if (!res.converged && !opt.quiet) {
    std::cerr << "trajfuse closed-loop: " << sim::run_label(r.key) << ": the oracle did not reach its fixed point in "
              << res.iterations << " iterations (forecast error " << format_double(res.error_m)
              << " m); the run uses the last one\n";
  }
  return res.last_dir;
}

// One scenario, seed and variant, in this process.
int run_single(const ClosedLoopOptions& opt, const sim::StudyPlan& plan) {
  const sim::PlannedRun& r = plan.runs.front();
  sim::ClosedLoopRunOptions o;
  o.seed = r.key.seed;
  o.variant = parse_online_variant(r.key.variant);
  if (o.variant == OnlineVariant::baseline || o.variant == OnlineVariant::fused) {
    o.baseline_checkpoint = opt.baseline_checkpoint;
  }
  if (o.variant == OnlineVariant::fused) o.fusion_checkpoint = opt.fusion_checkpoint;
  if (o.variant == OnlineVariant::external) o.external_command = opt.external;
  o.cache_dir = opt.cache_dir;
  o.out_dir = opt.out;
  o.config_file = opt.config;
  o.sim_config_file = opt.sim_config;
  o.duration = opt.duration;
  o.oracle_truth = opt.oracle_truth;
  if (o.variant == OnlineVariant::oracle && opt.oracle_truth.empty() && opt.oracle_iterations > 0) {
    o.oracle_truth = oracle_fixed_point(opt, r, o);
  }
  std::vector<sim::ScenarioOverride> overrides;
  for (const auto& text : opt.sets) overrides.push_back(sim::parse_override(text));
  sim::run_closed_loop(sim::load_scenario_with_overrides(r.scenario_file, overrides), plan.sim, plan.config, o);
  if (!opt.quiet) std::cerr << "trajfuse closed-loop: " << sim::run_label(r.key) << " -> " << opt.out << '\n';
  return 0;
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
  req.sim_config_file = opt.sim_config;
  req.baseline_checkpoint = opt.baseline_checkpoint;
  req.fusion_checkpoint = opt.fusion_checkpoint;
  req.external_command = opt.external;
  req.cache_dir = opt.cache_dir;
  req.duration = opt.duration;
  req.sets = opt.sets;
  if (opt.oracle_iterations_given) req.oracle_iterations = opt.oracle_iterations;
  req.executable = self_executable();
  req.run_timeout = opt.run_timeout;
  if (!opt.quiet) req.progress = [](const std::string& line) { std::cerr << "trajfuse closed-loop: " << line << '\n'; };
  const sim::StudyPlan plan = sim::plan_study(req);  // everything validated before anything runs

  if (!opt.oracle_truth.empty() &&
      (!sim::is_single_run(plan) || parse_online_variant(plan.runs.front().key.variant) != OnlineVariant::oracle)) {
    throw InputError("--oracle-truth: only for a single run (one scenario, one seed) of the variant oracle");
  }
  if (sim::is_single_run(plan)) return run_single(opt, plan);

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
  sub->add_option("--run-timeout", opt->run_timeout,
                  "s per run (and per oracle iteration), each a child process whose process group is then killed "
                  "(default 1800)");
  sub->add_option("--config", opt->config, "closed-loop config YAML (default: built-in, = configs/closed_loop.yaml)");
  sub->add_option("--sim-config", opt->sim_config,
                  "harness config YAML (default: built-in, = configs/sim.yaml), as for trajfuse simulate");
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
  sub->add_option_function<int>(
      "--oracle-iterations",
      [opt](int v) {
        opt->oracle_iterations = v;
        opt->oracle_iterations_given = true;
      },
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
