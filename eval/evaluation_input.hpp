#pragma once
// The plain per-sample data `trajfuse evaluate` scores, and the readers that
// load it from JSON Lines. Everything is validated here, at the edge; errors
// name "file:line: field". The fused records can equally come from the fusion
// model run in-process: fill a FusedSet without a path.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "predictor/features.hpp"
#include "predictor/sample.hpp"
#include "predictor/types.hpp"

namespace trajfuse {

// What evaluation needs of a sample (docs/architecture.md "Sample"); the other
// fields (neighbours, map, ...) are skipped when reading.
struct EvalSample {
  std::string id;
  std::string source;  // "sumo", "nuscenes", "csv", ...; "" when the file has none
  std::string scene;
  double dt = 0.5;
  std::vector<Point2> history;
  std::vector<Point2> future;
  std::string regime;  // "" when the file has none; then labelled from the truth
  // For collision warnings (eval/warnings_offline.hpp); every one optional in the file.
  std::string agent;
  double t = 0.0;                                 // s, time of "now"
  double heading = 0.0;                           // rad, the agent's heading now
  double length = 0.0, width = 0.0;               // m, 0 = unknown
  std::optional<std::vector<Point2>> ego_future;  // "ego_future", null = none
  std::string ego;                                // "ego": the ego's id ("" = unnamed)
  std::optional<Point2> ego_now;                  // "ego_now": [x, y]
  std::optional<double> ego_heading;              // "ego_heading": rad
  std::optional<std::array<double, 2>> ego_size;  // "ego_size": [length, width]
};

// kNumFusionCandidates (C_0 and C_1..C_5) comes from predictor/features.hpp.

// One record of `trajfuse fuse`: {"id", "weights": [6 to 16], "fused": [T][2], "baseline": [T][2]}
// (the extended variant's extra candidates after C_0..C_5: 7 the follow
// candidate, 8 the two sharp turns, 9 both, more with the baseline's other
// modes, whose records also name them in "candidates": [names];
// extra_candidate_names),
// with `fuse --all-modes` also "modes": [K][T][2] (every baseline mode fused)
// and "probs": [K] (the baseline's).
struct FusedRecord {
  std::string id;
  std::array<double, kMaxFusionCandidates> weights{};  // unused entries 0
  int weight_count = kNumFusionCandidates;
  std::vector<std::string> candidates;  // "candidates": the weights' names; empty when absent
  Trajectory fused;
  Trajectory baseline;
  std::vector<Trajectory> modes;  // empty: a top-1 record
  std::vector<double> probs;
};

// A loaded file: its records in file order, their line numbers (0 when the
// records were made in-process) and the file's SHA-256.
struct InputFile {
  std::string role;  // "samples", "baseline", "fused", "predictions:NAME"
  std::string path;  // "" for in-process records
  std::string sha256;
  std::vector<int> lines;
  // "path:line" for record i, "path" or "<in-process ROLE>" without lines.
  std::string where(std::size_t i) const;
};

struct SampleSet {
  InputFile file;
  std::vector<EvalSample> records;
};
struct PredictionSet {
  std::string name;  // "baseline" or the NAME of --predictions NAME=FILE
  InputFile file;
  std::vector<Prediction> records;
};
struct FusedSet {
  InputFile file;
  std::vector<FusedRecord> records;
};

// Fast readers (eval/evaluation_json.hpp); hash the bytes as they read them.
SampleSet read_eval_samples(const std::string& path);
PredictionSet read_prediction_set(const std::string& name, const std::string& path);
FusedSet read_fused_set(const std::string& path);

// One-line parsers, exposed for tests: the same validation as the readers.
EvalSample parse_eval_sample(std::string_view line);
Prediction parse_prediction(std::string_view line);
FusedRecord parse_fused_record(std::string_view line);

EvalSample eval_sample_from(const Sample& s);

}  // namespace trajfuse
