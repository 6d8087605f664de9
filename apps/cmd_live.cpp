// trajfuse live: every vehicle of a running SUMO scenario predicted every
// 0.5 s tick (closedloop/live.hpp).
#include "apps/command.hpp"

#ifdef TRAJFUSE_WITH_SUMO
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/scenario_options.hpp"
#include "closedloop/live.hpp"
#include "predictor/errors.hpp"
#include "predictor/path_guard.hpp"
#include "predictor/predictor_config.hpp"

namespace trajfuse::cli {

namespace {

struct LiveOptions : ScenarioOptions {
  std::string out;
  std::string predictor = "fused";
  std::string baseline = "cv";
  std::string baseline_config, baseline_checkpoint, external;
  std::string fusion_checkpoint;
  std::string config, sim_config, predictor_config;
  std::vector<std::string> egos;
  double radius = 0.0;
  bool has_radius = false;
  std::string state_read = "getters";
  std::string pipeline = "off";
  std::optional<double> sumo_step_length, action_step_length;  // not given: the sim config's, every step
  std::optional<int> sumo_threads;
  std::string cache_dir;
  bool quiet = false;
};

int run_live_command(const LiveOptions& opt) {
  PathGuard()
      .input("--baseline-config", opt.baseline_config)
      .input("--baseline-checkpoint", opt.baseline_checkpoint)
      .input("--fusion-checkpoint", opt.fusion_checkpoint)
      .input("--config", opt.config)
      .input("--sim-config", opt.sim_config)
      .input("--predictor-config", opt.predictor_config)
      .output_dir("--out", opt.out)
      .check();
  if (opt.egos.empty() != !opt.has_radius) throw InputError("--egos and --radius go together");
  sim::LiveRequest req;
  req.scenario = scenario_from_options(opt);
  req.sim = opt.sim_config.empty() ? sim::SimConfig{} : sim::load_sim_config(opt.sim_config);
  req.sim_config_file = opt.sim_config;
  req.config = sim::load_closed_loop_config(opt.config);
  req.config_file = opt.config;
  req.predictor = opt.predictor_config.empty() ? PredictorConfig{} : load_predictor_config(opt.predictor_config);
  req.predictor_config_file = opt.predictor_config;
  req.variant = parse_online_variant(opt.predictor);
  req.baseline = opt.baseline;
  req.baseline_options = opt.baseline_config.empty() ? BaselineOptions{} : load_baseline_options(opt.baseline_config);
  req.baseline_config_file = opt.baseline_config;
  if (!opt.baseline_checkpoint.empty()) req.baseline_options.checkpoint = opt.baseline_checkpoint;
  if (!opt.external.empty()) req.baseline_options.external.command = opt.external;
  req.fusion_checkpoint = opt.fusion_checkpoint;
  req.selection.egos = opt.egos;
  req.selection.radius = opt.radius;
  if (opt.has_radius && !(opt.radius > 0)) throw InputError("--radius: must be > 0 (m)");
  req.state_read = sim::parse_state_read(opt.state_read);
  req.pipeline = opt.pipeline == "on";
  // SUMO's stepping cost (bench/README.md, "Real time at 5,000 vehicles"):
  // each a trade of SUMO's fidelity for speed, none on by default.
  if (opt.sumo_step_length) {
    // The sim config's own rules (positive, whole milliseconds, dividing the recording period).
    req.sim.step_length = *opt.sumo_step_length;
    req.sim.validate("--sumo-step-length");
  }
  if (opt.action_step_length) {
    // SUMO would round a non-multiple to one, with only a warning in sumo.log.
    const double a = *opt.action_step_length;
    const double steps = a / req.sim.step_length;
    if (!(steps >= 1.0 - 1e-9 && steps <= 1e6) || std::abs(steps - std::round(steps)) > 1e-6) {
      char what[160];
      std::snprintf(what, sizeof what, "--action-step-length: %g s is not a whole number (1 to 1e6) of SUMO steps (%g s)",
                    a, req.sim.step_length);
      throw InputError(what);
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", a);
    req.sumo_args.insert(req.sumo_args.end(), {"--default.action-step-length", buf});
  }
  if (opt.sumo_threads) {
    if (*opt.sumo_threads < 1) throw InputError("--sumo-threads: must be at least 1");
    req.sumo_args.insert(req.sumo_args.end(), {"--threads", std::to_string(*opt.sumo_threads)});
  }
  req.seed = static_cast<std::uint64_t>(opt.seed);
  req.out_dir = opt.out;
  req.cache_dir = opt.cache_dir;
  const bool terminal = !opt.quiet && ::isatty(STDERR_FILENO);
  const std::string label = req.scenario.name + " seed " + std::to_string(opt.seed);
  if (terminal) {
    req.progress = [label](const sim::RunProgress& p) {
      std::fprintf(stderr, "\rtrajfuse live: %s  t=%.0f/%.0f s  %zu vehicles   ", label.c_str(), p.time, p.end,
                   p.vehicles);
      std::fflush(stderr);
    };
  }
  const sim::LiveSummary sum = sim::run_live(req);
  if (!opt.quiet) {
    std::fprintf(stderr, "%strajfuse live: %s  %zu ticks, %zu predictions (up to %zu vehicles), %zu warnings -> %s (%.1f s)\n",
                 terminal ? "\r" : "", label.c_str(), sum.ticks, sum.predictions, sum.max_vehicles, sum.warnings,
                 opt.out.c_str(), sum.wall_seconds);
  }
  return 0;
}

}  // namespace

void add_live_command(CLI::App& app, CommandSet& commands) {
  auto opt = std::make_shared<LiveOptions>();
  CLI::App* sub = app.add_subcommand(
      "live", "every vehicle of a SUMO scenario predicted every 0.5 s tick (baseline, EKF, fusion), ego warnings");
  add_scenario_options(sub, opt);
  sub->add_option("--out", opt->out, "output folder (created; an earlier complete run in it is replaced only on success)")
      ->required();
  sub->add_option("--predictor", opt->predictor,
                  "online variant: fused (default; needs --fusion-checkpoint), baseline, ekf_mean, cv, none");
  sub->add_option("--baseline", opt->baseline, "baseline predictor for baseline and fused: cv (default), context_net, "
                                               "external, ... (as trajfuse predict)");
  sub->add_option("--baseline-config", opt->baseline_config, "baselines config YAML (configs/baselines.yaml)");
  sub->add_option("--baseline-checkpoint", opt->baseline_checkpoint, "context_net checkpoint (trajfuse train-baseline)");
  sub->add_option("--external", opt->external, "command of an external baseline (docs/external_predictor.md)");
  sub->add_option("--fusion-checkpoint", opt->fusion_checkpoint, "fusion checkpoint (trajfuse train-fusion) for fused");
  sub->add_option("--config", opt->config, "closed-loop config YAML, its warnings section (default: built-in)");
  sub->add_option("--sim-config", opt->sim_config, "harness config YAML (default: built-in, = configs/sim.yaml)");
  sub->add_option("--predictor-config", opt->predictor_config, "predictor config YAML (default: configs/predictor.yaml's values)");
  sub->add_option("--egos", opt->egos, "vehicle ids: predict only within --radius of these, and warn for them")
      ->delimiter(',');
  sub->add_option_function<double>(
      "--radius", [opt](double v) {
        opt->radius = v;
        opt->has_radius = true;
      },
      "m around any ego (with --egos)");
  sub->add_option("--state-read", opt->state_read, "how vehicle states are read: getters (default) or subscriptions")
      ->check(CLI::IsMember({"getters", "subscriptions"}));
  sub->add_option("--pipeline", opt->pipeline,
                  "on: SUMO steps to the next tick while this tick is predicted, on a second thread (for a free "
                  "second core); off (default): one thread; the same outputs")
      ->check(CLI::IsMember({"on", "off"}));
  sub->add_option("--sumo-step-length", opt->sumo_step_length,
                  "s, SUMO's step (default: the sim config's, 0.1); 0.5 = one step per tick, cheaper, coarser driving");
  sub->add_option("--action-step-length", opt->action_step_length,
                  "s, SUMO's --default.action-step-length: how often drivers decide (default: every step)");
  sub->add_option("--sumo-threads", opt->sumo_threads, "SUMO's --threads (default: SUMO's, 1)");
  sub->add_option("--cache-dir", opt->cache_dir,
                  "where compiled scenarios are kept (default: $TRAJFUSE_CACHE_DIR or ~/.cache/trajfuse)");
  sub->add_flag("--quiet", opt->quiet, "no progress or summary line");
  commands.add(sub, [opt] { return run_live_command(*opt); });
}

}  // namespace trajfuse::cli

#else  // built without the SUMO harness (TRAJFUSE_WITH_SUMO=OFF)
#include "predictor/errors.hpp"

namespace trajfuse::cli {
void add_live_command(CLI::App& app, CommandSet& commands) {
  CLI::App* sub = app.add_subcommand("live", "every vehicle of a SUMO scenario predicted live (needs SUMO)");
  sub->allow_extras();
  commands.add(sub, []() -> int { throw RuntimeFailure("this trajfuse was built without SUMO (TRAJFUSE_WITH_SUMO=OFF)"); });
}
}  // namespace trajfuse::cli
#endif
