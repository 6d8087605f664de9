#pragma once
// The evaluation core of `trajfuse evaluate` (method.md section 9): scores
// every sample into one row of a table of per-sample numbers, then averages
// the columns over all samples and over each regime. Every aggregate in
// metrics.json is a column mean of per_sample.csv (shares are means of 0/1
// columns), so the two can be checked against each other.
//
// Two entry points, both on plain loaded data:
//  - evaluate_fusion: samples + baseline K-mode predictions + fused records
//    (from `trajfuse fuse`, or from the fusion model run in-process);
//  - evaluate_predictions: any number of prediction files side by side.
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "eval/bootstrap.hpp"
#include "eval/eval_config.hpp"
#include "eval/evaluation_input.hpp"
#include "formats/regime.hpp"
#include "eval/warnings_offline.hpp"
#include "predictor/predictor_config.hpp"

namespace trajfuse {

// C_0..C_5 in method.md order: baseline, then the EKF modes.
inline constexpr std::array<std::string_view, kNumFusionCandidates> kCandidateNames = {
    "baseline", "cv", "accel", "decel", "left", "right"};

// Column-major table: values[c][i] is column c of sample i.
struct ScoreTable {
  std::vector<std::string> ids;
  std::vector<Regime> regimes;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> values;

  std::size_t rows() const { return ids.size(); }
  std::size_t add_column(std::string name);
  // Throws std::out_of_range naming the column when absent.
  std::size_t index(std::string_view name) const;
  const std::vector<double>& column(std::string_view name) const { return values[index(name)]; }
};

// Relative improvement 1 - mean(candidate) / mean(reference), with its bootstrap interval.
struct Comparison {
  std::string candidate;  // "fused" or a predictions NAME
  std::string reference;  // "baseline" or the first predictions NAME
  std::optional<Interval> ade;
  std::optional<Interval> fde;
};

struct GroupSummary {
  std::string name;        // "all" or a regime name
  std::size_t count = 0;   // samples in the group
  std::vector<double> means;  // one a column; NaN when count == 0
  std::vector<Comparison> comparisons;
  double mean(const ScoreTable& t, std::string_view column) const { return means[t.index(column)]; }
};

// Samples and distinct scenes of one data source ("sumo", "nuscenes", ...;
// "unknown" for samples without a source), so a report says what it measured.
struct DataSource {
  std::string name;
  std::size_t samples = 0;
  std::size_t scenes = 0;
};
std::vector<DataSource> count_sources(const SampleSet& samples);

enum class EvaluationKind { kFusion, kPredictions };

struct Evaluation {
  EvaluationKind kind = EvaluationKind::kFusion;
  // Fusion: {"baseline", "fused"}; predictions: the NAMEs in command-line order.
  std::vector<std::string> predictors;
  std::vector<int> top_k;
  double miss_threshold = 2.0;         // m, from EvalConfig
  std::vector<std::size_t> max_modes;  // largest K seen, per predictor
  // Fusion: the fused file carries every baseline mode fused (fuse
  // --all-modes): columns fused_minade_k/_minfde_k/_miss_k, and after Table
  // 1's comparison one "fused_top<k>" vs "baseline_top<k>" per k.
  bool fused_modes = false;
  ScoreTable table;
  std::vector<GroupSummary> groups;  // "all", then the six regimes in kRegimeNames order
  std::vector<InputFile> inputs;
  std::vector<DataSource> sources;  // where the samples came from, by name
  // Collision warnings per variant, for samples with an ego future (none: !warnings.any()).
  WarningEvaluation warnings;
};

// For every sample, the index of its record in `ids`; throws InputError on a
// missing, duplicated or unknown id, naming file and line.
std::vector<std::size_t> align_records(const SampleSet& samples, const InputFile& file,
                                       const std::vector<std::string>& ids);

// The regime of a sample: its own label, or label_regime when it has none.
Regime sample_regime(const EvalSample& s, const RegimeConfig& config);

Evaluation evaluate_fusion(const SampleSet& samples, const PredictionSet& baseline,
                           const FusedSet& fused, const PredictorConfig& predictor,
                           const EvalConfig& config);

Evaluation evaluate_predictions(const SampleSet& samples, const std::vector<PredictionSet>& sets,
                                const EvalConfig& config);

// Means of every column over all samples and each regime, and the bootstrap
// comparisons `pairs` (candidate, reference) on the "<name>_ade/_fde" columns.
std::vector<GroupSummary> summarize(const ScoreTable& table,
                                    const std::vector<std::pair<std::string, std::string>>& pairs,
                                    const EvalConfig& config);

// A comparison on any two pairs of columns (ADE-like, FDE-like).
struct ComparedColumns {
  std::string candidate, reference;  // the Comparison's names
  std::string candidate_ade, reference_ade, candidate_fde, reference_fde;
};
ComparedColumns named_columns(const std::string& candidate, const std::string& reference);
// summarize() on explicit columns; every comparison uses the same bootstrap
// resamples, so adding one does not move the others.
std::vector<GroupSummary> summarize_columns(const ScoreTable& table, const std::vector<ComparedColumns>& pairs,
                                            const EvalConfig& config);

}  // namespace trajfuse
