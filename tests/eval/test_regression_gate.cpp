// The regression gate's comparison: verdicts from hand-computed tolerances,
// glob matching, the printed table and the JUnit XML.
#include <gtest/gtest.h>

#include "eval/regression_gate.hpp"

namespace trajfuse {
namespace {

const std::vector<GateRule> kRules = {
    {"ade.*", GateRule::Better::kLower, 0.01, 0.02},          // allowed = max(0.01, 2 % of the reference)
    {"warnings.*.f1", GateRule::Better::kHigher, 0.0, 0.05},  // allowed = 5 % of the reference
};

const GateRow& row(const std::vector<GateRow>& rows, const std::string& metric) {
  for (const auto& r : rows) {
    if (r.metric == metric) return r;
  }
  throw std::out_of_range(metric);
}

TEST(RegressionGate, GlobMatchesStarsOnly) {
  EXPECT_TRUE(pattern_matches("ade.*", "ade.all.fused"));
  EXPECT_TRUE(pattern_matches("*.fused", "ade.all.fused"));
  EXPECT_TRUE(pattern_matches("warnings.*.f1", "warnings.fused.f1"));
  EXPECT_TRUE(pattern_matches("a*b*c", "aXXbYYc"));
  EXPECT_TRUE(pattern_matches("*", ""));
  EXPECT_FALSE(pattern_matches("warnings.*.f1", "warnings.fused.f10"));
  EXPECT_FALSE(pattern_matches("ade.*", "fde.all.fused"));
  EXPECT_FALSE(pattern_matches("ade.all", "ade.all.fused"));
  EXPECT_FALSE(pattern_matches("a?c", "abc"));  // '?' is an ordinary character
}

TEST(RegressionGate, VerdictsFollowTheToleranceInTheRightDirection) {
  // Reference 1.0: allowed = max(0.01, 0.02) = 0.02. Reference 0.1: allowed = max(0.01, 0.002) = 0.01.
  const std::map<std::string, double> ref = {{"ade.a", 1.0},  {"ade.b", 1.0},  {"ade.c", 1.0}, {"ade.d", 0.1},
                                             {"ade.gone", 1.0}, {"warnings.fused.f1", 0.8}, {"ungated", 5.0}};
  const std::map<std::string, double> now = {{"ade.a", 1.019},  // worse by 0.019 <= 0.02: ok
                                             {"ade.b", 1.021},  // worse by 0.021 > 0.02: regressed
                                             {"ade.c", 0.97},   // better by 0.03 > 0.02: improved
                                             {"ade.d", 0.1105}, // worse by 0.0105 > 0.01: regressed
                                             {"ade.new", 2.0},
                                             {"warnings.fused.f1", 0.75},  // worse by 0.05 > 0.04: regressed
                                             {"ungated", 50.0}};
  const auto rows = compare_metrics(ref, now, kRules);
  EXPECT_EQ(rows.size(), 7u);  // "ungated" matches no rule
  EXPECT_EQ(row(rows, "ade.a").verdict, Verdict::kOk);
  EXPECT_NEAR(row(rows, "ade.a").allowed, 0.02, 1e-15);
  EXPECT_EQ(row(rows, "ade.b").verdict, Verdict::kRegressed);
  EXPECT_EQ(row(rows, "ade.c").verdict, Verdict::kImproved);
  EXPECT_EQ(row(rows, "ade.d").verdict, Verdict::kRegressed);
  EXPECT_NEAR(row(rows, "ade.d").allowed, 0.01, 1e-15);
  EXPECT_EQ(row(rows, "ade.gone").verdict, Verdict::kMissing);
  EXPECT_EQ(row(rows, "ade.new").verdict, Verdict::kNew);
  EXPECT_EQ(row(rows, "warnings.fused.f1").verdict, Verdict::kRegressed);
  EXPECT_FALSE(gate_passed(rows));
}

TEST(RegressionGate, HigherIsBetterPassesAnIncrease) {
  const auto rows = compare_metrics({{"warnings.cv.f1", 0.5}}, {{"warnings.cv.f1", 0.9}}, kRules);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].verdict, Verdict::kImproved);
  EXPECT_TRUE(gate_passed(rows));
}

TEST(RegressionGate, IdenticalMetricsPass) {
  const std::map<std::string, double> m = {{"ade.all.fused", 0.8}, {"warnings.fused.f1", 0.6}};
  const auto rows = compare_metrics(m, m, kRules);
  ASSERT_EQ(rows.size(), 2u);
  for (const auto& r : rows) EXPECT_EQ(r.verdict, Verdict::kOk);
  EXPECT_TRUE(gate_passed(rows));
}

TEST(RegressionGate, TableAndJunitNameEveryMetricAndEveryFailure) {
  const auto rows = compare_metrics({{"ade.a", 1.0}, {"ade.b", 1.0}}, {{"ade.a", 1.0}, {"ade.b", 2.0}}, kRules);
  const std::string table = gate_table(rows);
  EXPECT_NE(table.find("metric"), std::string::npos);
  EXPECT_NE(table.find("ade.b"), std::string::npos);
  EXPECT_NE(table.find("+100.00 %"), std::string::npos);
  EXPECT_NE(table.find("REGRESSED"), std::string::npos);
  const std::string xml = gate_junit_xml(rows, "suite<&>", 1.5);
  EXPECT_NE(xml.find("tests=\"2\" failures=\"1\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("name=\"suite&lt;&amp;&gt;\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<testcase classname=\"suite&lt;&amp;&gt;\" name=\"ade.a\"/>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<failure message=\"reference 1, now 2"), std::string::npos) << xml;
}

}  // namespace
}  // namespace trajfuse
