// `trajfuse regress` for real on a tiny suite: --update-reference writes the
// gated metrics; the same build then passes against a reference nudged
// within tolerance (exit 0) and fails (exit 1, JUnit failure naming the
// metric) against one whose fused ADE was made better than reality.
#include <gtest/gtest.h>

#include <filesystem>

#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "studies/regression_suite.hpp"
#include "tests/studies/run_test_support.hpp"

namespace trajfuse::sim {
namespace {

namespace fs = std::filesystem;
using namespace trajfuse::sim::test;

std::string suite_yaml() {
  return "format: trajfuse.regression-suite/1\nname: tiny\nstudy:\n" + tiny_study_yaml("highway", 2) +
         "gate:\n"
         "  - {metric: \"ade.*\", better: lower, relative: 0.02, absolute: 0.001}\n"
         "  - {metric: \"fde.*\", better: lower, relative: 0.02, absolute: 0.001}\n";
}

void write_reference(const std::string& path, const nlohmann::json& ref) { write_file(path, ref.dump(2)); }

TEST(RegressCli, UpdateThenPassWithinToleranceThenFailAgainstABetterReference) {
  TempDir dir;
  const std::string suite = dir.file("suite.yaml"), ref = dir.file("ref.json"), out = dir.file("out");
  write_file(suite, suite_yaml());
  const std::string args = "regress --suite " + suite + " --reference " + ref + " --out " + out + " --quiet";

  // No reference yet: exit 2 before any work.
  const auto none = run_with_cache(args);
  EXPECT_EQ(none.exit_code, 2) << none.err;
  EXPECT_NE(none.err.find("--update-reference"), std::string::npos) << none.err;

  const auto update = run_with_cache(args + " --update-reference");
  ASSERT_EQ(update.exit_code, 0) << update.err;
  nlohmann::json reference = read_json_file(ref);
  EXPECT_EQ(reference["format"], "trajfuse.regression-reference/1");
  const auto& m = reference["metrics"];
  ASSERT_TRUE(m.contains("ade.all.fused")) << m.dump();
  ASSERT_TRUE(m.contains("fde.all.baseline")) << m.dump();
  for (const auto& [k, v] : m.items()) {
    EXPECT_TRUE(k.rfind("ade.", 0) == 0 || k.rfind("fde.", 0) == 0) << k << " is not gated by the suite";
  }

  // Every metric 1 % worse than measured: inside the 2 % tolerance, so the same build passes.
  nlohmann::json nudged = reference;
  for (auto& [k, v] : nudged["metrics"].items()) v = v.get<double>() / 1.01;
  write_reference(ref, nudged);
  const auto pass = run_with_cache(args);
  EXPECT_EQ(pass.exit_code, 0) << pass.out << pass.err;
  EXPECT_NE(pass.out.find("passed"), std::string::npos) << pass.out;
  EXPECT_EQ(pass.out.find("REGRESSED"), std::string::npos) << pass.out;

  // The reference claims a fused ADE 10 % better than this build reaches: a regression.
  nlohmann::json better = reference;
  better["metrics"]["ade.all.fused"] = reference["metrics"]["ade.all.fused"].get<double>() * 0.9;
  write_reference(ref, better);
  const auto fail = run_with_cache(args);
  EXPECT_EQ(fail.exit_code, 1) << fail.out << fail.err;
  EXPECT_NE(fail.out.find("ade.all.fused"), std::string::npos);
  EXPECT_NE(fail.out.find("REGRESSED"), std::string::npos) << fail.out;
  const std::string junit = read_file(out + "/regression.xml");
  EXPECT_NE(junit.find("failures=\"1\""), std::string::npos) << junit;
  EXPECT_NE(junit.find("name=\"ade.all.fused\">"), std::string::npos) << junit;
}

TEST(RegressCli, BadSuiteIsExitTwoNamingTheKey) {
  TempDir dir;
  write_file(dir.file("s.yaml"), "format: trajfuse.regression-suite/1\nstudy: {}\ngate:\n  - {metric: x, better: sideways}\n");
  const auto r = run_cli("regress --suite " + dir.file("s.yaml") + " --reference " + dir.file("r.json") + " --out " +
                         dir.file("o"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("sideways"), std::string::npos) << r.err;
}

TEST(RegressCli, RefusesToEmptyAFolderThatIsNotItsOwn) {
  TempDir dir;
  write_file(dir.file("s.yaml"), suite_yaml());
  write_file(dir.file("r.json"), R"({"format":"trajfuse.regression-reference/1","metrics":{}})");
  fs::create_directories(dir.file("o"));
  write_file(dir.file("o/precious.txt"), "keep me");
  const auto r = run_cli("regress --suite " + dir.file("s.yaml") + " --reference " + dir.file("r.json") + " --out " +
                         dir.file("o"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(fs::exists(dir.file("o/precious.txt")));
}

// The suite's reader on hostile gates: each error names the file, the line
// (counted from suite_yaml(): format, name, study: lines 1-3, the study
// lines 4-12, gate: 13, the rules 14-15) and the rule's key path.
TEST(RegressSuite, HostileGateRulesNameFileLineAndKey) {
  TempDir dir;
  const std::string suite = dir.file("suite.yaml");
  auto error = [&](const std::string& yaml) {
    write_file(suite, yaml);
    try {
      load_regression_suite(suite);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string head = "format: trajfuse.regression-suite/1\nname: tiny\nstudy:\n" + tiny_study_yaml("highway", 2);
  EXPECT_EQ(error(suite_yaml()), "");
  EXPECT_EQ(error(head + "gate:\n  - {metric: \"ade.*\"}\n  - {metric: \"fde.*\", better: lowr}\n"),
            suite + ":15: key 'gate[1].better' is 'lowr', expected lower or higher");
  EXPECT_EQ(error(head + "gate:\n  - {metric: \"ade.*\"}\n  - {metric: \"fde.*\", relativ: 0.1}\n"),
            suite + ":15: unknown key 'gate[1].relativ'");
  EXPECT_EQ(error(head + "gate:\n  - {metric: \"ade.*\"}\n  - {better: lower}\n"),
            suite + ":15: key 'gate[1].metric' must name a metric or a pattern with '*'");
  EXPECT_EQ(error(head + "gate: []\n"), suite + ":13: key 'gate' must be a list of rules");
  EXPECT_EQ(error(head + "  duraton: 3\ngate:\n  - {metric: x}\n"), suite + ":13: unknown key 'study.duraton'");
}

}  // namespace
}  // namespace trajfuse::sim
