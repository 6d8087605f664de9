#include "studies/ablation_steps.hpp"

#include <filesystem>

namespace trajfuse::sim {

namespace fs = std::filesystem;

namespace {

std::string path_in(const std::string& a, const std::string& b) { return (fs::path(a) / b).string(); }

// The same file however the two configs spell it.
bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  const fs::path ca = fs::weakly_canonical(a, ec), cb = fs::weakly_canonical(b, ec);
  return ca == cb;
}

}  // namespace

std::string ablation_dir(const std::string& out_dir) { return path_in(out_dir, "ablation"); }
std::string ablation_noisy_samples(const std::string& out_dir) {
  return path_in(ablation_dir(out_dir), "eval_noisy.jsonl");
}
std::string ablation_noisy_baseline(const std::string& out_dir) {
  return path_in(ablation_dir(out_dir), "baseline_eval_noisy.jsonl");
}

std::vector<AblationFiles> ablation_files(const StudyConfig& c, const std::string& out_dir) {
  std::vector<AblationFiles> files;
  if (!c.ablation.enabled) return files;
  const std::string dir = ablation_dir(out_dir);
  for (const auto& v : c.ablation.variants) {
    AblationFiles f;
    f.name = v.name;
    // The run's own fusion step trains exactly this (same data, config, epochs, seed).
    f.reuses_run = same_file(c.resolve(v.config), c.resolve(c.fusion_config));
    if (f.reuses_run) {
      f.model = path_in(path_in(out_dir, "models"), "fusion.json");
      f.fused = path_in(path_in(out_dir, "predictions"), "fused_eval.jsonl");
      f.evaluation = path_in(path_in(out_dir, "evaluation"), "fused");
    } else {
      f.model = path_in(dir, v.name + ".fusion.json");
      f.fused = path_in(dir, v.name + ".fused_eval.jsonl");
      f.evaluation = path_in(dir, v.name + ".eval");
    }
    f.fused_noisy = path_in(dir, v.name + ".fused_noisy.jsonl");
    f.evaluation_noisy = path_in(dir, v.name + ".eval_noisy");
    files.push_back(f);
  }
  return files;
}

void append_ablation_steps(const StudyConfig& c, const std::string& out_dir, std::vector<StudyStep>& steps) {
  if (!c.ablation.enabled) return;
  const std::string data = path_in(out_dir, "data"), preds = path_in(out_dir, "predictions");
  const std::string train = path_in(data, "train.jsonl"), heldout = path_in(data, "heldout.jsonl"),
                    eval = path_in(data, "eval.jsonl"), base_trainheld = path_in(preds, "baseline_train_heldout.jsonl"),
                    base_eval = path_in(preds, "baseline_eval.jsonl");
  const std::string noisy = ablation_noisy_samples(out_dir), base_noisy = ablation_noisy_baseline(out_dir);
  const bool has_noisy = !c.ablation.noisy_families.empty();
  const std::string model = path_in(path_in(out_dir, "models"), "context_net.json");
  const std::string eval_config = c.resolve(c.eval_config);
  if (has_noisy) {
    steps.push_back({"ablation-predict-noisy",
                     {"predict", "--predictor", "context_net", "--checkpoint", model, "--samples", noisy, "--out",
                      base_noisy},
                     {base_noisy}});
  }
  auto evaluate = [&](const std::string& name, const std::string& samples, const std::string& baseline,
                      const std::string& fused, const std::string& out) {
    // evaluate writes timing.json after everything else: it marks a complete evaluation.
    return StudyStep{name,
                     {"evaluate", "--samples", samples, "--baseline", baseline, "--fused", fused, "--config",
                      eval_config, "--out", out},
                     {path_in(out, "timing.json")}};
  };
  for (std::size_t i = 0; i < c.ablation.variants.size(); ++i) {
    const AblationVariant& v = c.ablation.variants[i];
    const AblationFiles f = ablation_files(c, out_dir)[i];
    const std::string tag = "ablation-" + v.name;
    if (!f.reuses_run) {
      StudyStep tf{tag + "-train-fusion",
                   {"train-fusion", "--train", train, "--heldout", heldout, "--baseline", base_trainheld, "--config",
                    c.resolve(v.config), "--out", f.model, "--quiet"},
                   {f.model}};
      if (c.fusion_epochs > 0) tf.args.insert(tf.args.end(), {"--epochs", std::to_string(c.fusion_epochs)});
      steps.push_back(tf);
      steps.push_back({tag + "-fuse",
                       {"fuse", "--model", f.model, "--samples", eval, "--baseline", base_eval, "--out", f.fused,
                        "--quiet"},
                       {f.fused}});
      steps.push_back(evaluate(tag + "-evaluate", eval, base_eval, f.fused, f.evaluation));
    }
    if (has_noisy) {
      steps.push_back({tag + "-fuse-noisy",
                       {"fuse", "--model", f.model, "--samples", noisy, "--baseline", base_noisy, "--out",
                        f.fused_noisy, "--quiet"},
                       {f.fused_noisy}});
      steps.push_back(evaluate(tag + "-evaluate-noisy", noisy, base_noisy, f.fused_noisy, f.evaluation_noisy));
    }
  }
}

}  // namespace trajfuse::sim
