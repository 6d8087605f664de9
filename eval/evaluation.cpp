#include "eval/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <unordered_map>

#include "eval/metrics.hpp"
#include "predictor/errors.hpp"
#include "predictor/mode_candidates.hpp"
#include "predictor/validation.hpp"

namespace trajfuse {

std::size_t ScoreTable::add_column(std::string name) {
  columns.push_back(std::move(name));
  values.emplace_back(ids.size(), 0.0);
  return columns.size() - 1;
}

std::size_t ScoreTable::index(std::string_view name) const {
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (columns[c] == name) return c;
  }
  throw std::out_of_range("no column '" + std::string(name) + "' in the score table");
}

std::vector<std::size_t> align_records(const SampleSet& samples, const InputFile& file,
                                       const std::vector<std::string>& ids) {
  std::unordered_map<std::string_view, std::size_t> by_id;
  by_id.reserve(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    auto [it, fresh] = by_id.emplace(ids[i], i);
    if (!fresh) {
      throw InputError(file.where(i) + ": duplicate id " + shown_id(ids[i]) + " (first at " +
                       file.where(it->second) + ")");
    }
  }
  std::unordered_map<std::string_view, std::size_t> sample_index;
  sample_index.reserve(samples.records.size());
  std::vector<std::size_t> out(samples.records.size());
  for (std::size_t i = 0; i < samples.records.size(); ++i) {
    const std::string& id = samples.records[i].id;
    auto [first, fresh] = sample_index.emplace(id, i);
    if (!fresh) {
      throw InputError(samples.file.where(i) + ": duplicate sample id " + shown_id(id) + " (first at " +
                       samples.file.where(first->second) + ")");
    }
    auto it = by_id.find(id);
    if (it == by_id.end()) {
      throw InputError(file.where(ids.size()) + ": no record for sample " + shown_id(id) + " (" +
                       samples.file.where(i) + ")");
    }
    out[i] = it->second;
  }
  if (ids.size() != samples.records.size()) {
    for (std::size_t i = 0; i < ids.size(); ++i) {
      if (!sample_index.count(ids[i])) {
        throw InputError(file.where(i) + ": id " + shown_id(ids[i]) + " is not in the samples (" +
                         samples.file.path + ")");
      }
    }
  }
  return out;
}

Regime sample_regime(const EvalSample& s, const RegimeConfig& config) {
  if (!s.regime.empty()) return regime_from_name(s.regime);
  return label_regime(s.history, s.future, s.dt, config);
}

namespace {

template <class Record>
std::vector<std::string> ids_of(const std::vector<Record>& records) {
  std::vector<std::string> ids;
  ids.reserve(records.size());
  for (const auto& r : records) ids.push_back(r.id);
  return ids;
}

// Throws InputError prefixed with `where` when `check` throws one.
template <class Check>
void at(const std::string& where, Check check) {
  try {
    check();
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
}

void start_table(ScoreTable& t, const SampleSet& samples, const EvalConfig& config,
                 std::size_t min_history) {
  const std::size_t n = samples.records.size();
  t.ids.reserve(n);
  t.regimes.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const EvalSample& s = samples.records[i];
    at(samples.file.where(i), [&] {
      if (s.history.size() < min_history) {
        throw InputError("field 'history' needs at least " + std::to_string(min_history) + " points");
      }
      if (s.future.size() < 2) throw InputError("field 'future' needs at least 2 points");
      t.regimes.push_back(sample_regime(s, config.regime));
    });
    t.ids.push_back(s.id);
  }
}

std::string k_suffix(int k) { return "_" + std::to_string(k); }

// fuse --all-modes copies the baseline's probabilities through 17-digit JSON:
// they come back bit for bit, so anything above rounding is another file.
constexpr double kFusedProbTolerance = 1e-12;

// Columns of one K-mode predictor: <name>_ade/_fde of the most probable mode,
// then per k: <name>_minade_k, _minfde_k, _miss_k.
struct PredictorColumns {
  std::size_t ade, fde;
  std::vector<std::size_t> minade, minfde, miss;
};

// minADE_k / minFDE_k / miss_k of one sample's modes (displacements in file
// order, `order` by probability) into the columns of every k: the one piece
// of code for the baseline's, any predictions file's and the fused modes' metrics.
void score_top_k(ScoreTable& t, const PredictorColumns& c, std::size_t i, std::span<const Displacement> modes,
                 std::span<const int> order, const std::vector<int>& top_k, double miss_threshold) {
  for (std::size_t j = 0; j < top_k.size(); ++j) {
    const TopKScore s = top_k_score(modes, order, top_k[j], miss_threshold);
    t.values[c.minade[j]][i] = s.min_ade;
    t.values[c.minfde[j]][i] = s.min_fde;
    t.values[c.miss[j]][i] = s.miss ? 1.0 : 0.0;
  }
}

// The per-k columns <name>_minade_k, _minfde_k, _miss_k.
void add_top_k_columns(ScoreTable& t, const std::string& name, const std::vector<int>& top_k, PredictorColumns& c) {
  for (int k : top_k) {
    c.minade.push_back(t.add_column(name + "_minade" + k_suffix(k)));
    c.minfde.push_back(t.add_column(name + "_minfde" + k_suffix(k)));
    c.miss.push_back(t.add_column(name + "_miss" + k_suffix(k)));
  }
}

PredictorColumns add_predictor_columns(ScoreTable& t, const std::string& name,
                                       const std::vector<int>& top_k) {
  PredictorColumns c;
  c.ade = t.add_column(name + "_ade");
  c.fde = t.add_column(name + "_fde");
  add_top_k_columns(t, name, top_k, c);
  return c;
}

// Scores one K-mode prediction of sample i into its columns; returns the
// displacement of the most probable mode.
Displacement score_prediction(ScoreTable& t, const PredictorColumns& c, std::size_t i,
                              const Prediction& p, std::span<const Point2> truth,
                              const std::vector<int>& top_k, double miss_threshold,
                              std::vector<Displacement>& scratch) {
  scratch.clear();
  for (const auto& m : p.modes) scratch.push_back(displacement(m, truth));
  const std::vector<int> order = modes_by_probability(p.probs);
  const Displacement& top = scratch[static_cast<std::size_t>(order[0])];
  t.values[c.ade][i] = top.ade;
  t.values[c.fde][i] = top.fde;
  score_top_k(t, c, i, scratch, order, top_k, miss_threshold);
  return top;
}

void check_prediction_length(const Prediction& p, std::size_t horizon, const std::string& where) {
  if (static_cast<std::size_t>(p.modes.front().rows()) != horizon) {
    throw InputError(where + ": field 'modes' has " + std::to_string(p.modes.front().rows()) +
                     " points a mode, the sample's future has " + std::to_string(horizon));
  }
}

// A fused file is K-mode (fuse --all-modes) when its records carry modes:
// all of them or none.
bool has_fused_modes(const FusedSet& fused) {
  std::size_t with = 0;
  for (const auto& r : fused.records) with += r.modes.empty() ? 0 : 1;
  if (with == 0) return false;
  if (with != fused.records.size()) {
    for (std::size_t i = 0; i < fused.records.size(); ++i) {
      if (fused.records[i].modes.empty()) {
        throw InputError(fused.file.where(i) + ": no field 'modes', but other records of the file have them");
      }
    }
  }
  return true;
}

// The fused modes belong to this baseline prediction: one a mode, the
// baseline's probabilities, and the most probable one is the record's `fused`.
void check_fused_modes(const FusedRecord& f, const Prediction& p, int top, double tolerance,
                       const std::string& fused_where, const std::string& base_where) {
  if (f.modes.size() != p.modes.size()) {
    throw InputError(fused_where + ": field 'modes' has " + std::to_string(f.modes.size()) + " modes, " +
                     base_where + " has " + std::to_string(p.modes.size()));
  }
  for (std::size_t k = 0; k < p.probs.size(); ++k) {
    if (std::abs(f.probs[k] - p.probs[k]) > kFusedProbTolerance) {
      throw InputError(fused_where + ": field 'probs' differs from the baseline's probabilities in " + base_where);
    }
  }
  if ((f.modes[static_cast<std::size_t>(top)] - f.fused).cwiseAbs().maxCoeff() > tolerance) {
    throw InputError(fused_where + ": field 'fused' is not the fused most probable mode of field 'modes'");
  }
}

// A fused record fits its baseline prediction: the horizon, C_0 equal to the
// prediction's most probable mode `c0` (files from the same run), weights
// non-negative and summing to 1.
void check_fused_record(const FusedRecord& f, const Trajectory& c0, std::size_t horizon, const EvalConfig& config,
                        const std::string& fused_where, const std::string& base_where) {
  if (static_cast<std::size_t>(f.fused.rows()) != horizon) {
    throw InputError(fused_where + ": field 'fused' has " + std::to_string(f.fused.rows()) +
                     " points, the horizon is " + std::to_string(horizon));
  }
  if ((f.baseline - c0).cwiseAbs().maxCoeff() > config.baseline_tolerance) {
    throw InputError(fused_where + ": field 'baseline' differs from the most probable mode of " + base_where +
                     " by more than " + std::to_string(config.baseline_tolerance) +
                     " m (are the files from the same run?)");
  }
  double wsum = 0.0;
  for (double w : f.weights) {
    if (w < 0.0) throw InputError(fused_where + ": field 'weights' has a negative weight");
    wsum += w;
  }
  if (std::abs(wsum - 1.0) > config.weight_sum_tolerance) {
    throw InputError(fused_where + ": field 'weights' sums to " + std::to_string(wsum) + ", not 1");
  }
}

// Table 1's fused vs baseline, then with K-mode fusion the fused modes'
// minADE_k / minFDE_k against the baseline's, one pair per k.
std::vector<ComparedColumns> fusion_comparisons(const std::vector<int>& top_k, bool fused_modes) {
  std::vector<ComparedColumns> compared = {named_columns("fused", "baseline")};
  if (!fused_modes) return compared;
  for (int k : top_k) {
    const std::string ks = k_suffix(k);
    compared.push_back({"fused_top" + std::to_string(k), "baseline_top" + std::to_string(k), "fused_minade" + ks,
                        "baseline_minade" + ks, "fused_minfde" + ks, "baseline_minfde" + ks});
  }
  return compared;
}

}  // namespace

std::vector<DataSource> count_sources(const SampleSet& samples) {
  // Ordered maps: the report lists sources by name, reproducibly.
  std::map<std::string, std::pair<std::size_t, std::set<std::string>>> by_source;
  for (const auto& s : samples.records) {
    auto& entry = by_source[s.source.empty() ? std::string("unknown") : s.source];
    ++entry.first;
    if (!s.scene.empty()) entry.second.insert(s.scene);
  }
  std::vector<DataSource> out;
  for (const auto& [name, entry] : by_source) out.push_back({name, entry.first, entry.second.size()});
  return out;
}

Evaluation evaluate_fusion(const SampleSet& samples, const PredictionSet& baseline,
                           const FusedSet& fused, const PredictorConfig& predictor,
                           const EvalConfig& config) {
  Evaluation ev;
  ev.kind = EvaluationKind::kFusion;
  ev.predictors = {"baseline", "fused"};
  ev.top_k = config.top_k;
  ev.miss_threshold = config.miss_threshold;
  ev.inputs = {samples.file, baseline.file, fused.file};
  ev.sources = count_sources(samples);
  ScoreTable& t = ev.table;
  start_table(t, samples, config, static_cast<std::size_t>(predictor.history));
  const auto base_of = align_records(samples, baseline.file, ids_of(baseline.records));
  const auto fused_of = align_records(samples, fused.file, ids_of(fused.records));

  // Column layout (docs/evaluation.md lists every column).
  std::array<std::size_t, kNumFusionCandidates> cand_ade{}, cand_fde{}, kstar{}, weight{};
  for (int k = 0; k < kNumFusionCandidates; ++k) {
    const std::string name(kCandidateNames[k]);
    cand_ade[k] = t.add_column(name + "_ade");
    cand_fde[k] = t.add_column(name + "_fde");
  }
  const std::size_t cbar_ade = t.add_column("cbar_ade"), cbar_fde = t.add_column("cbar_fde");
  const std::size_t oe_ade = t.add_column("oracle_ekf_ade"), oe_fde = t.add_column("oracle_ekf_fde");
  const std::size_t oa_ade = t.add_column("oracle_all_ade"), oa_fde = t.add_column("oracle_all_fde");
  const std::size_t f_ade = t.add_column("fused_ade"), f_fde = t.add_column("fused_fde");
  for (int k = 0; k < kNumFusionCandidates; ++k) kstar[k] = t.add_column("kstar_" + std::string(kCandidateNames[k]));
  for (int k = 0; k < kNumFusionCandidates; ++k) weight[k] = t.add_column("w_" + std::string(kCandidateNames[k]));
  // The extended variant's extra candidates: their weights only (evaluate
  // does not rebuild them, so they have no ADE or k* columns here).
  // One model wrote the file, so every record has as many weights as the first.
  for (std::size_t i = 1; i < fused.records.size(); ++i) {
    if (fused.records[i].weight_count != fused.records[0].weight_count) {
      throw InputError(fused.file.where(i) + ": field 'weights' holds " +
                       std::to_string(fused.records[i].weight_count) + " numbers, the first record " +
                       std::to_string(fused.records[0].weight_count) + " (one model per file)");
    }
  }
  // Records that name their candidates (a model with the baseline's modes)
  // give the columns their names; otherwise the count does: 7 weights the
  // follow candidate, 8 the two sharp turns, 9 both.
  for (std::size_t i = 1; i < fused.records.size(); ++i) {
    if (fused.records[i].candidates != fused.records[0].candidates) {
      throw InputError(fused.file.where(i) + ": field 'candidates' differs from the first record's (one model per file)");
    }
  }
  const int extras = fused.records.empty() ? 0 : fused.records[0].weight_count - kNumFusionCandidates;
  std::vector<std::string> extra_names;
  if (!fused.records.empty() && !fused.records[0].candidates.empty()) {
    const auto& names = fused.records[0].candidates;
    extra_names.assign(names.begin() + kNumFusionCandidates, names.end());
  } else if (extras > 3) {
    throw InputError(fused.file.where(0) + ": " + std::to_string(fused.records[0].weight_count) +
                     " weights need the field 'candidates' to name them");
  } else {
    extra_names = extra_candidate_names(extras % 2 == 1, extras >= 2);
  }
  std::vector<std::size_t> w_extra;
  for (const std::string& name : extra_names) w_extra.push_back(t.add_column("w_" + name));
  std::array<std::size_t, kNumModes> pi{};
  for (int m = 0; m < kNumModes; ++m) pi[m] = t.add_column("pi_" + std::string(kModeNames[m]));
  const std::size_t ekf_beats = t.add_column("ekf_beats_baseline");
  const std::size_t fused_beats = t.add_column("fused_beats_baseline");
  // Multimodal metrics of the baseline's K modes; the fused output is one mode,
  // so its minADE_k is its ADE and its miss flag is the same for every k.
  PredictorColumns base_cols;
  add_top_k_columns(t, "baseline", config.top_k, base_cols);
  const std::size_t f_miss = t.add_column("fused_miss");
  // K-mode fusion (fuse --all-modes): the fused modes' own multimodal metrics.
  ev.fused_modes = has_fused_modes(fused);
  PredictorColumns fused_cols;
  if (ev.fused_modes) add_top_k_columns(t, "fused", config.top_k, fused_cols);
  std::size_t max_fused_modes = 1;

  const CandidateGenerator generator(predictor);
  const auto horizon = static_cast<std::size_t>(predictor.horizon);
  CandidateSet set;
  std::vector<Displacement> modes, fused_modes;
  std::size_t max_modes = 0;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    const EvalSample& s = samples.records[i];
    const Prediction& p = baseline.records[base_of[i]];
    const FusedRecord& f = fused.records[fused_of[i]];
    const std::string base_where = baseline.file.where(base_of[i]);
    const std::string fused_where = fused.file.where(fused_of[i]);
    at(samples.file.where(i), [&] {
      validate_history(s.history, predictor.history);
      if (s.future.size() != horizon) {
        throw InputError("field 'future' has " + std::to_string(s.future.size()) +
                         " points, the predictor config's horizon is " + std::to_string(horizon));
      }
    });
    check_prediction_length(p, horizon, base_where);
    max_modes = std::max(max_modes, p.modes.size());

    // Baseline: C_0 and the K-mode metrics.
    modes.clear();
    for (const auto& m : p.modes) modes.push_back(displacement(m, s.future));
    const std::vector<int> order = modes_by_probability(p.probs);
    check_fused_record(f, p.modes[static_cast<std::size_t>(order[0])], horizon, config, fused_where, base_where);
    score_top_k(t, base_cols, i, modes, order, config.top_k, config.miss_threshold);
    if (ev.fused_modes) {
      check_fused_modes(f, p, order[0], config.baseline_tolerance, fused_where, base_where);
      fused_modes.clear();
      for (const auto& m : f.modes) fused_modes.push_back(displacement(m, s.future));
      score_top_k(t, fused_cols, i, fused_modes, order, config.top_k, config.miss_threshold);
      max_fused_modes = std::max(max_fused_modes, f.modes.size());
    }

    // EKF candidates C_1..C_5 and pi from the history alone (method.md 4-5).
    generator.generate(s.history, set);
    std::array<Displacement, kNumFusionCandidates> d;
    d[0] = modes[static_cast<std::size_t>(order[0])];
    Trajectory cbar = Trajectory::Zero(static_cast<Eigen::Index>(horizon), 2);
    for (int m = 0; m < kNumModes; ++m) {
      d[m + 1] = displacement(set.candidates[m], s.future);
      cbar += set.mode_probs[m] * set.candidates[m];
      t.values[pi[m]][i] = set.mode_probs[m];
    }
    std::array<double, kNumFusionCandidates> ade{};
    for (int k = 0; k < kNumFusionCandidates; ++k) {
      ade[k] = d[k].ade;
      t.values[cand_ade[k]][i] = d[k].ade;
      t.values[cand_fde[k]][i] = d[k].fde;
      t.values[weight[k]][i] = f.weights[k];
    }
    for (std::size_t e = 0; e < w_extra.size(); ++e) t.values[w_extra[e]][i] = f.weights[kNumFusionCandidates + e];
    const Displacement dbar = displacement(cbar, s.future);
    t.values[cbar_ade][i] = dbar.ade;
    t.values[cbar_fde][i] = dbar.fde;

    // Oracles pick by ADE, ties to the lowest k, and report that candidate's FDE.
    const int best_ekf = 1 + argmin_lowest_index(std::span<const double>(ade).subspan(1));
    const int best_all = argmin_lowest_index(ade);
    t.values[oe_ade][i] = d[best_ekf].ade;
    t.values[oe_fde][i] = d[best_ekf].fde;
    t.values[oa_ade][i] = d[best_all].ade;
    t.values[oa_fde][i] = d[best_all].fde;
    t.values[kstar[best_all]][i] = 1.0;

    const Displacement df = displacement(f.fused, s.future);
    t.values[f_ade][i] = df.ade;
    t.values[f_fde][i] = df.fde;
    t.values[f_miss][i] = df.max_error > config.miss_threshold ? 1.0 : 0.0;
    t.values[ekf_beats][i] = d[best_ekf].ade < d[0].ade ? 1.0 : 0.0;
    t.values[fused_beats][i] = df.ade < d[0].ade ? 1.0 : 0.0;
  }
  ev.max_modes = {max_modes, max_fused_modes};
  ev.groups = summarize_columns(t, fusion_comparisons(config.top_k, ev.fused_modes), config);
  ev.warnings = fusion_warnings(samples, baseline, base_of, fused, fused_of, predictor, config.warnings);
  return ev;
}

Evaluation evaluate_predictions(const SampleSet& samples, const std::vector<PredictionSet>& sets,
                                const EvalConfig& config) {
  if (sets.empty()) throw InputError("--predictions: give at least one NAME=FILE");
  Evaluation ev;
  ev.kind = EvaluationKind::kPredictions;
  ev.top_k = config.top_k;
  ev.miss_threshold = config.miss_threshold;
  ev.inputs.push_back(samples.file);
  ev.sources = count_sources(samples);
  ScoreTable& t = ev.table;
  start_table(t, samples, config, 2);
  std::vector<Displacement> scratch;
  for (const PredictionSet& set : sets) {
    ev.predictors.push_back(set.name);
    ev.inputs.push_back(set.file);
    const auto of = align_records(samples, set.file, ids_of(set.records));
    const PredictorColumns cols = add_predictor_columns(t, set.name, config.top_k);
    std::size_t max_modes = 0;
    for (std::size_t i = 0; i < t.rows(); ++i) {
      const EvalSample& s = samples.records[i];
      const Prediction& p = set.records[of[i]];
      check_prediction_length(p, s.future.size(), set.file.where(of[i]));
      max_modes = std::max(max_modes, p.modes.size());
      score_prediction(t, cols, i, p, s.future, config.top_k, config.miss_threshold, scratch);
    }
    ev.max_modes.push_back(max_modes);
  }
  std::vector<std::pair<std::string, std::string>> pairs;
  for (std::size_t j = 1; j < sets.size(); ++j) pairs.emplace_back(sets[j].name, sets[0].name);
  ev.groups = summarize(t, pairs, config);
  ev.warnings = predictions_warnings(samples, sets, config.warnings);
  return ev;
}

ComparedColumns named_columns(const std::string& candidate, const std::string& reference) {
  return {candidate, reference, candidate + "_ade", reference + "_ade", candidate + "_fde", reference + "_fde"};
}

std::vector<GroupSummary> summarize(const ScoreTable& table,
                                    const std::vector<std::pair<std::string, std::string>>& pairs,
                                    const EvalConfig& config) {
  std::vector<ComparedColumns> compared;
  for (const auto& [cand, ref] : pairs) compared.push_back(named_columns(cand, ref));
  return summarize_columns(table, compared, config);
}

std::vector<GroupSummary> summarize_columns(const ScoreTable& table, const std::vector<ComparedColumns>& pairs,
                                            const EvalConfig& config) {
  std::vector<GroupSummary> groups(1 + kNumRegimes);
  groups[0].name = "all";
  for (int r = 0; r < kNumRegimes; ++r) groups[1 + r].name = std::string(kRegimeNames[r]);
  const std::size_t ncol = table.columns.size();
  std::vector<std::vector<std::size_t>> members(groups.size());
  for (std::size_t i = 0; i < table.rows(); ++i) {
    members[0].push_back(i);
    members[1 + static_cast<std::size_t>(table.regimes[i])].push_back(i);
  }
  std::vector<std::array<std::size_t, 4>> cols;  // ref ade, cand ade, ref fde, cand fde
  for (const auto& p : pairs) {
    cols.push_back({table.index(p.reference_ade), table.index(p.candidate_ade), table.index(p.reference_fde),
                    table.index(p.candidate_fde)});
  }
  for (std::size_t g = 0; g < groups.size(); ++g) {
    GroupSummary& gs = groups[g];
    const auto& rows = members[g];
    gs.count = rows.size();
    gs.means.assign(ncol, std::numeric_limits<double>::quiet_NaN());
    if (rows.empty()) {
      for (const auto& p : pairs) gs.comparisons.push_back({p.candidate, p.reference, std::nullopt, std::nullopt});
      continue;
    }
    for (std::size_t c = 0; c < ncol; ++c) {
      double sum = 0.0;
      for (std::size_t i : rows) sum += table.values[c][i];
      gs.means[c] = sum / static_cast<double>(rows.size());
    }
    // Gather the compared columns of this group contiguously, then bootstrap
    // ADE and FDE of every pair from the same resampled indices.
    std::vector<std::vector<double>> gathered;
    for (const auto& cs : cols) {
      for (std::size_t c : cs) {
        gathered.emplace_back();
        gathered.back().reserve(rows.size());
        for (std::size_t i : rows) gathered.back().push_back(table.values[c][i]);
      }
    }
    std::vector<ImprovementPair> ip;
    for (std::size_t p = 0; p < cols.size(); ++p) {
      ip.push_back({gathered[4 * p], gathered[4 * p + 1]});
      ip.push_back({gathered[4 * p + 2], gathered[4 * p + 3]});
    }
    const auto intervals = bootstrap_relative_improvements(ip, config.bootstrap_resamples,
                                                           config.bootstrap_seed,
                                                           config.bootstrap_confidence);
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      gs.comparisons.push_back({pairs[p].candidate, pairs[p].reference, intervals[2 * p], intervals[2 * p + 1]});
    }
  }
  return groups;
}

}  // namespace trajfuse
