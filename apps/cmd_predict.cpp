// trajfuse predict: samples -> baseline predictions JSONL, with any registered predictor.
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "apps/command.hpp"
#include "predictor/baseline_registry.hpp"
#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/path_guard.hpp"
#include "predictor/sample.hpp"
#include "predictor/validation.hpp"
#include "predictor/predictor_config.hpp"

namespace trajfuse::cli {

namespace {

struct PredictOptions {
  std::string predictor;
  std::string samples;
  std::string out;
  std::string config;
  std::string predictor_config;
  std::string predictions;
  std::string command;
  std::string checkpoint;
};

int run_predict(const PredictOptions& opt) {
  PathGuard()
      .input("--samples", opt.samples)
      .input("--config", opt.config)
      .input("--predictor-config", opt.predictor_config)
      .input("--predictions", opt.predictions)
      .input("--checkpoint", opt.checkpoint)
      .output_file("--out", opt.out)
      .check();
  BaselineOptions options = opt.config.empty() ? BaselineOptions{} : load_baseline_options(opt.config);
  if (!opt.predictions.empty()) options.file = opt.predictions;
  if (!opt.command.empty()) options.external.command = opt.command;
  if (!opt.checkpoint.empty()) options.checkpoint = opt.checkpoint;
  const PredictorConfig pc = opt.predictor_config.empty() ? PredictorConfig{} : load_predictor_config(opt.predictor_config);
  options.external.dt = pc.dt;
  options.external.history = pc.history;

  const std::vector<Sample> samples = read_samples(opt.samples, sample_shape(pc.history, pc.horizon, pc.dt));
  if (opt.predictor == "file") {
    // The file predictor serves records by id; one for a sample that is not
    // there means the two files do not belong together.
    // (Any horizon: longer predictions are cut to --predictor-config's.)
    check_ids_subset(read_predictions(options.file), options.file, samples, opt.samples);
  }
  auto predictor = make_predictor(opt.predictor, options);

  // One call per tick (scene, time), as the closed loop would make it.
  std::map<std::pair<std::string, long long>, std::vector<std::size_t>> ticks;
  std::vector<std::pair<std::string, long long>> order;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto key = std::make_pair(samples[i].scene, std::llround(samples[i].t * 1000.0));
    auto& group = ticks[key];
    if (group.empty()) order.push_back(key);
    group.push_back(i);
  }
  std::vector<Prediction> all(samples.size());
  std::vector<Sample> batch;
  std::vector<Prediction> out;
  for (const auto& key : order) {
    const auto& idx = ticks[key];
    batch.clear();
    for (std::size_t i : idx) batch.push_back(samples[i]);
    predictor->predict(batch, pc.horizon, out);
    for (std::size_t j = 0; j < idx.size(); ++j) all[idx[j]] = std::move(out[j]);
  }
  write_predictions(opt.out, all);
  std::cerr << "trajfuse predict: " << samples.size() << " sample(s), " << order.size() << " tick(s), predictor '"
            << opt.predictor << "' -> " << opt.out << '\n';
  return 0;
}

}  // namespace

void add_predict_command(CLI::App& app, CommandSet& commands) {
  auto opt = std::make_shared<PredictOptions>();
  CLI::App* sub = app.add_subcommand("predict", "samples -> baseline predictions JSONL");
  std::string names;
  for (const auto& n : predictor_names()) names += (names.empty() ? "" : ", ") + n;
  sub->add_option("--predictor", opt->predictor, "predictor name: " + names)->required();
  sub->add_option("--samples", opt->samples, "samples JSONL")->required();
  sub->add_option("--out", opt->out, "predictions JSONL ({\"id\", \"modes\", \"probs\"})")->required();
  sub->add_option("--config", opt->config, "baselines config YAML (configs/baselines.yaml)");
  sub->add_option("--predictor-config", opt->predictor_config, "predictor config YAML (horizon, dt)");
  sub->add_option("--predictions", opt->predictions, "for 'file': the predictions JSONL to serve");
  sub->add_option("--command", opt->command, "for 'external': the command to run");
  sub->add_option("--checkpoint", opt->checkpoint, "for 'context_net': the trained checkpoint");
  commands.add(sub, [opt] { return run_predict(*opt); });
}

}  // namespace trajfuse::cli
