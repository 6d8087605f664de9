// trajfuse evaluate: samples + predictions -> metrics.json, per_sample.csv,
// report.md/html and figures (method.md section 9, docs/evaluation.md).
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "apps/command.hpp"
#include "eval/eval_config.hpp"
#include "eval/evaluation.hpp"
#include "eval/evaluation_input.hpp"
#include "common/hash.hpp"
#include "eval/report.hpp"
#include "predictor/checkpoint.hpp"
#include "predictor/errors.hpp"
#include "predictor/fusion_pipeline.hpp"
#include "predictor/json_io.hpp"
#include "predictor/mode_policy.hpp"
#include "predictor/path_guard.hpp"
#include "predictor/predictor_config.hpp"

namespace trajfuse::cli {

namespace {

struct EvaluateOptions {
  std::string samples;
  std::string baseline;
  std::string fused;
  std::string model;
  std::vector<std::string> predictions;  // NAME=FILE
  std::string out;
  std::string config;
  std::string predictor_config;
  bool all_modes = false;
  std::string mode_policy = "all";
  const CLI::Option* mode_policy_option = nullptr;  // given or not: --mode-policy needs --all-modes
};

std::pair<std::string, std::string> split_named(const std::string& arg) {
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == arg.size()) {
    throw InputError("--predictions '" + arg + "': expected NAME=FILE");
  }
  std::string name = arg.substr(0, eq);
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) throw InputError("--predictions '" + arg + "': NAME may use letters, digits, '_', '-', '.'");
  }
  return {name, arg.substr(eq + 1)};
}

class Stopwatch {
 public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return s;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

// `--model M`: the fusion model runs in process on (samples, baseline), giving
// the records `trajfuse fuse` would have written.
FusedSet fuse_in_process(const SampleSet& samples, const std::string& samples_path, const PredictionSet& baseline,
                         const std::string& model_path, ModePolicy* policy, PredictorConfig& predictor) {
  FusionPipeline pipeline(load_checkpoint(model_path));
  predictor = pipeline.model().predictor;
  // The samples again in full, for what the extended variant reads beyond the
  // history (neighbours, map): `fuse` gives it the same.
  const std::vector<Sample> full =
      read_samples(samples_path, sample_shape(predictor.history, predictor.horizon, predictor.dt));
  if (full.size() != samples.records.size()) {
    throw InputError(samples_path + ": read " + std::to_string(full.size()) + " samples for fusion, " +
                     std::to_string(samples.records.size()) + " for evaluation");
  }
  std::unordered_map<std::string, const Prediction*> by_id;
  for (const auto& p : baseline.records) by_id.emplace(p.id, &p);
  // As `fuse` writes them: named when the count alone does not tell.
  const std::vector<std::string> names =
      pipeline.model().fusion.baseline_modes() ? candidate_names(pipeline.model().fusion) : std::vector<std::string>{};
  FusedSet out;
  out.file.role = "fused";
  out.file.path = model_path;
  out.file.sha256 = sha256_file(model_path);
  out.records.reserve(samples.records.size());
  FusionResult result;
  std::vector<FusionResult> modes;
  for (std::size_t i = 0; i < samples.records.size(); ++i) {
    const EvalSample& s = samples.records[i];
    auto it = by_id.find(s.id);
    if (it == by_id.end()) throw InputError(baseline.file.path + ": no baseline prediction for sample '" + s.id + "'");
    const Prediction& p = *it->second;
    const Trajectory& c0 = p.most_probable();
    if (full[i].id != s.id) throw InputError(samples.file.where(i) + ": read as '" + full[i].id + "' for fusion");
    const AgentContext context = agent_context(full[i], &p);
    FusedRecord r;
    try {
      if (policy != nullptr) {
        // K-mode fusion as `fuse --all-modes --mode-policy`: the baseline's probabilities.
        modes.resize(p.modes.size());
        pipeline.fuse_modes(s.history, p.modes, modes, &context);
        result = modes[p.most_probable_index()];
        std::vector<Trajectory> each;
        for (const auto& m : modes) each.push_back(m.fused);
        r.modes = apply_mode_policy(*policy, p.modes, each, p.most_probable_index());
        r.probs = p.probs;
      } else {
        pipeline.fuse(s.history, c0, result, &context);
      }
    } catch (const InputError& e) {
      throw InputError(samples.file.where(i) + ": " + e.what());
    }
    r.id = s.id;
    std::copy(result.weights.begin(), result.weights.end(), r.weights.begin());
    r.weight_count = result.count;
    r.candidates = names;
    r.fused = result.fused;
    r.baseline = c0;
    out.records.push_back(std::move(r));
  }
  return out;
}

int run_evaluate(const EvaluateOptions& opt) {
  const EvalConfig config = opt.config.empty() ? EvalConfig{} : load_eval_config(opt.config);
  if (!opt.fused.empty() && !opt.model.empty()) throw InputError("give --fused or --model, not both");
  if (opt.all_modes && opt.model.empty()) {
    throw InputError("--all-modes needs --model (a --fused file from `fuse --all-modes` carries its modes)");
  }
  if (opt.mode_policy_option->count() > 0 && !opt.all_modes) throw InputError("--mode-policy needs --all-modes");
  ModePolicy policy = parse_mode_policy_option(opt.mode_policy);
  const bool fusion = !opt.fused.empty() || !opt.model.empty();
  if (fusion && opt.baseline.empty()) throw InputError("--fused and --model need --baseline (the predictions fused)");
  if (fusion && !opt.predictions.empty()) {
    throw InputError("--predictions cannot be combined with --fused; run evaluate twice");
  }
  if (!fusion && opt.baseline.empty() && opt.predictions.empty()) {
    throw InputError("give --baseline and --fused, or one or more --predictions NAME=FILE");
  }
  PathGuard guard;
  guard.input("--samples", opt.samples).input("--baseline", opt.baseline).input("--fused", opt.fused);
  guard.input("--model", opt.model).input("--predictor-config", opt.predictor_config);
  for (const auto& arg : opt.predictions) guard.input("--predictions", split_named(arg).second);
  guard.output_dir("--out", opt.out).check();
  nlohmann::ordered_json resolved;
  resolved["eval"] = eval_config_to_json(config);

  Stopwatch clock;
  nlohmann::ordered_json timing;
  const SampleSet samples = read_eval_samples(opt.samples);
  Evaluation ev;
  ReportInputs in;
  in.samples = &samples;
  PredictorConfig predictor;
  PredictionSet baseline;
  FusedSet fused;
  std::vector<PredictionSet> sets;
  if (fusion) {
    predictor = opt.predictor_config.empty() ? PredictorConfig{} : load_predictor_config(opt.predictor_config);
    baseline = read_prediction_set("baseline", opt.baseline);
    if (opt.model.empty()) {
      fused = read_fused_set(opt.fused);
    } else {
      if (!opt.predictor_config.empty()) throw InputError("--model carries its own predictor config; drop --predictor-config");
      fused = fuse_in_process(samples, opt.samples, baseline, opt.model, opt.all_modes ? &policy : nullptr, predictor);
    }
    resolved["predictor"] = predictor_config_to_json(predictor);
    timing["read_s"] = clock.lap();
    ev = evaluate_fusion(samples, baseline, fused, predictor, config);
    in.baseline = &baseline;
    in.fused = &fused;
    in.predictor = &predictor;
  } else {
    if (!opt.baseline.empty()) sets.push_back(read_prediction_set("baseline", opt.baseline));
    for (const auto& arg : opt.predictions) {
      const auto [name, path] = split_named(arg);
      for (const auto& s : sets) {
        if (s.name == name) throw InputError("--predictions: NAME '" + name + "' given twice");
      }
      sets.push_back(read_prediction_set(name, path));
    }
    timing["read_s"] = clock.lap();
    ev = evaluate_predictions(samples, sets, config);
    in.sets = &sets;
  }
  timing["score_s"] = clock.lap();
  const std::string summary = write_report(opt.out, ev, in, config, resolved);
  timing["report_s"] = clock.lap();
  timing["samples"] = ev.table.rows();
  // Timings live apart from the byte-identical outputs (docs/architecture.md).
  write_text_file_atomic((std::filesystem::path(opt.out) / "timing.json").string(), dump_json(timing) + "\n");
  std::cout << summary;
  return 0;
}

}  // namespace

void add_evaluate_command(CLI::App& app, CommandSet& commands) {
  auto opt = std::make_shared<EvaluateOptions>();
  CLI::App* sub = app.add_subcommand(
      "evaluate", "samples + predictions -> metrics.json, per_sample.csv, report.md/html, figures");
  sub->add_option("--samples", opt->samples, "samples JSONL (with the truth future)")->required();
  sub->add_option("--baseline", opt->baseline, "baseline predictions JSONL ({\"id\", \"modes\", \"probs\"})");
  sub->add_option("--fused", opt->fused, "fused JSONL from `trajfuse fuse` (needs --baseline)");
  sub->add_option("--model", opt->model, "fusion checkpoint: fuse in process instead of reading --fused");
  sub->add_option("--predictions", opt->predictions,
                  "NAME=FILE predictions JSONL scored side by side (repeatable)");
  sub->add_option("--out", opt->out, "output folder (created if missing)")->required();
  sub->add_option("--config", opt->config, "evaluation config YAML (default: built-in, = configs/eval.yaml)");
  sub->add_option("--predictor-config", opt->predictor_config,
                  "predictor config YAML for the EKF candidates (default: built-in, = configs/predictor.yaml)");
  sub->add_flag("--all-modes", opt->all_modes, "with --model: fuse every baseline mode (K-mode fusion, as fuse --all-modes)");
  opt->mode_policy_option = sub->add_option("--mode-policy", opt->mode_policy,
                                            "with --all-modes: all (the default) or diverse, as fuse");
  commands.add(sub, [opt] { return run_evaluate(*opt); });
}

}  // namespace trajfuse::cli
