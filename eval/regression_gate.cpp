#include "eval/regression_gate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "eval/svg.hpp"

namespace trajfuse {

std::string to_string(Verdict v) {
  switch (v) {
    case Verdict::kOk: return "ok";
    case Verdict::kImproved: return "improved";
    case Verdict::kRegressed: return "REGRESSED";
    case Verdict::kMissing: return "MISSING";
    case Verdict::kNew: return "new";
  }
  return "?";
}

bool pattern_matches(const std::string& pattern, const std::string& key) {
  // Iterative glob with '*' only: remember the last star and retry from it.
  std::size_t p = 0, k = 0, star = std::string::npos, mark = 0;
  while (k < key.size()) {
    if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      mark = k;
    } else if (p < pattern.size() && pattern[p] == key[k]) {
      ++p;
      ++k;
    } else if (star != std::string::npos) {
      p = star + 1;
      k = ++mark;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

std::vector<GateRow> compare_metrics(const std::map<std::string, double>& reference,
                                     const std::map<std::string, double>& now, const std::vector<GateRule>& rules) {
  std::set<std::string> keys;
  for (const auto& [k, v] : reference) keys.insert(k);
  for (const auto& [k, v] : now) keys.insert(k);
  std::vector<GateRow> rows;
  for (const auto& key : keys) {
    const GateRule* rule = nullptr;
    for (const auto& r : rules) {
      if (pattern_matches(r.pattern, key)) {
        rule = &r;
        break;
      }
    }
    if (rule == nullptr) continue;
    GateRow row;
    row.metric = key;
    row.rule = rule;
    if (auto it = reference.find(key); it != reference.end()) row.reference = it->second;
    if (auto it = now.find(key); it != now.end()) row.now = it->second;
    if (!row.reference) {
      row.verdict = Verdict::kNew;
    } else if (!row.now) {
      row.verdict = Verdict::kMissing;
    } else {
      row.allowed = std::max(rule->absolute, rule->relative * std::abs(*row.reference));
      // Positive when the metric moved in the worse direction.
      const double worse = rule->better == GateRule::Better::kLower ? *row.now - *row.reference
                                                                     : *row.reference - *row.now;
      if (worse > row.allowed) {
        row.verdict = Verdict::kRegressed;
      } else if (-worse > row.allowed) {
        row.verdict = Verdict::kImproved;
      } else {
        row.verdict = Verdict::kOk;
      }
    }
    rows.push_back(row);
  }
  return rows;
}

bool gate_passed(const std::vector<GateRow>& rows) {
  return std::none_of(rows.begin(), rows.end(), [](const GateRow& r) {
    return r.verdict == Verdict::kRegressed || r.verdict == Verdict::kMissing;
  });
}

namespace {

std::string num(const std::optional<double>& v) {
  if (!v) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", *v);
  return buf;
}

std::string change(const GateRow& r) {
  if (!r.reference || !r.now) return "-";
  char buf[48];
  const double d = *r.now - *r.reference;
  if (*r.reference != 0.0) {
    std::snprintf(buf, sizeof buf, "%+.4g (%+.2f %%)", d, 100.0 * d / std::abs(*r.reference));
  } else {
    std::snprintf(buf, sizeof buf, "%+.4g", d);
  }
  return buf;
}

}  // namespace

std::string gate_table(const std::vector<GateRow>& rows) {
  std::size_t w = 6;
  for (const auto& r : rows) w = std::max(w, r.metric.size());
  std::string s;
  char line[512];
  std::snprintf(line, sizeof line, "%-*s  %12s  %12s  %22s  %s\n", static_cast<int>(w), "metric", "reference", "now",
                "change", "verdict");
  s += line;
  for (const auto& r : rows) {
    std::snprintf(line, sizeof line, "%-*s  %12s  %12s  %22s  %s\n", static_cast<int>(w), r.metric.c_str(),
                  num(r.reference).c_str(), num(r.now).c_str(), change(r).c_str(), to_string(r.verdict).c_str());
    s += line;
  }
  return s;
}

std::string gate_junit_xml(const std::vector<GateRow>& rows, const std::string& suite_name, double seconds) {
  std::size_t failures = 0;
  for (const auto& r : rows) failures += (r.verdict == Verdict::kRegressed || r.verdict == Verdict::kMissing) ? 1 : 0;
  char head[256];
  std::snprintf(head, sizeof head, "<testsuite name=\"%s\" tests=\"%zu\" failures=\"%zu\" time=\"%.3f\">\n",
                xml_escape(suite_name).c_str(), rows.size(), failures, seconds);
  std::string s = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  s += head;
  for (const auto& r : rows) {
    s += "  <testcase classname=\"" + xml_escape(suite_name) + "\" name=\"" + xml_escape(r.metric) + "\"";
    if (r.verdict == Verdict::kRegressed || r.verdict == Verdict::kMissing) {
      const std::string msg = r.verdict == Verdict::kMissing
                                  ? "not measured (reference " + num(r.reference) + ")"
                                  : "reference " + num(r.reference) + ", now " + num(r.now) + ", change " +
                                        change(r) + ", allowed " + num(r.allowed);
      s += ">\n    <failure message=\"" + xml_escape(msg) + "\"/>\n  </testcase>\n";
    } else {
      s += "/>\n";
    }
  }
  return s + "</testsuite>\n";
}

}  // namespace trajfuse
