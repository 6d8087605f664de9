// K-mode fusion policies (predictor/mode_policy.hpp) on hand-derived cases:
// two-point modes standing still, so every distance is the distance between
// two points and each expected mode is worked out in the comments.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "predictor/errors.hpp"
#include "predictor/mode_policy.hpp"

namespace trajfuse {
namespace {

Trajectory mode_policy_still(double x, double y) {
  Trajectory t(2, 2);
  t << x, y, x, y;
  return t;
}

void expect_mode_at(const Trajectory& m, double x, double y) {
  ASSERT_EQ(m.rows(), 2);
  for (Eigen::Index r = 0; r < 2; ++r) {
    EXPECT_DOUBLE_EQ(m(r, 0), x);
    EXPECT_DOUBLE_EQ(m(r, 1), y);
  }
}

TEST(ModePolicy, AllReturnsTheFusedModesBitForBit) {
  const std::vector<Trajectory> b = {mode_policy_still(0, 0), mode_policy_still(10, 0)};
  const std::vector<Trajectory> f = {mode_policy_still(4.1, 0.3), mode_policy_still(11, -2)};
  const auto out = apply_mode_policy(ModePolicy::kAll, b, f, 1);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_TRUE(out[0] == f[0]);
  EXPECT_TRUE(out[1] == f[1]);
}

TEST(ModePolicy, DiversePullsLowerModesBackAndDropsTheUnfusedTopWhenItIsTheMostRedundant) {
  // top = 1. m0 = 0.75 (0,0) + 0.25 (4,0) = (1,0); m2 = 0.75 (20,0) + 0.25 (20,4) = (20,1).
  // Nearest others in {m0, f1 = (11,0), m2, b1 = (10,0)}: m0 9 (b1), m2 sqrt(82) (f1), b1 1 (f1):
  // b1 leaves, the output is (m0, f1, m2).
  const std::vector<Trajectory> b = {mode_policy_still(0, 0), mode_policy_still(10, 0), mode_policy_still(20, 0)};
  const std::vector<Trajectory> f = {mode_policy_still(4, 0), mode_policy_still(11, 0), mode_policy_still(20, 4)};
  const auto out = apply_mode_policy(ModePolicy::kDiverse, b, f, 1);
  ASSERT_EQ(out.size(), 3u);
  expect_mode_at(out[0], 1, 0);
  EXPECT_TRUE(out[1] == f[1]);  // the top-1 fusion, bit for bit
  expect_mode_at(out[2], 20, 1);
}

TEST(ModePolicy, DiverseKeepsTheUnfusedTopInTheSlotOfTheMostRedundantLowerMode) {
  // top = 1, f1 = (14,0) (the fusion moved it 4 m). m0 = (1,0); m2 = (15,0), 1 m from f1.
  // Nearest others: m0 9 (b1), m2 1 (f1), b1 4 (f1): m2 leaves and b1 = (10,0) takes slot 2.
  const std::vector<Trajectory> b = {mode_policy_still(0, 0), mode_policy_still(10, 0), mode_policy_still(15, 0)};
  const std::vector<Trajectory> f = {mode_policy_still(4, 0), mode_policy_still(14, 0), mode_policy_still(15, 0)};
  const auto out = apply_mode_policy(ModePolicy::kDiverse, b, f, 1);
  ASSERT_EQ(out.size(), 3u);
  expect_mode_at(out[0], 1, 0);
  EXPECT_TRUE(out[1] == f[1]);
  EXPECT_TRUE(out[2] == b[1]);
}

TEST(ModePolicy, DiverseOnOneModeIsTheTopOneFusion) {
  const std::vector<Trajectory> b = {mode_policy_still(3, 3)}, f = {mode_policy_still(5, 3)};
  const auto out = apply_mode_policy(ModePolicy::kDiverse, b, f, 0);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0] == f[0]);
}

TEST(ModePolicy, DiverseBreaksTiesByTheFirstSlot) {
  // top = 0; m1 = (10,0) and m2 = (10,0) coincide (0 apart), b0 = f0: all three
  // lower members have nearest distance 0; slot 1 is the first and b0 takes it.
  const std::vector<Trajectory> b = {mode_policy_still(0, 0), mode_policy_still(10, 0), mode_policy_still(10, 0)};
  const std::vector<Trajectory> f = {mode_policy_still(0, 0), mode_policy_still(10, 0), mode_policy_still(10, 0)};
  const auto out = apply_mode_policy(ModePolicy::kDiverse, b, f, 0);
  EXPECT_TRUE(out[1] == b[0]);
  expect_mode_at(out[2], 10, 0);
}

TEST(ModePolicy, HostileInputsAreRefusedNamingTheProblem) {
  const std::vector<Trajectory> b = {mode_policy_still(0, 0), mode_policy_still(1, 0)};
  const std::vector<Trajectory> one = {mode_policy_still(0, 0)};
  EXPECT_THROW(apply_mode_policy(ModePolicy::kDiverse, b, one, 0), InputError);
  EXPECT_THROW(apply_mode_policy(ModePolicy::kDiverse, b, b, 2), InputError);
  EXPECT_THROW(apply_mode_policy(ModePolicy::kAll, b, b, 7), InputError);
  Trajectory one_point(1, 2);
  one_point << 1, 0;
  const std::vector<Trajectory> short_mode = {mode_policy_still(0, 0), one_point};
  EXPECT_THROW(apply_mode_policy(ModePolicy::kDiverse, b, short_mode, 0), InputError);
  EXPECT_THROW(apply_mode_policy(ModePolicy::kDiverse, short_mode, b, 0), InputError);
  EXPECT_EQ(parse_mode_policy("all"), ModePolicy::kAll);
  EXPECT_EQ(parse_mode_policy("diverse"), ModePolicy::kDiverse);
  for (const std::string bad : {"Diverse", "", "diverse ", "top"}) {
    try {
      parse_mode_policy_option(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("--mode-policy"), std::string::npos) << what;
      EXPECT_NE(what.find("'" + bad + "'"), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace trajfuse
