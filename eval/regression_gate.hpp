#pragma once
// The comparison at the heart of `trajfuse regress` (docs/run.md): flat
// metrics measured now against a committed reference, each within its
// tolerance, in the direction that counts as better. Pure logic, no files.
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace trajfuse {

// A gate rule for every metric whose key matches `pattern` ('*' matches any
// run of characters, nothing else is special). A metric is worse when it
// moves against `better` by more than max(absolute, relative * |reference|).
struct GateRule {
  std::string pattern;
  enum class Better { kLower, kHigher } better = Better::kLower;
  double absolute = 0.0;
  double relative = 0.0;
};

enum class Verdict { kOk, kImproved, kRegressed, kMissing, kNew };
std::string to_string(Verdict v);

struct GateRow {
  std::string metric;
  std::optional<double> reference, now;
  double allowed = 0.0;  // the tolerance that applied
  Verdict verdict = Verdict::kOk;
  const GateRule* rule = nullptr;  // null: no rule matched (not gated)
};

bool pattern_matches(const std::string& pattern, const std::string& key);

// One row per metric in either map that some rule matches (first matching
// rule wins), sorted by metric. Missing now = regressed (kMissing); absent
// from the reference = kNew (not a failure: update the reference to gate it).
std::vector<GateRow> compare_metrics(const std::map<std::string, double>& reference,
                                     const std::map<std::string, double>& now, const std::vector<GateRule>& rules);

bool gate_passed(const std::vector<GateRow>& rows);

// The table printed by `regress`: metric, reference, now, change, verdict.
std::string gate_table(const std::vector<GateRow>& rows);

// JUnit XML: one testcase a gated metric, a <failure> for regressed or missing ones.
std::string gate_junit_xml(const std::vector<GateRow>& rows, const std::string& suite_name, double seconds);

}  // namespace trajfuse
