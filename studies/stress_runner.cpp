#include "studies/stress_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "closedloop/closed_loop_config.hpp"
#include "common/hash.hpp"
#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/version.hpp"
#include "studies/closed_loop_study_runs.hpp"
#include "studies/closed_loop_study_stats.hpp"
#include "studies/stress_report.hpp"
#include "studies/study_pipeline.hpp"
#include "studies/sweep_runner.hpp"

namespace trajfuse::sim {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

namespace {

std::string join(const fs::path& a, const std::string& b) { return (a / b).string(); }

void say(const StressOptions& o, const std::string& line) {
  if (o.log) *o.log << "trajfuse stress: " << line << '\n';
}

// The simulate sweep of the training: every family's scenario (default keys)
// x the training and held-out seeds.
SweepConfig training_sweep(const StressConfig& c) {
  SweepConfig s;
  s.name = c.name + "-training";
  s.command = "simulate";
  for (const auto& f : c.families) s.scenarios.emplace_back(f.name, f.scenario_file);
  s.seeds = c.training->seeds;
  s.seeds.insert(s.seeds.end(), c.training->heldout_seeds.begin(), c.training->heldout_seeds.end());
  s.args = {"--duration", format_double(c.training->duration), "--quiet"};
  s.job = c.job;
  s.summary = {{"samples", "manifest.json", "counts.samples"}};
  s.file = c.file;
  s.text = "stress training\n" + c.text + "\nduration " + format_double(c.training->duration);
  return s;
}

// Concatenates the samples of every family x seed of one split, in config order.
void write_split(const SweepConfig& sweep, const std::string& sim_out, const std::vector<std::int64_t>& seeds,
                 const std::string& path) {
  const std::vector<SweepJob> jobs = expand_grid(sweep);
  AtomicFileWriter out(path);
  for (const auto& [family, file] : sweep.scenarios) {
    for (auto seed : seeds) {
      const auto it = std::find_if(jobs.begin(), jobs.end(), [&, &name = family](const SweepJob& j) { return j.scenario == name && j.seed == seed; });
      const std::string samples = join(job_dir(sim_out, *it), "samples.jsonl");
      std::ifstream in(samples, std::ios::binary);
      if (!in) throw RuntimeFailure(samples + ": cannot read the training simulation's samples");
      out.stream() << in.rdbuf();
    }
  }
  out.commit();
}

// Trains (or finds, on a rerun) the baseline and fusion checkpoints.
std::pair<std::string, std::string> train(const StressConfig& c, const StressOptions& o) {
  const fs::path root = fs::path(o.out_dir) / "training";
  const std::string sim = join(root, "sim"), data = join(root, "data"), models = join(root, "models"),
                    logs = join(root, "logs");
  fs::create_directories(data);
  fs::create_directories(models);
  fs::create_directories(logs);
  const std::string baseline = join(models, "context_net.json"), fusion = join(models, "fusion.json");
  if (fs::exists(baseline) && fs::exists(fusion)) return {baseline, fusion};

  const SweepConfig sweep = training_sweep(c);
  say(o, "training: simulating " + std::to_string(sweep.scenarios.size() * sweep.seeds.size()) + " runs -> " + sim);
  SweepRunOptions so;
  so.out_dir = sim;
  so.jobs = o.jobs;
  so.executable = o.executable;
  const SweepRunResult r = run_sweep(sweep, so);
  if (!r.failures.empty()) throw RuntimeFailure("training simulation failed: " + r.failures.front());
  const std::string train_file = join(data, "train.jsonl"), held = join(data, "heldout.jsonl"),
                    trainheld = join(data, "train_heldout.jsonl"), preds = join(data, "baseline_train_heldout.jsonl");
  write_split(sweep, sim, c.training->seeds, train_file);
  write_split(sweep, sim, c.training->heldout_seeds, held);
  std::vector<std::int64_t> both = c.training->seeds;
  both.insert(both.end(), c.training->heldout_seeds.begin(), c.training->heldout_seeds.end());
  write_split(sweep, sim, both, trainheld);

  StudyStep tb{"train-baseline", {"train-baseline", "--train", train_file, "--heldout", held, "--out", baseline, "--quiet"}, {baseline}};
  if (c.training->baseline_epochs > 0) tb.args.insert(tb.args.end(), {"--epochs", std::to_string(c.training->baseline_epochs)});
  StudyStep pr{"predict-train-heldout",
               {"predict", "--predictor", "context_net", "--checkpoint", baseline, "--samples", trainheld, "--out", preds},
               {preds}};
  StudyStep tf{"train-fusion",
               {"train-fusion", "--train", train_file, "--heldout", held, "--baseline", preds, "--out", fusion, "--quiet"},
               {fusion}};
  if (c.training->fusion_epochs > 0) tf.args.insert(tf.args.end(), {"--epochs", std::to_string(c.training->fusion_epochs)});
  for (const StudyStep* s : {&tb, &pr, &tf}) {
    if (std::all_of(s->outputs.begin(), s->outputs.end(), [](const auto& f) { return fs::exists(f); })) continue;
    say(o, "training: " + s->name);
    run_step(*s, o.executable, logs);
  }
  return {baseline, fusion};
}

double nan() { return std::numeric_limits<double>::quiet_NaN(); }

// The finished folder of (family, level, seed, variant) in one of `sweep_outs`.
std::string run_dir(const std::vector<std::string>& sweep_outs, const StressFamily& f, const std::string& level,
                    std::int64_t seed, const std::string& variant, const std::vector<SweepJob>& jobs) {
  for (const auto& j : jobs) {
    if (j.scenario == f.name && j.seed == seed && j.variant == variant && j.params.size() == 1 &&
        j.params.front().second == level) {
      for (const auto& out : sweep_outs) {
        if (job_complete(job_dir(out, j))) return job_dir(out, j);
      }
      throw RuntimeFailure("stress: run " + j.id + " has not finished in " + sweep_outs.front() +
                           (sweep_outs.size() > 1 ? " or the other shards" : "") + "; rerun the command");
    }
  }
  throw RuntimeFailure("stress: no job for " + f.name + " " + level + " seed " + std::to_string(seed) + " " + variant);
}

}  // namespace

StressResult aggregate_stress(const StressConfig& c, const std::vector<std::string>& sweep_out) {
  const SweepConfig sweep = stress_sweep(c, "b", "f", "");
  const std::vector<SweepJob> jobs = expand_grid(sweep);
  const ClosedLoopConfig cl;
  StudyScoring scoring;
  scoring.tick = cl.tick;
  scoring.warnings = cl.warnings;
  scoring.bootstrap_resamples = c.bootstrap_resamples;
  scoring.bootstrap_seed = c.bootstrap_seed;
  scoring.bootstrap_confidence = c.confidence;

  StressResult out;
  out.variants = c.variants;
  out.seeds = c.seeds;
  out.confidence = c.confidence;
  std::vector<std::uint64_t> seeds(c.seeds.begin(), c.seeds.end());
  for (const auto& f : c.families) {
    StressFamilyResult fr;
    fr.family = f;
    std::vector<RunRecord> records;
    std::vector<std::string> labels;
    for (const auto& level : f.levels) {
      const std::string label = f.name + "@" + level;
      labels.push_back(label);
      for (const auto& v : c.variants) {
        for (auto seed : c.seeds) {
          const std::string dir = run_dir(sweep_out, f, level, seed, v, jobs);
          RunRecord r = read_run_folder(dir);
          r.metrics.key = {label, v, static_cast<std::uint64_t>(seed)};
          records.push_back(std::move(r));
        }
      }
    }
    const StudyAggregate agg = aggregate_study(records, labels, c.variants, seeds, scoring);
    // collided[variant][level][seed]
    std::map<std::string, std::vector<std::vector<int>>> collided;
    std::size_t ri = 0;
    for (std::size_t li = 0; li < f.levels.size(); ++li) {
      for (const auto& v : c.variants) {
        StressCell cell;
        cell.level = f.levels[li];
        cell.value = f.level_values[li];
        cell.variant = v;
        for (std::size_t si = 0; si < c.seeds.size(); ++si, ++ri) {
          const RunMetrics& m = records[ri].metrics;
          cell.collided.push_back(m.collisions > 0 ? 1 : 0);
        }
        cell.runs = static_cast<int>(cell.collided.size());
        cell.collided_runs = static_cast<int>(std::count(cell.collided.begin(), cell.collided.end(), 1));
        cell.rate = wilson_interval(cell.collided_runs, cell.runs);
        const auto s = std::find_if(agg.summaries.begin(), agg.summaries.end(),
                                    [&](const VariantSummary& x) { return x.scenario == labels[li] && x.variant == v; });
        if (s != agg.summaries.end()) {
          cell.collisions = s->collisions;
          cell.distance_m = s->ego_distance_m;
          cell.hard_brakes = s->hard_brakes;
          cell.warning_recall = s->warnings.recall;
          cell.warning_precision = s->warnings.precision;
          cell.event_recall = s->warnings.event_recall;
          cell.median_lead_time = s->warnings.lead.count > 0 ? s->warnings.lead.median : nan();
          cell.min_ttc = s->min_ttc;
        }
        collided[v].push_back(cell.collided);
        fr.cells.push_back(std::move(cell));
      }
    }
    for (const auto& v : c.variants) {
      fr.critical.emplace_back(v, critical_difficulty(collided[v], c.bootstrap_resamples, c.bootstrap_seed, c.confidence));
    }
    auto has = [&](const std::string& v) { return collided.count(v) > 0; };
    std::vector<std::pair<std::string, std::string>> pairs = {{"fused", "baseline"}, {"fused", "cv"}, {"oracle", "fused"}};
    for (const auto& [a, b] : pairs) {
      if (!has(a) || !has(b)) continue;
      StressPair p{a, b, paired_critical_difference(collided[a], collided[b], c.bootstrap_resamples, c.bootstrap_seed,
                                                    c.confidence), ""};
      p.verdict = p.critical ? critical_verdict(*p.critical) : "n/a";
      fr.pairs.push_back(std::move(p));
    }
    out.families.push_back(std::move(fr));
  }
  return out;
}

std::string run_stress(const StressConfig& c, const StressOptions& o) {
  const auto t0 = Clock::now();
  fs::create_directories(o.out_dir);
  std::string baseline = c.baseline_checkpoint, fusion = c.fusion_checkpoint;
  double training_seconds = 0.0;
  const bool merging = !o.merge_from.empty();
  if (merging && stress_needs_checkpoints(c) && baseline.empty()) {
    // The shards trained the same models from the same seeds; the first one's are recorded.
    baseline = join(fs::path(o.merge_from.front()) / "training" / "models", "context_net.json");
    fusion = join(fs::path(o.merge_from.front()) / "training" / "models", "fusion.json");
    if (!fs::exists(baseline) || !fs::exists(fusion)) throw RuntimeFailure("--merge: " + o.merge_from.front() + ": no trained models");
  } else if (stress_needs_checkpoints(c) && baseline.empty()) {
    const auto t = Clock::now();
    std::tie(baseline, fusion) = train(c, o);
    training_seconds = std::chrono::duration<double>(Clock::now() - t).count();
  }
  // The study's identity: the config's bytes, the checkpoints' contents and
  // every scenario's (sweep_config_hash adds those), so another config, model
  // or quick view into the same folder is refused by the sweep.
  std::string identity = "stress\n" + c.text + "\nseeds";
  for (auto s : c.seeds) identity += " " + std::to_string(s);
  identity += "\nvariants";
  for (const auto& v : c.variants) identity += " " + v;
  for (const auto& f : c.families) {
    identity += "\nfamily " + f.name + " " + f.parameter;
    for (const auto& l : f.levels) identity += " " + l;
  }
  if (!baseline.empty()) identity += "\nbaseline " + sha256_file(baseline) + "\nfusion " + sha256_file(fusion);
  const SweepConfig sweep = stress_sweep(c, baseline, fusion, identity);

  SweepRunOptions so;
  so.out_dir = o.out_dir;
  so.jobs = o.jobs;
  so.shard = o.shard;
  so.executable = o.executable;
  so.progress_bar = o.progress_bar;
  say(o, std::string(merging ? "merging " : "") + std::to_string(expand_grid(sweep).size()) + " closed-loop runs (" + std::to_string(c.families.size()) +
             " families, " + std::to_string(c.seeds.size()) + " seeds, " + std::to_string(c.variants.size()) +
             " variants)" + (o.shard.whole() ? "" : ", shard " + o.shard.text()));
  const auto ts = Clock::now();
  SweepRunResult r;
  if (merging) {
    r.jobs = expand_grid(sweep).size();
    r.resumed = r.jobs;
  } else {
    r = run_sweep(sweep, so);
  }
  const double sweep_seconds = std::chrono::duration<double>(Clock::now() - ts).count();
  if (!r.failures.empty()) {
    std::string all;
    for (const auto& f : r.failures) all += "\n  " + f;
    throw RuntimeFailure(std::to_string(r.failures.size()) + " of " + std::to_string(r.jobs) +
                         " runs failed (the others are kept; rerun the same command to finish):" + all);
  }
  std::ostringstream summary;
  if (!o.shard.whole()) {
    summary << "stress shard " << o.shard.text() << ": " << r.jobs << " runs (" << r.resumed << " kept, " << r.ran
            << " run now) -> " << o.out_dir << "; aggregate by running without --shard on the union of the shards\n";
    return summary.str();
  }

  const StressResult result = aggregate_stress(c, merging ? o.merge_from : std::vector<std::string>{o.out_dir});
  Json provenance{{"trajfuse_version", kVersion},
                  {"git_commit", kGitCommit},
                  {"build_type", kBuildType},
                  {"config_file", fs::absolute(c.file).lexically_normal().string()},
                  {"config_sha256", sha256_hex(c.text)},
                  {"study_hash", sweep_config_hash(sweep)},
                  {"baseline_checkpoint", baseline},
                  {"baseline_checkpoint_sha256", baseline.empty() ? Json(nullptr) : Json(sha256_file(baseline))},
                  {"fusion_checkpoint", fusion},
                  {"fusion_checkpoint_sha256", fusion.empty() ? Json(nullptr) : Json(sha256_file(fusion))},
                  {"trained_by_the_command", c.baseline_checkpoint.empty() && !baseline.empty()}};
  if (c.training && c.baseline_checkpoint.empty()) {
    provenance["training"] = {{"seeds", c.training->seeds},
                              {"heldout_seeds", c.training->heldout_seeds},
                              {"duration", c.training->duration}};
  }
  const std::vector<std::string> written = write_stress_report(o.out_dir, c, result, provenance);

  Json timing;
  timing["format"] = "trajfuse.timing/1";
  timing["wall_seconds"] = std::chrono::duration<double>(Clock::now() - t0).count();
  timing["training_seconds"] = training_seconds;
  timing["runs_seconds"] = sweep_seconds;
  timing["runs"] = r.jobs;
  timing["runs_resumed"] = r.resumed;
  timing["jobs"] = o.jobs;
  write_text_file_atomic(join(o.out_dir, "timing.json"), timing.dump(2) + "\n");

  Json m;
  m["format"] = kStressManifestFormat;
  m["provenance"] = provenance;
  m["seeds"] = c.seeds;
  m["variants"] = c.variants;
  Json fams = Json::array();
  for (const auto& f : c.families) {
    fams.push_back({{"name", f.name}, {"scenario", f.scenario_file}, {"scenario_sha256", sha256_file(f.scenario_file)},
                    {"parameter", f.parameter}, {"levels", f.levels}});
  }
  m["families"] = fams;
  m["duration"] = c.duration;
  m["runs"] = r.jobs;
  m["files"] = written;
  write_text_file_atomic(join(o.out_dir, "manifest.json"), m.dump(2) + "\n");

  summary << stress_summary_text(result) << "stress: " << r.jobs << " runs (" << r.resumed << " kept, " << r.ran
          << " run now) -> " << join(o.out_dir, "stress.md") << '\n';
  return summary.str();
}

}  // namespace trajfuse::sim
