// trajfuse train-baseline: samples -> frozen context_net checkpoint.
#include <chrono>
#include <iostream>
#include <memory>
#include <string>

#include "apps/command.hpp"
#include "predictor/checkpoint.hpp"
#include "predictor/context_net.hpp"
#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/path_guard.hpp"
#include "predictor/version.hpp"

namespace trajfuse::cli {

namespace {

struct TrainBaselineOptions {
  std::string train;
  std::string heldout;
  std::string out;
  std::string config;
  int epochs = 0;  // 0: the config's (the option itself must be positive)
  bool quiet = false;
};

int run_train_baseline(const TrainBaselineOptions& opt) {
  PathGuard()
      .input("--train", opt.train)
      .input("--heldout", opt.heldout)
      .input("--config", opt.config)
      .output_file("--out", opt.out)
      .check();
  ContextNetConfig config = opt.config.empty() ? ContextNetConfig{} : load_context_net_config(opt.config);
  if (opt.epochs > 0) config.epochs = opt.epochs;
  const SampleShape shape = sample_shape(config.encoder.history, config.encoder.horizon, config.encoder.dt);
  const std::vector<Sample> train = read_samples(opt.train, shape);
  const std::vector<Sample> heldout = read_samples(opt.heldout, shape);
  if (!opt.quiet) {
    std::cerr << "trajfuse train-baseline: context_net on " << train.size() << " training and " << heldout.size()
              << " held-out samples, " << config.epochs << " epochs\n";
  }
  ContextNetModel model = train_context_net(train, heldout, config, opt.quiet ? nullptr : &std::cerr);
  nlohmann::ordered_json prov;
  prov["trajfuse_version"] = kVersion;
  prov["git_commit"] = kGitCommit;
  prov["build_type"] = kBuildType;
  prov["config_hash"] = "fnv1a64:" + fnv1a64_hex(dump_json(context_net_config_to_json(config)));
  prov["seed"] = config.seed;
  prov["train"] = {{"path", opt.train}, {"samples", train.size()},
                   {"hash", "fnv1a64:" + fnv1a64_hex(read_text_file(opt.train))}};
  prov["heldout"] = {{"path", opt.heldout}, {"samples", heldout.size()},
                     {"hash", "fnv1a64:" + fnv1a64_hex(read_text_file(opt.heldout))}};
  model.provenance = prov;
  save_context_net(opt.out, model);
  const auto& t = model.training;
  std::cout << "context_net: best epoch " << t.best_epoch << " of " << t.epochs << ", held-out ADE "
            << t.heldout_ade << " m (FDE " << t.heldout_fde << " m, minADE_" << config.modes << " "
            << t.heldout_min_ade << " m; constant velocity " << t.heldout_cv_ade << " m) -> " << opt.out << '\n';
  return 0;
}

}  // namespace

void add_train_baseline_command(CLI::App& app, CommandSet& commands) {
  auto opt = std::make_shared<TrainBaselineOptions>();
  CLI::App* sub = app.add_subcommand("train-baseline", "samples -> the built-in context_net baseline checkpoint");
  sub->add_option("--train", opt->train, "training samples JSONL")->required();
  sub->add_option("--heldout", opt->heldout, "held-out samples JSONL (epoch selection)")->required();
  sub->add_option("--out", opt->out, "checkpoint JSON to write")->required();
  sub->add_option("--config", opt->config, "context_net config YAML (configs/context_net.yaml)");
  // 0 or a negative count used to be ignored silently.
  sub->add_option("--epochs", opt->epochs, "override training.epochs")->check(CLI::PositiveNumber);
  sub->add_flag("--quiet", opt->quiet, "no per-epoch progress");
  commands.add(sub, [opt] { return run_train_baseline(*opt); });
}

}  // namespace trajfuse::cli
