#pragma once
// The CI regression gate's suite (configs/regression.yaml, docs/run.md): a
// small fixed study (the `trajfuse run` pipeline: it retrains the baseline
// and the fusion model, so a change to training is caught, not only one to
// inference) and the rules that say which of its metrics are gated and how.
#include <string>
#include <vector>

#include "eval/regression_gate.hpp"
#include "studies/study_config.hpp"

namespace trajfuse::sim {

inline constexpr const char* kRegressionSuiteFormat = "trajfuse.regression-suite/1";
inline constexpr const char* kRegressionReferenceFormat = "trajfuse.regression-reference/1";

struct RegressionSuite {
  std::string name = "trajfuse.regress";
  StudyConfig study;
  std::vector<GateRule> rules;
  std::string file;
};

// Strict: unknown keys, a bad `better`, negative tolerances are errors naming file:line.
RegressionSuite load_regression_suite(const std::string& path);

}  // namespace trajfuse::sim
