#include "studies/study_pipeline.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>

#include "eval/eval_config.hpp"
#include "predictor/checkpoint_io.hpp"
#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/version.hpp"
#include "common/child_runner.hpp"
#include "common/shell_quote.hpp"
#include "studies/ablation_steps.hpp"
#include "studies/study_report.hpp"
#include "studies/sweep_grid.hpp"
#include "studies/sweep_runner.hpp"
#include "studies/transfer_steps.hpp"

namespace trajfuse::sim {

namespace fs = std::filesystem;

namespace {

std::string join(const fs::path& a, const std::string& b) { return (a / b).string(); }

std::string number_text(double v) {
  std::string s;
  append_double(s, v);
  return s;
}

std::string command_line(const std::string& exe, const std::vector<std::string>& args) {
  std::vector<std::string> argv = {exe};
  argv.insert(argv.end(), args.begin(), args.end());
  return shell_command(argv);
}

// The simulations as a sweep: every family x every seed of the three splits.
SweepConfig simulation_sweep(const StudyConfig& c) {
  SweepConfig s;
  s.name = "run-simulations";
  s.command = "simulate";
  for (const auto& f : c.families) {
    const std::string file = c.resolve(c.scenarios_dir + "/" + f + ".yaml");
    if (!fs::exists(file)) throw InputError((c.file.empty() ? std::string("run config") : c.file) +
                                            ": family '" + f + "': no scenario file " + file);
    s.scenarios.emplace_back(f, fs::absolute(file).lexically_normal().string());
  }
  for (const auto* split : {&c.seeds.train, &c.seeds.heldout, &c.seeds.eval}) {
    s.seeds.insert(s.seeds.end(), split->begin(), split->end());
  }
  s.args = {"--duration", number_text(c.duration), "--quiet"};
  s.job.timeout = c.job_timeout;
  s.job.retries = 1;
  s.summary = {{"samples", "manifest.json", "counts.samples"}, {"vehicles", "manifest.json", "counts.vehicles"}};
  s.file = c.file.empty() ? "<built-in run config>" : c.file;
  s.text = study_config_json(c);
  return s;
}

// The job folder of (family, seed) in the simulation sweep.
std::string simulation_dir(const SweepConfig& sweep, const std::string& sim_out, const std::string& family,
                           std::int64_t seed) {
  for (const auto& job : expand_grid(sweep)) {
    if (job.scenario == family && job.seed == seed) return job_dir(sim_out, job);
  }
  throw RuntimeFailure("no simulation job for " + family + " seed " + std::to_string(seed));
}

// Concatenates the samples of every family x seed of one split, in config order.
void write_split(const SweepConfig& sweep, const StudyConfig& c, const std::string& sim_out,
                 const std::vector<std::int64_t>& seeds, const std::string& path) {
  AtomicFileWriter out(path);
  for (const auto& family : c.families) {
    for (auto seed : seeds) {
      const std::string file = join(simulation_dir(sweep, sim_out, family, seed), "samples.jsonl");
      std::ifstream in(file, std::ios::binary);
      if (!in) throw RuntimeFailure(file + ": cannot read the simulation's samples");
      out.stream() << in.rdbuf();
    }
  }
  out.commit();
}

bool complete(const std::vector<std::string>& outputs) {
  for (const auto& o : outputs) {
    if (!fs::exists(o)) return false;
  }
  return true;
}

}  // namespace

double run_step(const StudyStep& step, const std::string& exe, const std::string& logs) {
  std::vector<std::string> argv = {exe};
  argv.insert(argv.end(), step.args.begin(), step.args.end());
  const ChildRun child{.name = "step '" + step.name + "'",
                       .argv = argv,
                       .log = join(logs, step.name + ".log"),
                       .limits = ChildLimits(step.timeout)};
  const ChildOutcome outcome = run_child(child);
  if (!outcome.ok()) {
    // A child's bad input is the run's bad input (exit 2); anything else is a runtime failure.
    if (!outcome.timed_out && outcome.exit_code == static_cast<int>(ExitCode::kBadInput)) {
      throw InputError(child_failure(child, outcome));
    }
    throw RuntimeFailure(child_failure(child, outcome));
  }
  for (const auto& o : step.outputs) {
    if (!fs::exists(o)) {
      throw RuntimeFailure(child.name + " exited 0 but did not write " + o + "; log " + child.log + "; rerun: " +
                           shell_command(argv));
    }
  }
  return outcome.seconds;
}

namespace {

// plan.json ties the folder to one resolved config.
void check_plan(const StudyConfig& c, const fs::path& out, bool quick) {
  nlohmann::ordered_json plan;
  plan["format"] = kStudyPlanFormat;
  plan["config_hash"] = "fnv1a64:" + fnv1a64_hex(study_config_json(c));
  plan["quick"] = quick;
  plan["config"] = nlohmann::ordered_json::parse(study_config_json(c));
  const std::string path = join(out, "plan.json");
  if (fs::exists(path)) {
    const auto old = read_json_file(path);
    if (old.value("config_hash", std::string()) != plan["config_hash"].get<std::string>()) {
      throw InputError(out.string() + ": holds a run of another config (plan.json); choose another --out");
    }
    return;
  }
  write_text_file_atomic(path, dump_json(plan) + "\n");
}

}  // namespace

std::vector<StudyStep> study_steps(const StudyConfig& c, const std::string& out_dir) {
  const fs::path out(out_dir);
  const std::string data = join(out, "data"), models = join(out, "models"), preds = join(out, "predictions"),
                    evaluation = join(out, "evaluation");
  const std::string train = join(data, "train.jsonl"), heldout = join(data, "heldout.jsonl"),
                    trainheld = join(data, "train_heldout.jsonl"), eval = join(data, "eval.jsonl");
  const std::string baseline = join(models, "context_net.json"), fusion = join(models, "fusion.json");
  const std::string base_trainheld = join(preds, "baseline_train_heldout.jsonl"),
                    base_eval = join(preds, "baseline_eval.jsonl"), cv_eval = join(preds, "cv_eval.jsonl"),
                    fused_eval = join(preds, "fused_eval.jsonl");
  const std::string eval_config = c.resolve(c.eval_config);

  std::vector<StudyStep> steps;
  StudyStep train_baseline{"train-baseline",
                           {"train-baseline", "--train", train, "--heldout", heldout, "--config",
                            c.resolve(c.baseline_config), "--out", baseline, "--quiet"},
                           {baseline}};
  if (c.baseline_epochs > 0) {
    train_baseline.args.insert(train_baseline.args.end(), {"--epochs", std::to_string(c.baseline_epochs)});
  }
  steps.push_back(train_baseline);
  steps.push_back({"predict-train-heldout",
                   {"predict", "--predictor", "context_net", "--checkpoint", baseline, "--samples", trainheld,
                    "--out", base_trainheld},
                   {base_trainheld}});
  steps.push_back({"predict-eval",
                   {"predict", "--predictor", "context_net", "--checkpoint", baseline, "--samples", eval, "--out",
                    base_eval},
                   {base_eval}});
  steps.push_back({"predict-cv", {"predict", "--predictor", "cv", "--samples", eval, "--out", cv_eval}, {cv_eval}});
  StudyStep train_fusion{"train-fusion",
                         {"train-fusion", "--train", train, "--heldout", heldout, "--baseline", base_trainheld,
                          "--config", c.resolve(c.fusion_config), "--out", fusion, "--quiet"},
                         {fusion}};
  if (c.fusion_epochs > 0) {
    train_fusion.args.insert(train_fusion.args.end(), {"--epochs", std::to_string(c.fusion_epochs)});
  }
  steps.push_back(train_fusion);
  steps.push_back({"fuse",
                   {"fuse", "--model", fusion, "--samples", eval, "--baseline", base_eval, "--out", fused_eval},
                   {fused_eval}});
  // evaluate writes timing.json after everything else: it marks a complete evaluation.
  steps.push_back({"evaluate-fused",
                   {"evaluate", "--samples", eval, "--baseline", base_eval, "--fused", fused_eval, "--config",
                    eval_config, "--out", join(evaluation, "fused")},
                   {join(join(evaluation, "fused"), "timing.json")}});
  steps.push_back({"evaluate-baselines",
                   {"evaluate", "--samples", eval, "--predictions", "cv=" + cv_eval, "--predictions",
                    "context_net=" + base_eval, "--config", eval_config, "--out", join(evaluation, "baselines")},
                   {join(join(evaluation, "baselines"), "timing.json")}});
  if (c.closed_loop.enabled) {
    std::string scenarios, predictors;
    for (const auto& s : c.closed_loop.scenarios) {
      scenarios += (scenarios.empty() ? "" : ",") + c.resolve(c.scenarios_dir + "/" + s + ".yaml");
    }
    for (const auto& p : c.closed_loop.predictors) predictors += (predictors.empty() ? "" : ",") + p;
    const std::string cl = join(out, "closed_loop");
    steps.push_back({"closed-loop",
                     {"closed-loop", "--scenario", scenarios, "--seeds",
                      std::to_string(c.closed_loop.seed_from) + ".." + std::to_string(c.closed_loop.seed_to),
                      "--predictor", predictors, "--baseline-checkpoint", baseline, "--fusion-checkpoint", fusion,
                      "--config", c.resolve(c.closed_loop.config), "--jobs", std::to_string(c.jobs),
                      "--run-timeout", number_text(c.job_timeout), "--out", cl},
                     {join(cl, "manifest.json")}});
  }
  append_transfer_steps(c, out_dir, steps);  // paper Table 2, when the config has a transfer section
  append_ablation_steps(c, out_dir, steps);  // the variant x regime table, when the config has an ablation section
  for (auto& step : steps) step.timeout = c.step_timeout;
  return steps;
}

namespace {

// The noisy families of the ablation section, simulated on the evaluation
// seeds only (they are scored, never trained on), into <run>/ablation/sim.
SweepConfig noisy_sweep(const StudyConfig& c) {
  StudyConfig n = c;
  n.families = c.ablation.noisy_families;
  SweepConfig s = simulation_sweep(n);
  s.name = "run-noisy-simulations";
  s.seeds = c.seeds.eval;
  return s;
}

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// One sweep of simulations (the sweep runner resumes finished ones by their manifest).
void simulate(const SweepConfig& sweep, const std::string& sim_out, const StudyConfig& c, const StudyOptions& opt) {
  if (opt.log) {
    *opt.log << "trajfuse run: simulating " << sweep.scenarios.size() << " families x " << sweep.seeds.size()
             << " seeds, " << c.duration << " s each, " << c.jobs << " at once\n";
  }
  SweepRunOptions sr;
  sr.out_dir = sim_out;
  sr.jobs = c.jobs;
  sr.executable = opt.executable;
  sr.progress_bar = opt.progress_bar;
  const SweepRunResult sims = run_sweep(sweep, sr);
  if (!sims.failures.empty()) {
    throw RuntimeFailure("simulation " + sims.failures.front() + (sims.failures.size() > 1
                             ? " (and " + std::to_string(sims.failures.size() - 1) + " more)" : ""));
  }
}

// data/: the splits by seed, and train + held-out in one file; ablation/: the noisy evaluation samples.
void write_splits(const StudyConfig& c, const fs::path& out, const SweepConfig& sweep, const SweepConfig* noisy) {
  const fs::path data = out / "data";
  const std::string sim_out = join(out, "sim");
  const std::pair<const char*, const std::vector<std::int64_t>*> splits[] = {
      {"train.jsonl", &c.seeds.train}, {"heldout.jsonl", &c.seeds.heldout}, {"eval.jsonl", &c.seeds.eval}};
  for (const auto& [name, seeds] : splits) {
    if (!fs::exists(data / name)) write_split(sweep, c, sim_out, *seeds, join(data, name));
  }
  if (!fs::exists(data / "train_heldout.jsonl")) {
    // The baseline predicts train and held-out in one pass (fusion trains on both).
    AtomicFileWriter w(join(data, "train_heldout.jsonl"));
    for (const char* part : {"train.jsonl", "heldout.jsonl"}) {
      std::ifstream in(data / part, std::ios::binary);
      w.stream() << in.rdbuf();
    }
    w.commit();
  }
  const std::string noisy_samples = ablation_noisy_samples(out.string());
  if (noisy && !fs::exists(noisy_samples)) {
    StudyConfig n = c;
    n.families = c.ablation.noisy_families;
    write_split(*noisy, n, join(ablation_dir(out.string()), "sim"), c.seeds.eval, noisy_samples);
  }
}

void write_manifest(const StudyConfig& c, const fs::path& out, const StudyOptions& opt, const StudyReport& report,
                    const std::vector<std::string>& commands) {
  nlohmann::ordered_json m;
  m["format"] = kStudyManifestFormat;
  m["provenance"] = {{"trajfuse_version", kVersion}, {"git_commit", kGitCommit}, {"build_type", kBuildType},
                     {"config_hash", "fnv1a64:" + fnv1a64_hex(study_config_json(c))}};
  m["config"] = nlohmann::ordered_json::parse(study_config_json(c));
  m["quick"] = opt.quick;
  m["seeds"] = {{"train", c.seeds.train}, {"heldout", c.seeds.heldout}, {"eval", c.seeds.eval},
                {"closed_loop", {{"from", c.closed_loop.seed_from}, {"to", c.closed_loop.seed_to}}}};
  m["samples"] = report.samples;
  m["commands"] = commands;
  m["files"] = {"report.md", "report.html", "study_metrics.json", "data/", "models/", "predictions/",
                "evaluation/", "sim/"};
  if (c.closed_loop.enabled) m["files"].push_back("closed_loop/");
  if (c.transfer.enabled) m["files"].push_back("transfer/");
  if (c.ablation.enabled) m["files"].push_back("ablation/");
  write_text_file_atomic(join(out, "manifest.json"), dump_json(m) + "\n");
}

}  // namespace

void run_study(const StudyConfig& config_in, const StudyOptions& opt) {
  const StudyConfig c = opt.quick ? config_in.quick_variant() : config_in;
  c.validate(c.file.empty() ? "run config" : c.file);
  if (c.transfer.enabled) {
    // Before anything runs: a K-mode row needs its k among the evaluation's top_k.
    check_transfer_top_k(c.transfer, load_eval_config(c.resolve(c.eval_config)).top_k, c.resolve(c.eval_config));
  }
  check_ablation_variants(c);  // before anything runs: a bad variant file is exit 2 naming file and key
  const fs::path out(opt.out_dir);
  if (fs::exists(join(out, "manifest.json"))) {
    check_plan(c, out, opt.quick);
    if (opt.log) *opt.log << "trajfuse run: " << out.string() << " is complete (manifest.json); nothing to do\n";
    return;
  }
  // Both sweeps resolved before anything runs: a missing scenario file is exit 2 now, not after an hour.
  const SweepConfig sweep = simulation_sweep(c);
  std::optional<SweepConfig> noisy;
  if (c.ablation.enabled && !c.ablation.noisy_families.empty()) noisy = noisy_sweep(c);
  fs::create_directories(out);
  check_plan(c, out, opt.quick);
  for (const char* d : {"data", "models", "predictions", "evaluation", "logs"}) fs::create_directories(out / d);
  if (c.transfer.enabled) fs::create_directories(out / "transfer");
  if (c.ablation.enabled) fs::create_directories(ablation_dir(out.string()));
  nlohmann::ordered_json timing;
  timing["format"] = "trajfuse.timing/1";
  const auto t0 = Clock::now();

  // 1. Simulations; 2. splits by seed.
  auto t = Clock::now();
  simulate(sweep, join(out, "sim"), c, opt);
  if (noisy) simulate(*noisy, join(ablation_dir(out.string()), "sim"), c, opt);
  timing["simulate_s"] = seconds_since(t);
  t = Clock::now();
  write_splits(c, out, sweep, noisy ? &*noisy : nullptr);
  timing["split_s"] = seconds_since(t);

  // 3. The trained pipeline, one command at a time.
  nlohmann::ordered_json step_times = nlohmann::ordered_json::object();
  for (const auto& step : study_steps(c, out.string())) {
    if (complete(step.outputs)) {
      if (opt.log) *opt.log << "trajfuse run: " << step.name << ": done earlier\n";
      continue;
    }
    if (opt.log) *opt.log << "trajfuse run: " << step.name << " ...\n" << std::flush;
    const double s = run_step(step, opt.executable, (out / "logs").string());
    step_times[step.name] = s;
    if (opt.log) {
      char took[32];
      std::snprintf(took, sizeof took, "%.1f", s);
      *opt.log << "trajfuse run: " << step.name << ": " << took << " s\n";
    }
  }
  timing["steps_s"] = step_times;

  // 4. Report, metrics, manifest (last).
  t = Clock::now();
  std::vector<std::string> commands;
  for (const auto& step : study_steps(c, out.string())) commands.push_back(command_line("trajfuse", step.args));
  const StudyReport report = write_study_report(c, out.string(), sweep, commands);
  timing["report_s"] = seconds_since(t);
  timing["total_s"] = seconds_since(t0);
  write_text_file_atomic(join(out, "timing.json"), timing.dump(2) + "\n");
  write_manifest(c, out, opt, report, commands);
  if (opt.log) *opt.log << "trajfuse run: report -> " << join(out, "report.html") << '\n';
}

}  // namespace trajfuse::sim
