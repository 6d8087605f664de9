#pragma once
// The transfer table of a run (paper Table 2): per `transfer:` entry the
// relative ADE and FDE reduction of the fused output against the frozen
// predictor, mean +- sample standard deviation over the fusion training
// seeds, read back from the section's evaluations (transfer/*.eval-seed-*/
// metrics.json). top_k 1 compares Table 1's ADE / FDE; top_k = k > 1 the
// fused modes' minADE_k / minFDE_k against the predictor's own.
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "studies/study_config.hpp"

namespace trajfuse::sim {

inline constexpr const char* kTransferFormat = "trajfuse.transfer/1";

struct TransferRow {
  std::string name, predictor, metric;  // metric: "ADE / FDE" or "minADE_5 / minFDE_5"
  std::vector<double> ade_reduction, fde_reduction;  // one per seed (NaN: that evaluation is missing)
  double baseline_ade = NAN, baseline_fde = NAN;     // the predictor alone (the same for every seed)
  std::vector<double> fused_ade, fused_fde;
};

// Mean and sample standard deviation (n - 1; 0 for one value) of the finite
// values; NaN when there are none.
struct MeanStd {
  double mean = NAN, std = NAN;
  int n = 0;
};
MeanStd mean_std(const std::vector<double>& values);

std::vector<TransferRow> read_transfer_rows(const StudyConfig& c, const std::string& out_dir);

// transfer.<name>.<ade|fde>_reduction.<mean|std>, transfer.<name>.<baseline|fused>_<ade|fde>
// (fractions and metres; the fused ones are seed means).
std::map<std::string, double> transfer_metrics(const std::vector<TransferRow>& rows);

// transfer/transfer.json: the config's entries with every seed's numbers.
nlohmann::ordered_json transfer_json(const StudyConfig& c, const std::vector<TransferRow>& rows);

}  // namespace trajfuse::sim
