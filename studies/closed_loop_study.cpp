#include "studies/closed_loop_study.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <thread>

#include "eval/eval_config.hpp"
#include "common/hash.hpp"
#include "predictor/checkpoint.hpp"
#include "predictor/context_net.hpp"
#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/online_chain.hpp"
#include "predictor/version.hpp"
#include "studies/closed_loop_report.hpp"
#include "studies/seed_range.hpp"
#include "studies/closed_loop_study_stats.hpp"
#include "common/child_runner.hpp"
#include "common/shell_quote.hpp"
#include "scenario/scenario.hpp"
#include "scenario/scenario_overrides.hpp"

namespace trajfuse::sim {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

namespace {

constexpr const char* kInputsFile = "inputs.json";

std::string absolute(const std::string& path) { return fs::absolute(path).lexically_normal().string(); }

void must_be_file(const char* flag, const std::string& path) {
  if (!fs::is_regular_file(path)) throw InputError(std::string(flag) + ": file not found: " + path);
}

// Variant names are compared through the one table (predictor/online_chain.hpp).
bool is_variant(const std::string& name, OnlineVariant v) { return parse_online_variant(name) == v; }
bool needs_baseline(const std::string& v) {
  return is_variant(v, OnlineVariant::baseline) || is_variant(v, OnlineVariant::fused);
}

// What the runs were made from; a rerun into the same folder must agree on it
// (scenario hashes compared for the scenarios both name).
Json study_inputs(const StudyRequest& r, const StudyPlan& p) {
  Json scen = Json::object();
  for (std::size_t i = 0; i < p.scenario_names.size(); ++i) scen[p.scenario_names[i]] = sha256_file(p.scenario_files[i]);
  auto file_hash = [](const std::string& f) { return f.empty() ? Json(nullptr) : Json(sha256_file(f)); };
  Json inputs{{"config_hash", p.config_hash},
              {"baseline_checkpoint_sha256", file_hash(r.baseline_checkpoint)},
              {"fusion_checkpoint_sha256", file_hash(r.fusion_checkpoint)},
              {"external_command", r.external_command.empty() ? Json(nullptr) : Json(r.external_command)},
              {"duration", r.duration ? Json(*r.duration) : Json(nullptr)},
              {"scenarios_sha256", scen}};
  // Only when given: studies on the built-in harness settings keep their manifest.
  if (!r.sim_config_file.empty()) inputs["sim_config_hash"] = sha256_hex(dump_json(sim_config_to_json(p.sim)));
  // Only with overrides, so a study without them records what it did before.
  if (!r.sets.empty()) inputs["sets"] = r.sets;
  // Only where the oracle runs with a given bound (its runs were made with it).
  const bool has_oracle = std::any_of(p.variants.begin(), p.variants.end(),
                                      [](const std::string& v) { return is_variant(v, OnlineVariant::oracle); });
  if (has_oracle && r.oracle_iterations) inputs["oracle_iterations"] = *r.oracle_iterations;
  return inputs;
}

void check_same_inputs(const std::string& dir, const Json& now) {
  const fs::path f = fs::path(dir) / kInputsFile;
  if (!fs::is_regular_file(f)) return;
  nlohmann::json before;
  try {
    before = read_json_file(f.string());
  } catch (const InputError&) {
    return;  // unreadable: rewritten below
  }
  auto differs = [&](const char* key) {
    return before.contains(key) && !before[key].is_null() && !now[key].is_null() &&
           before[key].dump() != now[key].dump();
  };
  for (const char* key :
       {"config_hash", "baseline_checkpoint_sha256", "fusion_checkpoint_sha256", "external_command", "duration"}) {
    const bool duration_changed = std::string(key) == "duration" && before.contains(key) &&
                                  before[key].dump() != now[key].dump();
    if (differs(key) || duration_changed) {
      throw InputError("--out " + dir + ": holds runs made with another " + std::string(key) +
                       " (see " + f.string() + "); use a new --out folder");
    }
  }
  if (before.contains("oracle_iterations") && now.contains("oracle_iterations") &&
      before["oracle_iterations"].dump() != now["oracle_iterations"].dump()) {
    throw InputError("--out " + dir + ": holds oracle runs made with another --oracle-iterations (see " + f.string() +
                     "); use a new --out folder");
  }
  if (before.value("sets", nlohmann::json()) != nlohmann::json(now.value("sets", Json()))) {
    throw InputError("--out " + dir + ": holds runs made with other --set overrides (see " + f.string() +
                     "); use a new --out folder");
  }
  if (before.contains("scenarios_sha256")) {
    for (const auto& [name, sha] : now["scenarios_sha256"].items()) {
      const auto& old = before["scenarios_sha256"];
      if (old.contains(name) && old[name] != sha.get<std::string>()) {
        throw InputError("--out " + dir + ": holds runs of another version of scenario '" + name +
                         "'; use a new --out folder");
      }
    }
  }
}

}  // namespace

std::vector<std::uint64_t> parse_seed_range(const std::string& text) {
  const std::vector<std::int64_t> seeds = parse_seed_range(text, kMaxSeedsInRange, "--seeds:");
  return std::vector<std::uint64_t>(seeds.begin(), seeds.end());
}

StudyPlan plan_study(const StudyRequest& r) {
  StudyPlan p;
  if (r.scenario_files.empty()) throw InputError("--scenario: give at least one scenario file");
  if (r.variants.empty()) throw InputError("--predictor: give at least one variant");
  if (r.out_dir.empty()) throw InputError("--out: an output folder is required");
  if (r.duration && !(*r.duration > 0.0)) throw InputError("--duration: must be > 0 s");
  if (r.jobs < 1) throw InputError("--jobs: must be at least 1, got " + std::to_string(r.jobs));
  if (!(r.run_timeout > 0)) throw InputError("--run-timeout: must be > 0 s");
  p.seeds = parse_seed_range(r.seeds);

  for (const auto& f : r.scenario_files) {
    must_be_file("--scenario", f);
    std::vector<ScenarioOverride> overrides;
    for (const auto& text : r.sets) overrides.push_back(parse_override(text));
    const Scenario s = load_scenario_with_overrides(f, overrides);  // strict: errors name file:line and key
    if (std::find(p.scenario_names.begin(), p.scenario_names.end(), s.name) != p.scenario_names.end()) {
      throw InputError("--scenario: two scenarios are named '" + s.name + "' (" + f +
                       "); run folders are named after the scenario");
    }
    p.scenario_names.push_back(s.name);
    p.scenario_files.push_back(absolute(f));
  }

  std::set<std::string> seen;
  for (const auto& v : r.variants) {
    parse_online_variant(v);  // InputError naming the valid names
    if (!seen.insert(v).second) throw InputError("--predictor: '" + v + "' is given twice");
    p.variants.push_back(v);
  }
  const bool any_baseline = std::any_of(p.variants.begin(), p.variants.end(), needs_baseline);
  const bool any_fused = seen.count(to_string(OnlineVariant::fused)) > 0;
  const bool any_external = seen.count(to_string(OnlineVariant::external)) > 0;
  if (any_baseline && r.baseline_checkpoint.empty()) {
    throw InputError("--baseline-checkpoint: the variants baseline and fused need the context_net checkpoint "
                     "(trajfuse train-baseline)");
  }
  if (!any_baseline && !r.baseline_checkpoint.empty()) {
    throw InputError("--baseline-checkpoint: given, but no variant uses it (baseline, fused)");
  }
  if (any_fused && r.fusion_checkpoint.empty()) {
    throw InputError("--fusion-checkpoint: the variant fused needs the fusion checkpoint (trajfuse train-fusion)");
  }
  if (!any_fused && !r.fusion_checkpoint.empty()) {
    throw InputError("--fusion-checkpoint: given, but no variant uses it (fused)");
  }
  if (any_external && r.external_command.empty()) {
    throw InputError("--external: the variant external needs the predictor's command");
  }
  if (!any_external && !r.external_command.empty()) {
    throw InputError("--external: given, but no variant uses it (external)");
  }
  // Load the checkpoints once here: a damaged one fails now, not in every child.
  if (any_baseline) {
    must_be_file("--baseline-checkpoint", r.baseline_checkpoint);
    try {
      load_context_net(r.baseline_checkpoint);
    } catch (const InputError& e) {
      throw InputError(std::string("--baseline-checkpoint: ") + e.what());
    }
  }
  if (any_fused) {
    must_be_file("--fusion-checkpoint", r.fusion_checkpoint);
    try {
      load_checkpoint(r.fusion_checkpoint);
    } catch (const InputError& e) {
      throw InputError(std::string("--fusion-checkpoint: ") + e.what());
    }
  }
  if (!r.config_file.empty()) must_be_file("--config", r.config_file);
  p.config = load_closed_loop_config(r.config_file);
  if (!r.sim_config_file.empty()) {
    must_be_file("--sim-config", r.sim_config_file);
    p.sim = load_sim_config(r.sim_config_file);
  }
  p.config_hash = sha256_hex(dump_json(closed_loop_config_to_json(p.config)));

  const EvalConfig eval_defaults;
  p.bootstrap_resamples = r.bootstrap_resamples > 0 ? r.bootstrap_resamples : eval_defaults.bootstrap_resamples;
  p.bootstrap_seed = r.bootstrap_resamples > 0 ? r.bootstrap_seed : eval_defaults.bootstrap_seed;
  p.bootstrap_confidence = r.bootstrap_confidence > 0 ? r.bootstrap_confidence : eval_defaults.bootstrap_confidence;

  if (r.executable.empty()) throw RuntimeFailure("closed-loop study: no trajfuse executable to run the runs with");
  const std::string& exe = r.executable;
  const fs::path root = fs::absolute(r.out_dir).lexically_normal();
  for (std::size_t i = 0; i < p.scenario_names.size(); ++i) {
    for (const auto& v : p.variants) {
      for (std::uint64_t seed : p.seeds) {
        PlannedRun run;
        run.key = {p.scenario_names[i], v, seed};
        run.scenario_file = p.scenario_files[i];
        run.dir = (root / "runs" / p.scenario_names[i] / v / ("seed-" + std::to_string(seed))).string();
        run.log = run.dir + ".log";
        run.argv = {exe, "closed-loop", "--scenario", run.scenario_file, "--seeds", std::to_string(seed),
                    "--predictor", v, "--out", run.dir};
        if (!r.config_file.empty()) run.argv.insert(run.argv.end(), {"--config", absolute(r.config_file)});
        if (!r.sim_config_file.empty()) {
          run.argv.insert(run.argv.end(), {"--sim-config", absolute(r.sim_config_file)});
        }
        if (needs_baseline(v)) run.argv.insert(run.argv.end(), {"--baseline-checkpoint", absolute(r.baseline_checkpoint)});
        if (is_variant(v, OnlineVariant::fused)) run.argv.insert(run.argv.end(), {"--fusion-checkpoint", absolute(r.fusion_checkpoint)});
        if (is_variant(v, OnlineVariant::external)) run.argv.insert(run.argv.end(), {"--external", r.external_command});
        if (!r.cache_dir.empty()) run.argv.insert(run.argv.end(), {"--cache-dir", absolute(r.cache_dir)});
        if (r.duration) run.argv.insert(run.argv.end(), {"--duration", format_double(*r.duration)});
        for (const auto& text : r.sets) run.argv.insert(run.argv.end(), {"--set", text});
        if (r.oracle_iterations && is_variant(v, OnlineVariant::oracle)) {
          run.argv.insert(run.argv.end(), {"--oracle-iterations", std::to_string(*r.oracle_iterations)});
        }
        p.runs.push_back(std::move(run));
      }
    }
  }
  return p;
}

bool is_single_run(const StudyPlan& plan) { return plan.runs.size() == 1; }

namespace {

// Runs plan.runs[todo[k]] as child processes, request.jobs at a time; the
// seconds each took go to `seconds`, and what failed (with the command that
// reruns it) to the returned list, both indexed like plan.runs. One thread
// starts and polls them all (as the sweep runner does): a process with a
// single thread forks its runs instead of loading trajfuse again for each
// (common/process.hpp), which is most of a short run's cost.
std::vector<std::string> run_pending(const StudyRequest& request, const StudyPlan& plan,
                                     const std::vector<std::size_t>& todo, std::vector<double>& seconds) {
  InterruptGuard signals;  // an interrupt ends the running children and starts no new one
  struct Active {
    std::size_t index;  // into plan.runs
    ChildRun child;
    std::unique_ptr<TimedChild> process;
  };
  std::vector<std::string> failure(plan.runs.size());
  std::vector<Active> active;
  std::size_t next = 0;
  std::size_t done = 0;
  const std::size_t jobs = static_cast<std::size_t>(std::max(1, request.jobs));
  auto ended = [&](std::size_t index, const std::string& why, double s) {
    seconds[index] = s;
    failure[index] = why;
    ++done;
    if (request.progress) {
      char buf[64];
      std::snprintf(buf, sizeof buf, " (%.1f s)", s);
      request.progress("[" + std::to_string(done) + "/" + std::to_string(todo.size()) + "] " +
                       run_label(plan.runs[index].key) + (why.empty() ? " finished" : " FAILED") + buf);
    }
  };
  while (!active.empty() || (next < todo.size() && !interrupted())) {
    while (active.size() < jobs && next < todo.size() && !interrupted()) {
      const std::size_t index = todo[next++];
      const PlannedRun& run = plan.runs[index];
      ChildRun child{.name = "run " + run_label(run.key),
                     .argv = run.argv,
                     .log = run.log,
                     .limits = ChildLimits(request.run_timeout)};
      try {
        std::error_code e;
        fs::remove_all(run.dir, e);  // half-written: redo from scratch
        fs::create_directories(fs::path(run.dir).parent_path(), e);
        std::ofstream(run.log, std::ios::trunc);  // this run's log only
        auto process = std::make_unique<TimedChild>(child.argv, child.log, child.limits);
        active.push_back(Active{index, std::move(child), std::move(process)});
      } catch (const std::exception& e) {
        ended(index, child.name + " failed (" + e.what() + "); log " + run.log + "; rerun: " + shell_command(run.argv),
              0.0);
      }
    }
    if (interrupted()) {
      for (auto& a : active) a.process->terminate();
    }
    for (auto it = active.begin(); it != active.end();) {
      if (!it->process->poll()) {
        ++it;
        continue;
      }
      const PlannedRun& run = plan.runs[it->index];
      ChildOutcome outcome;
      outcome.exit_code = it->process->exit_code();
      outcome.timed_out = it->process->timed_out();
      outcome.attempts = 1;
      outcome.seconds = it->process->seconds();
      std::string why;
      if (interrupted()) {
        why = it->child.name + " interrupted (SIGINT/SIGTERM; its process group was killed)";
      } else if (!outcome.ok()) {
        why = child_failure(it->child, outcome);
      } else if (!run_is_complete(run.dir, run.key)) {
        why = it->child.name + " failed (exit 0 but no complete manifest.json); log " + run.log + "; rerun: " +
              shell_command(run.argv);
      }
      ended(it->index, why, outcome.seconds);
      it = active.erase(it);
    }
    // Runs take a tenth of a second and more: a few ms between polls costs nothing.
    if (!active.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (interrupted()) {
    throw RuntimeFailure("interrupted (SIGINT/SIGTERM): the running runs were killed, " + std::to_string(done) +
                         " ended in this call; the finished ones are kept: rerun the same command to resume");
  }
  return failure;
}

void write_study_manifest(const fs::path& root, const StudyRequest& request, const StudyPlan& plan,
                          const Json& inputs, const std::vector<bool>& complete, const StudyAggregate& agg,
                          const std::string& sumo_version, const std::vector<std::string>& written) {
  Json m;
  m["format"] = kClosedLoopStudyManifestFormat;
  Json scen = Json::array();
  for (std::size_t i = 0; i < plan.scenario_names.size(); ++i) {
    scen.push_back({{"name", plan.scenario_names[i]}, {"file", plan.scenario_files[i]},
                    {"sha256", inputs["scenarios_sha256"][plan.scenario_names[i]]}});
  }
  m["scenarios"] = scen;
  m["seeds"] = plan.seeds;
  m["variants"] = plan.variants;
  m["inputs"] = inputs;
  m["provenance"] = {{"trajfuse_version", kVersion},
                     {"git_commit", kGitCommit},
                     {"build_type", kBuildType},
                     {"config_hash", plan.config_hash},
                     {"config_file", request.config_file.empty() ? std::string() : absolute(request.config_file)}};
  m["sumo_version"] = sumo_version;
  m["bootstrap"] = {{"resamples", plan.bootstrap_resamples},
                    {"seed", plan.bootstrap_seed},
                    {"confidence", plan.bootstrap_confidence}};
  Json runs = Json::array();
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    runs.push_back({{"run", run_label(plan.runs[i].key)},
                    {"path", fs::relative(plan.runs[i].dir, root).string()},
                    {"complete", static_cast<bool>(complete[i])}});
  }
  m["runs"] = runs;
  m["failed_runs"] = agg.failed_runs;
  m["files"] = written;
  write_text_file_atomic((root / "manifest.json").string(), m.dump(2) + "\n");
}

}  // namespace

StudyOutcome run_study(const StudyRequest& request, const StudyPlan& plan) {
  const auto t0 = Clock::now();
  StudyOutcome out;
  out.planned = static_cast<int>(plan.runs.size());
  const fs::path root = fs::absolute(request.out_dir).lexically_normal();
  std::error_code ec;
  fs::create_directories(root, ec);
  if (!fs::is_directory(root)) throw InputError("--out " + request.out_dir + ": cannot create the folder: " + ec.message());
  const Json inputs = study_inputs(request, plan);
  check_same_inputs(root.string(), inputs);
  // The study is changing: its old manifest must not vouch for it meanwhile.
  fs::remove(root / "manifest.json", ec);
  write_text_file_atomic((root / kInputsFile).string(), inputs.dump(2) + "\n");

  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    if (run_is_complete(plan.runs[i].dir, plan.runs[i].key)) {
      ++out.reused;
    } else {
      todo.push_back(i);
    }
  }
  if (request.progress && out.reused > 0) {
    request.progress(std::to_string(out.reused) + " of " + std::to_string(out.planned) +
                     " runs already finished, kept");
  }

  std::vector<double> seconds(plan.runs.size(), 0.0);
  std::vector<std::string> failure = run_pending(request, plan, todo, seconds);
  out.ran = static_cast<int>(todo.size());

  // Aggregate every finished run; anything else is named and left out.
  std::vector<RunRecord> records;
  std::vector<bool> complete(plan.runs.size(), false);
  std::string sumo_version;
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    const PlannedRun& run = plan.runs[i];
    if (!failure[i].empty()) continue;
    try {
      records.push_back(read_run_folder(run.dir));
      complete[i] = true;
      if (sumo_version.empty()) {
        const auto m = read_json_file(run.dir + "/manifest.json");
        if (m.contains("sumo_version") && m["sumo_version"].is_string()) sumo_version = m["sumo_version"];
      }
    } catch (const InputError& e) {
      failure[i] = "run " + run_label(run.key) + " left unreadable output (" + e.what() +
                   "); rerun: " + shell_command(run.argv);
    }
  }
  for (const auto& f : failure) {
    if (!f.empty()) out.failures.push_back(f);
  }
  out.failed = static_cast<int>(out.failures.size());

  StudyScoring scoring;
  scoring.tick = plan.config.tick;
  scoring.warnings = plan.config.warnings;
  scoring.bootstrap_resamples = plan.bootstrap_resamples;
  scoring.bootstrap_seed = plan.bootstrap_seed;
  scoring.bootstrap_confidence = plan.bootstrap_confidence;
  const StudyAggregate agg = aggregate_study(records, plan.scenario_names, plan.variants, plan.seeds, scoring);
  const std::string provenance = std::string("trajfuse ") + kVersion + " (commit " + kGitCommit + ", " + kBuildType +
                                 " build), closed-loop config sha256 " + plan.config_hash.substr(0, 16) +
                                 "..., bootstrap over seeds: " + std::to_string(plan.bootstrap_resamples) +
                                 " resamples, seed " + std::to_string(plan.bootstrap_seed);
  out.written = write_closed_loop_report(root.string(), agg, records, provenance);

  Json timing;
  timing["format"] = "trajfuse.timing/1";
  timing["wall_seconds"] = std::chrono::duration<double>(Clock::now() - t0).count();
  timing["jobs"] = request.jobs;
  Json per_run = Json::object();
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    if (seconds[i] > 0) per_run[run_label(plan.runs[i].key)] = seconds[i];
  }
  timing["run_seconds"] = per_run;
  write_text_file_atomic((root / "timing.json").string(), timing.dump(2) + "\n");
  out.written.push_back("timing.json");
  out.written.push_back(kInputsFile);

  write_study_manifest(root, request, plan, inputs, complete, agg, sumo_version, out.written);
  out.written.push_back("manifest.json");
  return out;
}

}  // namespace trajfuse::sim
