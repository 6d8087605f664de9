// trajfuse fuse: fusion checkpoint + samples + baseline predictions -> fused
// predictions JSONL (docs/architecture.md, "Fused output"), world frame.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "apps/command.hpp"
#include "predictor/checkpoint.hpp"
#include "predictor/errors.hpp"
#include "predictor/fusion_data.hpp"
#include "predictor/fusion_pipeline.hpp"
#include "predictor/json_io.hpp"
#include "predictor/path_guard.hpp"

namespace trajfuse::cli {

namespace {

struct FuseOptions {
  std::string model;
  std::string samples;
  std::string baseline;
  std::string out;
  bool quiet = false;
};

double ade(const Trajectory& a, const std::vector<Point2>& truth) {
  double sum = 0.0;
  for (Eigen::Index t = 0; t < a.rows(); ++t) sum += (a.row(t).transpose() - truth[t]).norm();
  return sum / static_cast<double>(a.rows());
}

int run_fuse(const FuseOptions& opt) {
  PathGuard()
      .input("--model", opt.model)
      .input("--samples", opt.samples)
      .input("--baseline", opt.baseline)
      .output_file("--out", opt.out)
      .check();
  FusionPipeline pipeline(load_checkpoint(opt.model));
  const PredictorConfig& pc = pipeline.model().predictor;
  const SampleShape shape = sample_shape(pc.history, pc.horizon, pc.dt);
  const std::vector<Sample> samples = read_samples(opt.samples, shape);
  // The baseline file may cover more samples than these (the one file
  // train-fusion took for both sets); every sample needs exactly one.
  const std::vector<Prediction> predictions = read_predictions(opt.baseline, shape);
  const std::vector<const Trajectory*> baselines =
      match_baselines(samples, opt.samples, predictions, opt.baseline);

  std::vector<HistoryView> histories;
  std::vector<AgentContext> contexts;  // neighbours: the extended variant's leader block
  histories.reserve(samples.size());
  contexts.reserve(samples.size());
  for (const auto& s : samples) {
    histories.emplace_back(s.history);
    contexts.push_back(agent_context(s));
  }
  std::vector<FusionResult> results(samples.size());
  try {
    pipeline.fuse_batch(histories, baselines, results, contexts);
  } catch (const InputError&) {
    // Name the record: rerun one by one to find the first bad sample.
    for (std::size_t i = 0; i < samples.size(); ++i) {
      try {
        pipeline.fuse(histories[i], *baselines[i], &contexts[i]);
      } catch (const InputError& inner) {
        throw InputError(opt.samples + ": sample '" + samples[i].id + "': " + inner.what());
      }
    }
    throw;
  }

  AtomicFileWriter writer(opt.out);
  const int horizon = pipeline.feature_builder().layout().horizon;
  double base_sum = 0.0, fused_sum = 0.0;
  int with_truth = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    nlohmann::ordered_json j;
    j["id"] = samples[i].id;
    j["weights"] = results[i].weights;
    j["fused"] = trajectory_to_json(results[i].fused);
    j["baseline"] = trajectory_to_json(*baselines[i]);
    writer.stream() << dump_json(j) << '\n';
    if (static_cast<int>(samples[i].future.size()) == horizon) {
      base_sum += ade(*baselines[i], samples[i].future);
      fused_sum += ade(results[i].fused, samples[i].future);
      ++with_truth;
    }
  }
  writer.commit();
  if (!opt.quiet && opt.out != "-") {
    std::printf("fuse: %zu sample(s) -> %s", samples.size(), opt.out.c_str());
    if (with_truth > 0) {
      std::printf("; on the %d with a future: baseline ADE %.4f m, fused ADE %.4f m", with_truth,
                  base_sum / with_truth, fused_sum / with_truth);
    }
    std::printf("\n");
  }
  return 0;
}

}  // namespace

void add_fuse_command(CLI::App& app, CommandSet& commands) {
  auto opt = std::make_shared<FuseOptions>();
  CLI::App* sub = app.add_subcommand("fuse", "samples + baseline + fusion checkpoint -> fused predictions");
  sub->add_option("--model", opt->model, "fusion checkpoint JSON (train-fusion)")->required();
  sub->add_option("--samples", opt->samples, "samples JSONL")->required();
  sub->add_option("--baseline", opt->baseline, "baseline predictions JSONL, one per sample")->required();
  sub->add_option("--out", opt->out, "fused predictions JSONL, - for stdout")->required();
  sub->add_flag("--quiet", opt->quiet, "no summary line");
  commands.add(sub, [opt] { return run_fuse(*opt); });
}

}  // namespace trajfuse::cli
