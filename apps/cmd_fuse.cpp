// trajfuse fuse: fusion checkpoint + samples + baseline predictions -> fused
// predictions JSONL (docs/architecture.md, "Fused output"), world frame.
// --all-modes: K-mode fusion, every baseline mode fused (docs/fusion.md);
// --mode-policy picks how the K output modes are made (predictor/mode_policy.hpp).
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
#include "predictor/mode_policy.hpp"
#include "predictor/path_guard.hpp"

namespace trajfuse::cli {

namespace {

struct FuseOptions {
  std::string model;
  std::string samples;
  std::string baseline;
  std::string out;
  bool quiet = false;
  bool all_modes = false;
  std::string mode_policy = "all";
  const CLI::Option* mode_policy_option = nullptr;  // given or not: --mode-policy needs --all-modes
};

double ade(const Trajectory& a, const std::vector<Point2>& truth) {
  double sum = 0.0;
  for (Eigen::Index t = 0; t < a.rows(); ++t) sum += (a.row(t).transpose() - truth[t]).norm();
  return sum / static_cast<double>(a.rows());
}

// Fuses every sample's C_0 (results[i]); with --all-modes also every mode
// (modes[first[i] + k] is mode k of sample i) and results[i] is then the
// fused most probable mode taken from that same pass.
struct FuseOutput {
  std::vector<FusionResult> results;
  std::vector<FusionResult> modes;
  std::vector<std::size_t> first;
};

FuseOutput fuse_samples(FusionPipeline& pipeline, const std::vector<Sample>& samples,
                        const std::vector<const Prediction*>& predictions, bool all_modes,
                        const std::string& samples_name) {
  std::vector<HistoryView> histories;
  std::vector<AgentContext> contexts;  // neighbours: the extended variant's leader block
  std::vector<const Trajectory*> baselines;
  histories.reserve(samples.size());
  contexts.reserve(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    histories.emplace_back(samples[i].history);
    contexts.push_back(agent_context(samples[i], predictions[i]));
    baselines.push_back(&predictions[i]->most_probable());
  }
  FuseOutput out;
  out.results.resize(samples.size());
  try {
    if (!all_modes) {
      pipeline.fuse_batch(histories, baselines, out.results, contexts);
      return out;
    }
    std::vector<std::size_t> agent_of;
    std::vector<const Trajectory*> columns;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      out.first.push_back(columns.size());
      for (const auto& m : predictions[i]->modes) {
        agent_of.push_back(i);
        columns.push_back(&m);
      }
    }
    out.modes.resize(columns.size());
    pipeline.fuse_modes_batch(histories, agent_of, columns, out.modes, contexts);
    for (std::size_t i = 0; i < samples.size(); ++i) {
      out.results[i] = out.modes[out.first[i] + predictions[i]->most_probable_index()];
    }
  } catch (const InputError&) {
    // Name the record: rerun one by one to find the first bad sample.
    for (std::size_t i = 0; i < samples.size(); ++i) {
      try {
        for (const auto& m : predictions[i]->modes) pipeline.fuse(histories[i], m, &contexts[i]);
      } catch (const InputError& inner) {
        throw InputError(samples_name + ": sample '" + samples[i].id + "': " + inner.what());
      }
    }
    throw;
  }
  return out;
}

int run_fuse(const FuseOptions& opt) {
  PathGuard()
      .input("--model", opt.model)
      .input("--samples", opt.samples)
      .input("--baseline", opt.baseline)
      .output_file("--out", opt.out)
      .check();
  // Checked before any file is read: a typo in the policy must not cost a fusion pass.
  if (opt.mode_policy_option->count() > 0 && !opt.all_modes) throw InputError("--mode-policy needs --all-modes");
  const ModePolicy policy = parse_mode_policy_option(opt.mode_policy);
  FusionPipeline pipeline(load_checkpoint(opt.model));
  const PredictorConfig& pc = pipeline.model().predictor;
  const SampleShape shape = sample_shape(pc.history, pc.horizon, pc.dt);
  const std::vector<Sample> samples = read_samples(opt.samples, shape);
  // The baseline file may cover more samples than these (the one file
  // train-fusion took for both sets); every sample needs exactly one.
  const std::vector<Prediction> predictions = read_predictions(opt.baseline, shape);
  const std::vector<const Prediction*> matched = match_predictions(samples, opt.samples, predictions, opt.baseline);
  const FuseOutput fused = fuse_samples(pipeline, samples, matched, opt.all_modes, opt.samples);

  // A model with the baseline's modes names its weights: their count alone
  // no longer tells which candidates they belong to (evaluate's columns).
  const std::vector<std::string> names =
      pipeline.model().fusion.baseline_modes() ? candidate_names(pipeline.model().fusion) : std::vector<std::string>{};
  AtomicFileWriter writer(opt.out);
  const int horizon = pipeline.feature_builder().layout().horizon;
  double base_sum = 0.0, fused_sum = 0.0;
  int with_truth = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const FusionResult& r = fused.results[i];
    const Trajectory& c0 = matched[i]->most_probable();
    nlohmann::ordered_json j;
    j["id"] = samples[i].id;
    const auto w = r.used_weights();
    j["weights"] = std::vector<double>(w.begin(), w.end());
    if (!names.empty()) j["candidates"] = names;
    j["fused"] = trajectory_to_json(r.fused);
    j["baseline"] = trajectory_to_json(c0);
    if (opt.all_modes) {
      // Mode k fused with the EKF candidates, then the policy; the
      // probabilities are the baseline's (docs/fusion.md "K-mode fusion").
      const std::size_t k_modes = matched[i]->modes.size();
      std::vector<Trajectory> each(k_modes);
      for (std::size_t k = 0; k < k_modes; ++k) each[k] = fused.modes[fused.first[i] + k].fused;
      nlohmann::ordered_json modes = nlohmann::ordered_json::array();
      for (const Trajectory& m :
           apply_mode_policy(policy, matched[i]->modes, each, matched[i]->most_probable_index())) {
        modes.push_back(trajectory_to_json(m));
      }
      j["modes"] = std::move(modes);
      j["probs"] = matched[i]->probs;
    }
    writer.stream() << dump_json(j) << '\n';
    if (static_cast<int>(samples[i].future.size()) == horizon) {
      base_sum += ade(c0, samples[i].future);
      fused_sum += ade(r.fused, samples[i].future);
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
  sub->add_flag("--all-modes", opt->all_modes,
                "fuse every baseline mode too: adds \"modes\" and \"probs\" (the baseline's) to each record");
  opt->mode_policy_option = sub->add_option("--mode-policy", opt->mode_policy,
                  "with --all-modes: all (every mode fused, the default) or diverse (docs/fusion.md \"K-mode fusion\")");
  commands.add(sub, [opt] { return run_fuse(*opt); });
}

}  // namespace trajfuse::cli
