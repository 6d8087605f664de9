// `simulate --samples-format compact` on a real libsumo run: the compact file
// exports back to exactly the JSONL that `--samples-format jsonl` writes for
// the same scenario and seed, every reading command sees the same samples in
// both forms, the same seed writes the same compact bytes, and a cut-short
// file is exit 2 naming it. Router statistics stay out of stdout.
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/support/sim_test_support.hpp"

namespace trajfuse::sim {
namespace {

using namespace test;

// urban_grid: turns and junctions, so the map has successor lanes cut from
// their starts as well as the vehicle's own lane cut where it stands.
std::string args(const TempDir& out, const std::string& format) {
  return "--scenario " + scenario_file("urban_grid") + " --seed 2 --warmup 30 --duration 20 --samples-format " +
         format + " --out " + out.path().string();
}

class SimulateCompact : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    jsonl_ = new TempDir;
    compact_ = new TempDir;
    const auto a = simulate(args(*jsonl_, "jsonl"));
    ASSERT_EQ(a.exit_code, 0) << a.err;
    const auto b = simulate(args(*compact_, "compact"));
    ASSERT_EQ(b.exit_code, 0) << b.err;
    EXPECT_EQ(b.out, "") << "stdout of simulate --quiet";
  }
  static void TearDownTestSuite() {
    delete jsonl_;
    delete compact_;
  }
  static TempDir* jsonl_;
  static TempDir* compact_;
};
TempDir* SimulateCompact::jsonl_ = nullptr;
TempDir* SimulateCompact::compact_ = nullptr;

TEST_F(SimulateCompact, ExportGivesBackTheJsonlByteForByte) {
  const std::string jsonl = read_file(jsonl_->file("samples.jsonl"));
  ASSERT_GT(jsonl.size(), 100000U);
  EXPECT_FALSE(std::filesystem::exists(compact_->file("samples.jsonl")));
  TempDir out;
  const auto r = run_cli("export samples --in " + compact_->file("samples.jsonl.zst") + " --out " + out.file("x.jsonl"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(read_file(out.file("x.jsonl")) == jsonl) << "export differs from simulate's JSONL";
  // Exporting JSONL is the identity too.
  const auto again = run_cli("export samples --in " + jsonl_->file("samples.jsonl") + " --out " + out.file("y.jsonl"));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_TRUE(read_file(out.file("y.jsonl")) == jsonl);
}

TEST_F(SimulateCompact, ManifestNamesTheFileAndBothFormatVersions) {
  const auto m = manifest(*compact_);
  EXPECT_EQ(m["files"]["samples"]["path"], "samples.jsonl.zst");
  EXPECT_EQ(m["files"]["samples"]["format"], "trajfuse.samples-compact/1");
  EXPECT_EQ(m["files"]["samples"]["content"], "trajfuse.samples/1");
  EXPECT_EQ(m["files"]["samples"]["count"], manifest(*jsonl_)["files"]["samples"]["count"]);
  const auto timing = read_json_file(compact_->file("timing.json"));
  for (const char* stage : {"sumo_step", "record", "tracks_csv", "windows", "samples_write"}) {
    EXPECT_GE(timing["wall_seconds"]["stages"][stage].get<double>(), 0.0) << stage;
  }
}

TEST_F(SimulateCompact, SameSeedWritesTheSameCompactBytes) {
  TempDir again;
  const auto r = simulate(args(again, "compact"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(read_file(again.file("samples.jsonl.zst")) == read_file(compact_->file("samples.jsonl.zst")));
}

TEST_F(SimulateCompact, PredictAndEvaluateSeeTheSameSamplesInBothForms) {
  TempDir out;
  for (const char* form : {"jsonl", "compact"}) {
    const std::string in = std::string(form) == "jsonl" ? jsonl_->file("samples.jsonl")
                                                        : compact_->file("samples.jsonl.zst");
    const auto p = run_cli("predict --predictor cv --samples " + in + " --out " + out.file(std::string(form) + ".pred"));
    ASSERT_EQ(p.exit_code, 0) << p.err;
    const auto e = run_cli("evaluate --samples " + in + " --predictions cv=" + out.file(std::string(form) + ".pred") +
                           " --out " + out.file(std::string(form) + "-eval"));
    ASSERT_EQ(e.exit_code, 0) << e.err;
  }
  EXPECT_TRUE(read_file(out.file("jsonl.pred")) == read_file(out.file("compact.pred")));
  EXPECT_TRUE(read_file(out.file("jsonl-eval/per_sample.csv")) == read_file(out.file("compact-eval/per_sample.csv")));
}

TEST_F(SimulateCompact, ACutShortFileIsExitTwoNamingIt) {
  TempDir dir;
  const std::string bytes = read_file(compact_->file("samples.jsonl.zst"));
  write_file(dir.file("cut.jsonl.zst"), bytes.substr(0, bytes.size() / 2));
  for (const std::string& cmd : {"export samples --in " + dir.file("cut.jsonl.zst") + " --out " + dir.file("x.jsonl"),
                                "predict --predictor cv --samples " + dir.file("cut.jsonl.zst") + " --out " +
                                    dir.file("p.jsonl")}) {
    const auto r = run_cli(cmd);
    EXPECT_EQ(r.exit_code, 2) << cmd << "\n" << r.err;
    EXPECT_NE(r.err.find(dir.file("cut.jsonl.zst")), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.jsonl")));
}

}  // namespace
}  // namespace trajfuse::sim
