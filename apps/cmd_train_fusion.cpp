// trajfuse train-fusion: training samples + held-out samples + baseline
// predictions -> fusion checkpoint (method.md sections 6 to 8, docs/fusion.md).
#include <chrono>
#include <cstdio>
#include <future>
#include <iostream>
#include <memory>
#include <string>

#include "apps/command.hpp"
#include "predictor/checkpoint.hpp"
#include "predictor/errors.hpp"
#include "predictor/fusion_data.hpp"
#include "predictor/fusion_training.hpp"
#include "predictor/json_io.hpp"
#include "predictor/path_guard.hpp"

namespace trajfuse::cli {

namespace {

struct TrainFusionOptions {
  std::string train;
  std::string heldout;
  std::string baseline;
  std::string config;
  std::string predictor_config;
  std::string out;
  std::string timing;
  int epochs = 0;
  int seed = -1;  // -1: the config's training.seed
  bool quiet = false;
};

nlohmann::ordered_json file_record(const std::string& path, const char* count_key, std::size_t count) {
  return {{count_key, count}, {"fnv1a64", fnv1a64_hex(read_text_file(path))}};
}

int run_train_fusion(const TrainFusionOptions& opt) {
  const auto start = std::chrono::steady_clock::now();
  PathGuard()
      .input("--train", opt.train)
      .input("--heldout", opt.heldout)
      .input("--baseline", opt.baseline)
      .input("--config", opt.config)
      .input("--predictor-config", opt.predictor_config)
      .output_file("--out", opt.out)
      .output_file("--timing", opt.timing)
      .check();
  FusionConfig config = opt.config.empty() ? FusionConfig{} : load_fusion_config(opt.config);
  if (opt.epochs > 0) config.epochs = opt.epochs;
  if (opt.seed >= 0) config.seed = opt.seed;
  const PredictorConfig predictor =
      opt.predictor_config.empty() ? PredictorConfig{} : load_predictor_config(opt.predictor_config);

  const SampleShape shape = sample_shape(predictor.history, predictor.horizon, predictor.dt);
  // The three files are read, and the two feature sets built, side by side:
  // reading is half of a default training run and one core would sit idle.
  // Each task is independent (const builder, its own buffers), and the
  // results are taken in a fixed order, so a bad input is reported as the
  // serial code would: the training file before the held-out file.
  auto heldout_read = std::async(std::launch::async, [&] { return read_samples(opt.heldout, shape); });
  auto baselines_read = std::async(std::launch::async, [&] { return read_predictions(opt.baseline, shape); });
  std::vector<Sample> train;
  try {
    train = read_samples(opt.train, shape);
  } catch (...) {
    heldout_read.wait();
    baselines_read.wait();
    throw;
  }
  std::vector<Sample> heldout = heldout_read.get();
  const std::vector<Prediction> baselines = baselines_read.get();
  check_disjoint(train, opt.train, heldout, opt.heldout);
  const std::size_t train_read = train.size(), heldout_read_count = heldout.size();
  const std::size_t heldout_fit = move_heldout_share(config.heldout_fit(), heldout, train, opt.heldout);
  const FeatureBuilder builder = make_feature_builder(predictor, config);
  // The whole predictions: the extended variant may fuse the baseline's other modes too.
  const auto train_predictions = match_predictions(train, opt.train, baselines, opt.baseline);
  const auto heldout_predictions = match_predictions(heldout, opt.heldout, baselines, opt.baseline);
  const auto train_baselines = most_probable_modes(train_predictions);
  const auto heldout_baselines = most_probable_modes(heldout_predictions);
  auto heldout_build = std::async(std::launch::async, [&] {
    return build_fusion_dataset(builder, heldout, heldout_baselines, config, opt.heldout, &heldout_predictions);
  });
  FusionDataset train_set;
  try {
    train_set = build_fusion_dataset(builder, train, train_baselines, config, opt.train, &train_predictions);
  } catch (...) {
    heldout_build.wait();
    throw;
  }
  const FusionDataset heldout_set = heldout_build.get();
  const double prepare_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  if (!opt.quiet) {
    std::printf("train-fusion: %d training", train_set.size());
    if (heldout_fit > 0) std::printf(" (%zu of them held out, extended.heldout_fit)", heldout_fit);
    std::printf(", %d held-out samples, %d features, network %d", heldout_set.size(), builder.layout().length(),
                builder.layout().length());
    for (int h : config.hidden) std::printf(" -> %d", h);
    std::printf(" -> %d, %d epochs, batch %d, %d thread(s)\n", builder.layout().candidates(), config.epochs,
                config.batch_size, config.threads);
  }
  std::vector<double> epoch_seconds;
  FusionModel model = train_fusion(predictor, config, train_set, heldout_set,
                                   [&](const EpochRecord& e, double seconds) {
    epoch_seconds.push_back(seconds);
    if (opt.quiet) return;
    std::printf("epoch %3d/%d  loss %.5f (smooth_l1 %.5f  ce %.5f  base %.5f  guard %.5f)"
                "  held-out ADE %.4f m  FDE %.4f m  [%.2f s]\n",
                e.epoch, config.epochs, e.loss, e.terms.smooth_l1, e.terms.cross_entropy,
                e.terms.baseline_retention, e.terms.guard, e.heldout_ade, e.heldout_fde, seconds);
    std::fflush(stdout);
  });

  nlohmann::ordered_json inputs;
  inputs["train"] = file_record(opt.train, "samples", train_read);
  inputs["heldout"] = file_record(opt.heldout, "samples", heldout_read_count);
  // Written only when some moved: checkpoints without it are what they were.
  if (heldout_fit > 0) inputs["heldout"]["fitted_samples"] = heldout_fit;
  inputs["baseline"] = file_record(opt.baseline, "predictions", baselines.size());
  model.provenance = fusion_provenance(predictor, config, inputs);
  save_checkpoint(opt.out, model);

  const double total_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!opt.timing.empty()) {
    nlohmann::ordered_json t;
    t["format"] = "trajfuse.timing/1";
    t["command"] = "train-fusion";
    t["threads"] = config.threads;
    t["prepare_seconds"] = prepare_seconds;
    t["epoch_seconds"] = epoch_seconds;
    t["total_seconds"] = total_seconds;
    write_text_file_atomic(opt.timing, dump_json(t) + "\n");
  }
  if (!opt.quiet) {
    const TrainingSummary& s = model.training;
    std::printf("kept epoch %d: held-out ADE %.4f m, FDE %.4f m (baseline ADE %.4f m, oracle ADE %.4f m)"
                " -> %s  [%.1f s]\n",
                s.best_epoch, s.heldout_ade, s.heldout_fde, s.heldout_baseline_ade,
                s.heldout_oracle_ade, opt.out.c_str(), total_seconds);
  }
  return 0;
}

}  // namespace

void add_train_fusion_command(CLI::App& app, CommandSet& commands) {
  auto opt = std::make_shared<TrainFusionOptions>();
  CLI::App* sub = app.add_subcommand("train-fusion", "samples + baseline predictions -> fusion checkpoint");
  sub->add_option("--train", opt->train, "training samples JSONL")->required();
  sub->add_option("--heldout", opt->heldout, "held-out samples JSONL (checkpoint selection; extended.heldout_fit trains on part of it too)")->required();
  sub->add_option("--baseline", opt->baseline,
                  "baseline predictions JSONL covering every training and held-out sample")
      ->required();
  sub->add_option("--config", opt->config, "fusion config YAML (default: built-in, = configs/fusion.yaml)");
  sub->add_option("--predictor-config", opt->predictor_config,
                  "EKF candidate config YAML (default: built-in, = configs/predictor.yaml)");
  sub->add_option("--out", opt->out, "checkpoint JSON to write")->required();
  sub->add_option("--timing", opt->timing, "also write wall times to this timing.json");
  sub->add_option("--epochs", opt->epochs, "override training.epochs")->check(CLI::PositiveNumber);
  sub->add_option("--seed", opt->seed, "override training.seed (initialisation and shuffling)")
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--quiet", opt->quiet, "no per-epoch progress");
  commands.add(sub, [opt] { return run_train_fusion(*opt); });
}

}  // namespace trajfuse::cli
