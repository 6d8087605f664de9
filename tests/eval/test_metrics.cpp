// Per-sample metrics, nuScenes top-k definitions, the bootstrap and SHA-256,
// each against hand-derived values.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "eval/bootstrap.hpp"
#include "common/hash.hpp"
#include "eval/metrics.hpp"

namespace trajfuse {
namespace {

Trajectory traj(std::initializer_list<std::pair<double, double>> pts) {
  Trajectory t(static_cast<Eigen::Index>(pts.size()), 2);
  Eigen::Index i = 0;
  for (auto [x, y] : pts) t.row(i++) << x, y;
  return t;
}

const std::vector<Point2> kTruth = {{0, 0}, {1, 0}, {2, 0}};

TEST(Displacement, ConstantOffsetGivesThatOffsetEverywhere) {
  // A 3-4-5 triangle: every step is 5 m off.
  const Displacement d = displacement(traj({{3, 4}, {4, 4}, {5, 4}}), kTruth);
  EXPECT_DOUBLE_EQ(d.ade, 5.0);
  EXPECT_DOUBLE_EQ(d.fde, 5.0);
  EXPECT_DOUBLE_EQ(d.max_error, 5.0);
}

TEST(Displacement, AdeAveragesFdeTakesTheLastStep) {
  // Errors 0, 1, 2 m: ADE 1, FDE 2, max 2.
  const Displacement d = displacement(traj({{0, 0}, {1, 1}, {2, -2}}), kTruth);
  EXPECT_DOUBLE_EQ(d.ade, 1.0);
  EXPECT_DOUBLE_EQ(d.fde, 2.0);
  EXPECT_DOUBLE_EQ(d.max_error, 2.0);
}

TEST(Displacement, MaxErrorCanComeBeforeTheEnd) {
  const Displacement d = displacement(traj({{0, 3}, {1, 0}, {2, 1}}), kTruth);
  EXPECT_DOUBLE_EQ(d.max_error, 3.0);
  EXPECT_DOUBLE_EQ(d.fde, 1.0);
  EXPECT_DOUBLE_EQ(d.ade, 4.0 / 3.0);
}

TEST(ModesByProbability, SortsDescendingAndKeepsFileOrderOnTies) {
  const std::vector<double> probs = {0.2, 0.4, 0.4};
  EXPECT_EQ(modes_by_probability(probs), (std::vector<int>{1, 2, 0}));
}

TEST(TopK, MinAdeAndMinFdeAreMinimisedSeparately) {
  // Mode 0 (most probable) has the best FDE, mode 1 the best ADE.
  const std::vector<Displacement> modes = {{2.0, 0.5, 3.0}, {1.0, 4.0, 4.0}, {9.0, 9.0, 9.0}};
  const std::vector<int> order = {0, 1, 2};
  const TopKScore k2 = top_k_score(modes, order, 2, 2.0);
  EXPECT_DOUBLE_EQ(k2.min_ade, 1.0);
  EXPECT_DOUBLE_EQ(k2.min_fde, 0.5);
  const TopKScore k1 = top_k_score(modes, order, 1, 2.0);
  EXPECT_DOUBLE_EQ(k1.min_ade, 2.0);
  EXPECT_DOUBLE_EQ(k1.min_fde, 0.5);
}

TEST(TopK, OnlyTheKMostProbableModesCount) {
  // The perfect mode is the least probable: it counts for k = 3 only.
  const std::vector<Displacement> modes = {{0.0, 0.0, 0.0}, {1.0, 1.0, 1.5}, {3.0, 3.0, 3.0}};
  const std::vector<int> order = {2, 1, 0};
  EXPECT_DOUBLE_EQ(top_k_score(modes, order, 1, 2.0).min_ade, 3.0);
  EXPECT_DOUBLE_EQ(top_k_score(modes, order, 2, 2.0).min_ade, 1.0);
  EXPECT_DOUBLE_EQ(top_k_score(modes, order, 3, 2.0).min_ade, 0.0);
}

TEST(TopK, KLargerThanTheModeCountUsesAllModes) {
  const std::vector<Displacement> modes = {{3.0, 3.0, 3.0}, {1.0, 2.0, 2.5}};
  const std::vector<int> order = {0, 1};
  const TopKScore s = top_k_score(modes, order, 5, 2.0);
  EXPECT_DOUBLE_EQ(s.min_ade, 1.0);
  EXPECT_DOUBLE_EQ(s.min_fde, 2.0);
  EXPECT_TRUE(s.miss);  // 3.0 and 2.5 both exceed 2 m
}

TEST(TopK, MissNeedsEveryModeBeyondTheThresholdStrictly) {
  // max errors 2.5 and exactly 2.0: the second is not a miss (> 2 m is).
  const std::vector<Displacement> modes = {{1.0, 1.0, 2.5}, {1.0, 1.0, 2.0}};
  const std::vector<int> order = {0, 1};
  EXPECT_TRUE(top_k_score(modes, order, 1, 2.0).miss);
  EXPECT_FALSE(top_k_score(modes, order, 2, 2.0).miss);
}

TEST(ArgminLowestIndex, TiesGoToTheLowestIndex) {
  const std::vector<double> v = {3.0, 1.0, 2.0, 1.0};
  EXPECT_EQ(argmin_lowest_index(v), 1);
  const std::vector<double> all_equal = {0.5, 0.5, 0.5};
  EXPECT_EQ(argmin_lowest_index(all_equal), 0);
}

TEST(Bootstrap, ProportionalErrorsGiveADegenerateInterval) {
  // improved = 0.4 * reference for every sample: every resample's statistic is 0.6.
  const std::vector<double> ref = {1.0, 2.0, 5.0, 0.5, 3.0};
  std::vector<double> imp;
  for (double r : ref) imp.push_back(0.4 * r);
  const auto iv = bootstrap_relative_improvement(ref, imp, 200, 0, 0.95);
  ASSERT_TRUE(iv.has_value());
  EXPECT_NEAR(iv->estimate, 0.6, 1e-12);
  EXPECT_NEAR(iv->low, 0.6, 1e-12);
  EXPECT_NEAR(iv->high, 0.6, 1e-12);
}

TEST(Bootstrap, TwoSamplesGiveOnlyThreePossibleStatistics) {
  // Resamples {a,a}: 1 - 1/2 = 0.5, {a,b}: 1 - 2/3, {b,b}: 1 - 1/1 = 0. Each
  // end of a 95 % interval over 1000 resamples sits on one of those (the
  // outer two each have probability 1/4, far above 2.5 %).
  const std::vector<double> ref = {2.0, 1.0}, imp = {1.0, 1.0};
  const auto iv = bootstrap_relative_improvement(ref, imp, 1000, 3, 0.95);
  ASSERT_TRUE(iv.has_value());
  EXPECT_NEAR(iv->estimate, 1.0 - 2.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(iv->low, 0.0);
  EXPECT_DOUBLE_EQ(iv->high, 0.5);
}

TEST(Bootstrap, SameSeedSameIntervalOtherSeedOtherInterval) {
  std::mt19937_64 g(11);
  std::uniform_real_distribution<double> u(0.1, 3.0);
  std::vector<double> ref(300), imp(300);
  for (std::size_t i = 0; i < ref.size(); ++i) {
    ref[i] = u(g);
    imp[i] = u(g);
  }
  const auto a = bootstrap_relative_improvement(ref, imp, 500, 42, 0.95);
  const auto b = bootstrap_relative_improvement(ref, imp, 500, 42, 0.95);
  const auto c = bootstrap_relative_improvement(ref, imp, 500, 43, 0.95);
  ASSERT_TRUE(a && b && c);
  EXPECT_EQ(a->low, b->low);
  EXPECT_EQ(a->high, b->high);
  EXPECT_NE(a->low, c->low);
  EXPECT_LT(a->low, a->estimate);
  EXPECT_GT(a->high, a->estimate);
}

TEST(Bootstrap, ZeroReferenceIsUndefined) {
  const std::vector<double> ref = {0.0, 0.0}, imp = {1.0, 1.0};
  EXPECT_FALSE(bootstrap_relative_improvement(ref, imp, 10, 0, 0.95).has_value());
  EXPECT_FALSE(bootstrap_relative_improvement({}, {}, 10, 0, 0.95).has_value());
}

TEST(Bootstrap, PairsShareTheirResamples) {
  // The same pair twice must give the same interval as once.
  const std::vector<double> ref = {1.0, 2.0, 4.0, 3.0}, imp = {0.5, 2.5, 1.0, 3.0};
  const std::vector<ImprovementPair> pairs = {{ref, imp}, {ref, imp}};
  const auto both = bootstrap_relative_improvements(pairs, 300, 9, 0.9);
  const auto one = bootstrap_relative_improvement(ref, imp, 300, 9, 0.9);
  ASSERT_TRUE(both[0] && both[1] && one);
  EXPECT_EQ(both[0]->low, one->low);
  EXPECT_EQ(both[1]->high, one->high);
}

TEST(SortedQuantile, InterpolatesLikeNumpyLinear) {
  // numpy.quantile([1, 2, 3, 4], 0.25) = 1.75, 0.5 -> 2.5, 1.0 -> 4.
  const std::vector<double> v = {1, 2, 3, 4};
  EXPECT_DOUBLE_EQ(sorted_quantile(v, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(sorted_quantile(v, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(sorted_quantile(v, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(sorted_quantile(v, 0.0), 1.0);
}

TEST(UniformIndex, StaysInRangeAndCoversItEvenly) {
  std::mt19937_64 rng(5);
  std::vector<int> counts(3, 0);
  for (int i = 0; i < 30000; ++i) {
    const auto k = uniform_index(rng, 3);
    ASSERT_LT(k, 3u);
    ++counts[k];
  }
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);  // ~4.5 standard deviations
  EXPECT_EQ(uniform_index(rng, 1), 0u);
}

// FIPS 180-2 appendix B test vectors.
struct ShaCase {
  std::string input;
  std::string digest;
};

std::vector<ShaCase> sha_cases() {
  return {{"", "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"},
          {"abc", "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"},
          {"abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq",
           "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1"},
          {std::string(1000000, 'a'), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0"}};
}

TEST(Sha256, MatchesTheFipsVectorsPortable) {
  for (const auto& c : sha_cases()) EXPECT_EQ(sha256_hex(c.input, false), c.digest);
}

TEST(Sha256, MatchesTheFipsVectorsWithHardwareWhenAvailable) {
  for (const auto& c : sha_cases()) EXPECT_EQ(sha256_hex(c.input, true), c.digest);
}

TEST(Sha256, ChunkingDoesNotChangeTheDigest) {
  std::mt19937 g(1);
  std::string data(10007, '\0');
  for (auto& ch : data) ch = static_cast<char>(g() & 0xff);
  const std::string whole = sha256_hex(data, false);
  for (bool hw : {false, true}) {
    Sha256 h(hw);
    std::size_t pos = 0, step = 1;
    while (pos < data.size()) {
      const std::size_t n = std::min(step, data.size() - pos);
      h.update(std::string_view(data).substr(pos, n));
      pos += n;
      step = step * 3 % 200 + 1;
    }
    EXPECT_EQ(h.hex_digest(), whole) << "hardware " << hw;
  }
}

}  // namespace
}  // namespace trajfuse
