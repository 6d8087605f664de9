#pragma once
// The report of `trajfuse run` (report.md and report.html, the same content)
// and its flat metrics (study_metrics.json, what `trajfuse regress` compares):
// read back from the files the steps wrote, so the report states only what
// the run measured.
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "studies/study_config.hpp"
#include "studies/sweep_grid.hpp"

namespace trajfuse::sim {

inline constexpr const char* kStudyMetricsFormat = "trajfuse.study-metrics/1";

struct StudyReport {
  nlohmann::ordered_json samples;  // per split: total and per regime
  std::map<std::string, double> metrics;  // flat: "ade.all.fused", "closed_loop.collisions.cv", ...
};

// Flat metrics from a run folder's outputs (evaluation/, closed_loop/). Keys:
//   ade|fde.<group>.<cv|baseline|fused>  group = all or a regime (present ones)
//   improvement.ade.all                   1 - fused/baseline, all samples
//   warnings.<variant>.<f1|precision|recall|false_warnings_per_hour|event_recall>   open loop
//   closed_loop.<scenario>.<variant>.<collisions|..._per_100km|hard_brakes|progress_m|min_ttc|max_drac|warning_f1>
std::map<std::string, double> read_study_metrics(const std::string& out_dir);

// Writes report.md, report.html and study_metrics.json into out_dir.
StudyReport write_study_report(const StudyConfig& config, const std::string& out_dir, const SweepConfig& sims,
                               const std::vector<std::string>& commands);

}  // namespace trajfuse::sim
