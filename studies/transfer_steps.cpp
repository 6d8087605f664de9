#include "studies/transfer_steps.hpp"

#include <filesystem>
#include <map>

#include "predictor/errors.hpp"

namespace trajfuse::sim {

namespace fs = std::filesystem;

namespace {

std::string join(const std::string& a, const std::string& b) { return (fs::path(a) / b).string(); }

// `predict` of one source on one samples file.
StudyStep predict_step(const StudyConfig& c, const TransferPredictor& p, const TransferSource& s,
                       const std::string& samples, const std::string& out, bool eval) {
  const std::string what = eval ? "eval" : "train-heldout";
  StudyStep step{"transfer-" + s.name + "-predict-" + what, {"predict", "--predictor", p.predictor}, {out}};
  if (p.predictor == "context_net") step.args.insert(step.args.end(), {"--checkpoint", s.baseline_model});
  if (p.predictor == "file") {
    step.args.insert(step.args.end(), {"--predictions", c.resolve(eval ? p.eval_path : p.path)});
  }
  if (p.predictor == "external") step.args.insert(step.args.end(), {"--command", p.command});
  step.args.insert(step.args.end(), {"--samples", samples, "--out", out});
  return step;
}

}  // namespace

std::vector<TransferSource> transfer_sources(const StudyConfig& c, const std::string& out_dir) {
  std::vector<TransferSource> sources;
  if (!c.transfer.enabled) return sources;
  const std::string dir = join(out_dir, "transfer");
  std::map<std::string, std::size_t> by_key;
  for (std::size_t i = 0; i < c.transfer.predictors.size(); ++i) {
    const TransferPredictor& p = c.transfer.predictors[i];
    auto [it, fresh] = by_key.emplace(p.source_key(), sources.size());
    if (fresh) {
      TransferSource s;
      s.name = p.name;
      s.dir = dir;
      if (p.predictor == "context_net" && p.config.empty()) {
        // The run's own frozen baseline: its predictions exist already.
        s.train_heldout = join(join(out_dir, "predictions"), "baseline_train_heldout.jsonl");
        s.eval = join(join(out_dir, "predictions"), "baseline_eval.jsonl");
      } else {
        if (p.predictor == "context_net") s.baseline_model = join(dir, p.name + ".context_net.json");
        s.train_heldout = join(dir, p.name + ".baseline_train_heldout.jsonl");
        s.eval = join(dir, p.name + ".baseline_eval.jsonl");
      }
      sources.push_back(s);
    }
    TransferSource& s = sources[it->second];
    s.entries.push_back(i);
    if (p.top_k > 1) {
      // One fuse per source and seed: its K-mode entries share the output modes.
      if (s.all_modes && s.mode_policy != p.mode_policy) {
        throw InputError("transfer entry '" + p.name + "' asks for mode_policy '" + p.mode_policy +
                         "', an earlier K-mode entry of the same predictor (source '" + s.name + "') for '" +
                         s.mode_policy + "': they share one fuse output");
      }
      s.all_modes = true;
      s.mode_policy = p.mode_policy;
    }
  }
  return sources;
}

void append_transfer_steps(const StudyConfig& c, const std::string& out_dir, std::vector<StudyStep>& steps) {
  const std::string data = join(out_dir, "data");
  const std::string train = join(data, "train.jsonl"), heldout = join(data, "heldout.jsonl"),
                    trainheld = join(data, "train_heldout.jsonl"), eval = join(data, "eval.jsonl");
  for (const TransferSource& s : transfer_sources(c, out_dir)) {
    const TransferPredictor& p = c.transfer.predictors[s.entries.front()];
    if (!s.baseline_model.empty()) {
      // Another context_net (e.g. without map and neighbours), trained like the run's own.
      StudyStep t{"transfer-" + s.name + "-train-baseline",
                  {"train-baseline", "--train", train, "--heldout", heldout, "--config", c.resolve(p.config),
                   "--out", s.baseline_model, "--quiet"},
                  {s.baseline_model}};
      if (c.baseline_epochs > 0) t.args.insert(t.args.end(), {"--epochs", std::to_string(c.baseline_epochs)});
      steps.push_back(t);
    }
    if (!(p.predictor == "context_net" && p.config.empty())) {
      steps.push_back(predict_step(c, p, s, trainheld, s.train_heldout, false));
      steps.push_back(predict_step(c, p, s, eval, s.eval, true));
    }
    for (const std::int64_t seed : c.transfer.seeds) {
      const std::string tag = "transfer-" + s.name + "-seed-" + std::to_string(seed);
      StudyStep tf{tag + "-train-fusion",
                   {"train-fusion", "--train", train, "--heldout", heldout, "--baseline", s.train_heldout, "--config",
                    c.resolve(c.fusion_config), "--seed", std::to_string(seed), "--out", s.fusion(seed), "--quiet"},
                   {s.fusion(seed)}};
      if (c.fusion_epochs > 0) tf.args.insert(tf.args.end(), {"--epochs", std::to_string(c.fusion_epochs)});
      steps.push_back(tf);
      StudyStep fuse{tag + "-fuse",
                     {"fuse", "--model", s.fusion(seed), "--samples", eval, "--baseline", s.eval, "--out",
                      s.fused(seed), "--quiet"},
                     {s.fused(seed)}};
      if (s.all_modes) fuse.args.push_back("--all-modes");
      if (s.all_modes && s.mode_policy != "all") fuse.args.insert(fuse.args.end(), {"--mode-policy", s.mode_policy});
      steps.push_back(fuse);
      // evaluate writes timing.json last: it marks a complete evaluation.
      steps.push_back({tag + "-evaluate",
                       {"evaluate", "--samples", eval, "--baseline", s.eval, "--fused", s.fused(seed), "--config",
                        c.resolve(c.eval_config), "--out", s.evaluation(seed)},
                       {join(s.evaluation(seed), "timing.json")}});
    }
  }
}

}  // namespace trajfuse::sim
