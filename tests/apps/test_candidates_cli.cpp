// `trajfuse candidates` run as a real subprocess on small files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "tests/support/test_support.hpp"

namespace trajfuse {
namespace {

using test::run_cli;
using test::TempDir;

const char* kStraight =
    R"({"id": "straight", "history": [[0,0],[5,0],[10,0],[15,0],[20,0],[25,0],[30,0],[35,0]]})";

std::vector<nlohmann::json> read_jsonl(const std::string& path) {
  std::vector<nlohmann::json> out;
  std::istringstream in(test::read_file(path));
  for (std::string line; std::getline(in, line);) out.push_back(nlohmann::json::parse(line));
  return out;
}

// One 2x2 block of the EKF covariance recursion, written out by hand: for a
// straight history along +x at constant speed, F couples (px, v) with
// F[0][3] = dt and (py, theta) with F[1][2] = v dt, and nothing else, so P
// stays block diagonal and each block follows a scalar Riccati recursion.
struct Block {
  double a, b, c;  // [[a, b], [b, c]]
};
Block riccati(double f, Block p, double q1, double q2, double r1, double r2, int steps) {
  for (int i = 0; i < steps; ++i) {
    // P- = F P F^T + Q with F = [[1, f], [0, 1]]
    const Block m{p.a + 2 * f * p.b + f * f * p.c + q1, p.b + f * p.c, p.c + q2};
    // S = P- + R, K = P- S^-1, P = (I - K) P- = P- - P- S^-1 P-
    const double s11 = m.a + r1, s12 = m.b, s22 = m.c + r2;
    const double det = s11 * s22 - s12 * s12;
    const double i11 = s22 / det, i12 = -s12 / det, i22 = s11 / det;
    const double k11 = m.a * i11 + m.b * i12, k12 = m.a * i12 + m.b * i22;
    const double k21 = m.b * i11 + m.c * i12, k22 = m.b * i12 + m.c * i22;
    p = {m.a - (k11 * m.a + k12 * m.b), m.b - (k11 * m.b + k12 * m.c), m.c - (k21 * m.b + k22 * m.c)};
  }
  return p;
}

TEST(CandidatesCli, StraightHistoryMatchesHandComputedValues) {
  TempDir dir;
  test::write_file(dir.file("in.jsonl"), std::string(kStraight) + "\n");
  const auto r = run_cli("candidates --in " + dir.file("in.jsonl") + " --out " + dir.file("out.jsonl"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto recs = read_jsonl(dir.file("out.jsonl"));
  ASSERT_EQ(recs.size(), 1u);
  const auto& j = recs[0];
  EXPECT_EQ(j["id"], "straight");
  EXPECT_EQ(j["modes"], nlohmann::json({"cv", "accel", "decel", "left", "right"}));
  const std::vector<double> state = j["state"];
  EXPECT_NEAR(state[0], 35.0, 1e-12);
  EXPECT_NEAR(state[1], 0.0, 1e-12);
  EXPECT_NEAR(state[2], 0.0, 1e-12);
  EXPECT_NEAR(state[3], 10.0, 1e-12);

  const std::vector<double> cov = j["covariance"];
  ASSERT_EQ(cov.size(), 16u);
  const Block lon = riccati(0.5, {10.0, 0.0, 5.0}, 0.25, 1.0, 1.0, 2.25, 7);
  const Block lat = riccati(5.0, {10.0, 0.0, M_PI}, 0.25, 0.0225, 1.0, 0.0625, 7);
  EXPECT_NEAR(cov[0 * 4 + 0], lon.a, 1e-12);
  EXPECT_NEAR(cov[0 * 4 + 3], lon.b, 1e-12);
  EXPECT_NEAR(cov[3 * 4 + 0], lon.b, 1e-12);
  EXPECT_NEAR(cov[3 * 4 + 3], lon.c, 1e-12);
  EXPECT_NEAR(cov[1 * 4 + 1], lat.a, 1e-12);
  EXPECT_NEAR(cov[1 * 4 + 2], lat.b, 1e-12);
  EXPECT_NEAR(cov[2 * 4 + 2], lat.c, 1e-12);
  for (int i : {1, 2, 4, 7, 8, 11, 13, 14}) EXPECT_EQ(cov[i], 0.0) << i;

  const auto& cands = j["candidates"];
  ASSERT_EQ(cands.size(), 5u);
  double lx = 35.0, ly = 0.0;
  for (int n = 1; n <= 6; ++n) {
    const double t = 0.5 * n;
    EXPECT_NEAR(cands[0][n - 1][0].get<double>(), 35.0 + 10.0 * t, 1e-9);
    EXPECT_NEAR(cands[1][n - 1][0].get<double>(), 35.0 + 10.0 * t + 0.75 * t * t, 1e-9);
    EXPECT_NEAR(cands[2][n - 1][0].get<double>(), 35.0 + 10.0 * t - t * t, 1e-9);
    const double theta_mid = 0.09 * (n - 1) + 0.045;
    lx += 5.0 * std::cos(theta_mid);
    ly += 5.0 * std::sin(theta_mid);
    EXPECT_NEAR(cands[3][n - 1][0].get<double>(), lx, 1e-9);
    EXPECT_NEAR(cands[3][n - 1][1].get<double>(), ly, 1e-9);
    EXPECT_NEAR(cands[4][n - 1][1].get<double>(), -ly, 1e-9);
  }

  // a_rep = omega_rep = 0: scores 1.2, -0.5/0.9 (twice), -0.625 (twice).
  const double e[] = {std::exp(1.2), std::exp(-0.5 / 0.9), std::exp(-0.5 / 0.9), std::exp(-0.625),
                      std::exp(-0.625)};
  const double total = e[0] + e[1] + e[2] + e[3] + e[4];
  const std::vector<double> probs = j["mode_probs"];
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(probs[k], e[k] / total, 1e-12);
  const std::vector<double> s = j["motion_summary"];
  EXPECT_NEAR(s[0], 10.0, 1e-12);
  EXPECT_NEAR(s[1], 0.0, 1e-12);
  EXPECT_NEAR(s[2], 0.0, 1e-12);
  EXPECT_NEAR(s[3], std::sqrt(lon.a + lat.a), 1e-12);
  EXPECT_NEAR(s[4], std::sqrt(lon.c), 1e-12);
}

TEST(CandidatesCli, PrintsSeventeenSignificantDigitsAndIsDeterministic) {
  TempDir dir;
  test::write_file(dir.file("in.jsonl"), std::string(kStraight) + "\n");
  ASSERT_EQ(run_cli("candidates --in " + dir.file("in.jsonl") + " --out " + dir.file("a.jsonl")).exit_code, 0);
  ASSERT_EQ(run_cli("candidates --in " + dir.file("in.jsonl") + " --out " + dir.file("b.jsonl")).exit_code, 0);
  const std::string a = test::read_file(dir.file("a.jsonl"));
  EXPECT_EQ(a, test::read_file(dir.file("b.jsonl")));
  // The first covariance entry is irrational: it must print all 17 digits.
  const auto pos = a.find("\"covariance\":[") + 14;
  const std::string first = a.substr(pos, a.find(',', pos) - pos);
  int digits = 0;
  bool leading = true;  // leading zeros are not significant
  for (char ch : first) {
    if (ch < '0' || ch > '9') continue;
    if (leading && ch == '0') continue;
    leading = false;
    ++digits;
  }
  EXPECT_EQ(digits, 17) << first;
  const double parsed = nlohmann::json::parse(a.substr(0, a.find('\n')))["covariance"][0];
  EXPECT_EQ(std::stod(first), parsed);
}

TEST(CandidatesCli, ReadsStdinAndWritesStdout) {
  TempDir dir;
  test::write_file(dir.file("in.jsonl"), std::string(kStraight) + "\n");
  const auto r = test::run_command("cat " + dir.file("in.jsonl") + " | " + test::cli_path() +
                                   " candidates --in - --out -");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["id"], "straight");
}

struct BadCase {
  const char* name;
  const char* line;
  const char* expect;  // part of the error message
};

class CandidatesCliBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(CandidatesCliBadInput, StopsWithExitTwoNamingTheLineAndLeavesNoOutput) {
  TempDir dir;
  test::write_file(dir.file("in.jsonl"), std::string(kStraight) + "\n" + GetParam().line + "\n" + kStraight + "\n");
  const std::string out = dir.file("out.jsonl");
  const auto r = run_cli("candidates --in " + dir.file("in.jsonl") + " --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("in.jsonl:2:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(GetParam().expect), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
  // Neither the output nor a temporary file is left behind.
  EXPECT_FALSE(std::filesystem::exists(out));
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    EXPECT_EQ(e.path().filename().string().find("out.jsonl"), std::string::npos) << e.path();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CandidatesCliBadInput,
    ::testing::Values(
        BadCase{"malformed", R"({"id": "x", "history": [[0,0],)", "malformed JSON"},
        BadCase{"missing_history", R"({"id": "x"})", "missing field 'history'"},
        BadCase{"missing_id", R"({"history": [[0,0],[1,0],[2,0],[3,0],[4,0],[5,0],[6,0],[7,0]]})",
                "missing field 'id'"},
        BadCase{"short", R"({"id": "x", "history": [[0,0],[1,0],[2,0]]})", "expected 8"},
        BadCase{"infinite", R"({"id": "x", "history": [[0,0],[1,0],[2,0],[3,1e999],[4,0],[5,0],[6,0],[7,0]]})",
                "not finite"},
        BadCase{"nan", R"({"id": "x", "history": [[0,0],[1,0],[2,0],[3,NaN],[4,0],[5,0],[6,0],[7,0]]})",
                "not finite"},
        BadCase{"not_a_point", R"({"id": "x", "history": [[0,0],[1],[2,0],[3,0],[4,0],[5,0],[6,0],[7,0]]})",
                "point 1"},
        BadCase{"not_an_object", R"([1, 2, 3])", "expected a JSON object"}),
    [](const auto& case_info) { return std::string(case_info.param.name); });

TEST(CandidatesCli, SkipInvalidReportsAndProcessesTheRest) {
  TempDir dir;
  test::write_file(dir.file("in.jsonl"), std::string(kStraight) + "\n{broken\n" +
                                             R"({"id": "short", "history": [[0,0],[1,0],[2,0]]})" + "\n" +
                                             R"({"id": "b", "history": [[0,0],[5,0],[10,0],[15,0],[20,0],[25,0],[30,0],[35,0]]})" +
                                             "\n");
  const auto r = run_cli("candidates --skip-invalid --in " + dir.file("in.jsonl") + " --out " + dir.file("out.jsonl"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("skipped 2 invalid record(s)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("in.jsonl:2"), std::string::npos) << r.err;
  const auto recs = read_jsonl(dir.file("out.jsonl"));
  ASSERT_EQ(recs.size(), 2u);
  EXPECT_EQ(recs[0]["id"], "straight");
  EXPECT_EQ(recs[1]["id"], "b");
}

TEST(CandidatesCli, UnknownConfigKeyIsExitTwoNamingTheKey) {
  TempDir dir;
  test::write_file(dir.file("in.jsonl"), std::string(kStraight) + "\n");
  test::write_file(dir.file("c.yaml"), "ekf:\n  q: [0.25, 0.25, 0.0225, 1.0]\n  gain: 2\n");
  const auto r = run_cli("candidates --config " + dir.file("c.yaml") + " --in " + dir.file("in.jsonl") +
                         " --out " + dir.file("out.jsonl"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("ekf.gain"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("out.jsonl")));
}

TEST(CandidatesCli, ConfigChangesHistoryLengthAndHorizon) {
  TempDir dir;
  test::write_file(dir.file("in.jsonl"), R"({"id": "s", "history": [[0,0],[5,0],[10,0],[15,0]]})" "\n");
  test::write_file(dir.file("c.yaml"), "sample:\n  history: 4\n  horizon: 3\n");
  const auto r = run_cli("candidates --config " + dir.file("c.yaml") + " --in " + dir.file("in.jsonl") +
                         " --out " + dir.file("out.jsonl"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto recs = read_jsonl(dir.file("out.jsonl"));
  ASSERT_EQ(recs[0]["candidates"][0].size(), 3u);
  EXPECT_NEAR(recs[0]["candidates"][0][2][0].get<double>(), 30.0, 1e-9);
}

TEST(CandidatesCli, MissingInputFileAndBadUsageAreExitTwo) {
  TempDir dir;
  EXPECT_EQ(run_cli("candidates --in /nonexistent.jsonl --out " + dir.file("o.jsonl")).exit_code, 2);
  EXPECT_EQ(run_cli("candidates --out " + dir.file("o.jsonl")).exit_code, 2);
  EXPECT_EQ(run_cli("no-such-command").exit_code, 2);
}

}  // namespace
}  // namespace trajfuse
