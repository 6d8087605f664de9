// K-mode fusion (docs/fusion.md "K-mode fusion"): every baseline mode is fused
// as C_0 with the EKF candidates of the agent's history, computed once.
#include <gtest/gtest.h>

#include <vector>

#include "predictor/errors.hpp"
#include "predictor/fusion_pipeline.hpp"
#include "tests/predictor/test_fusion_fixture.hpp"

namespace trajfuse {
namespace {

struct Fixture {
  FusionModel model = test::small_trained_model();
  test::SyntheticSet set = make_set();

  // 70 agents (more than two blocks of 32 columns once flattened) with three
  // modes each: the synthetic set's two and a third faster one.
  static test::SyntheticSet make_set() {
    test::SyntheticSet s = test::make_synthetic_set("k", 70, 41);
    for (std::size_t i = 0; i < s.samples.size(); ++i) {
      s.baselines[i].modes.push_back(test::constant_velocity(s.samples[i].history, 6, 1.3));
      s.baselines[i].probs = {0.2, 0.5, 0.3};  // the most probable mode is the second
    }
    return s;
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

bool same(const FusionResult& a, const FusionResult& b) { return a.weights == b.weights && a.fused == b.fused; }

// Every mode of every agent as one column, agents in order.
struct Columns {
  std::vector<HistoryView> histories;
  std::vector<std::size_t> agent_of;
  std::vector<const Trajectory*> baselines;
};

Columns all_modes(const test::SyntheticSet& set) {
  Columns c;
  for (std::size_t i = 0; i < set.samples.size(); ++i) {
    c.histories.emplace_back(set.samples[i].history);
    for (const auto& m : set.baselines[i].modes) {
      c.agent_of.push_back(i);
      c.baselines.push_back(&m);
    }
  }
  return c;
}

TEST(KModeFusion, OneModePerAgentIsTheTopOneFusionBitForBit) {
  FusionPipeline a(fixture().model), b(fixture().model);
  const auto& set = fixture().set;
  std::vector<HistoryView> histories;
  std::vector<const Trajectory*> top;
  std::vector<std::size_t> agent_of;
  for (std::size_t i = 0; i < set.samples.size(); ++i) {
    histories.emplace_back(set.samples[i].history);
    top.push_back(&set.baselines[i].most_probable());
    agent_of.push_back(i);
  }
  std::vector<FusionResult> batch(top.size()), modes(top.size());
  a.fuse_batch(histories, top, batch);
  b.fuse_modes_batch(histories, agent_of, top, modes);
  for (std::size_t i = 0; i < top.size(); ++i) EXPECT_TRUE(same(batch[i], modes[i])) << "agent " << i;
}

TEST(KModeFusion, EveryFusedModeIsThatModeFusedAsC0WhateverItsColumn) {
  // Mode k of agent i sits in column 3i + k of the K-mode pass; fuse_batch
  // with every agent's mode k as its C_0 puts it in column i. The numbers
  // must not depend on the column (the top mode becomes `fused`, which must
  // equal what a top-1 fuse writes).
  const auto& set = fixture().set;
  const Columns c = all_modes(set);
  FusionPipeline kmode(fixture().model), single(fixture().model);
  std::vector<FusionResult> out(c.baselines.size());
  kmode.fuse_modes_batch(c.histories, c.agent_of, c.baselines, out);
  for (std::size_t k = 0; k < 3; ++k) {
    std::vector<const Trajectory*> mode_k;
    for (const auto& p : set.baselines) mode_k.push_back(&p.modes[k]);
    std::vector<FusionResult> ref(mode_k.size());
    FusionPipeline(fixture().model).fuse_batch(c.histories, mode_k, ref);
    for (std::size_t i = 0; i < mode_k.size(); ++i) {
      EXPECT_TRUE(same(out[3 * i + k], ref[i])) << "agent " << i << " mode " << k;
      // And the single-agent form, which runs the network as a matrix-vector product.
      const FusionResult r = single.fuse(c.histories[i], set.baselines[i].modes[k]);
      for (int w = 0; w < kNumFusionCandidates; ++w) EXPECT_NEAR(out[3 * i + k].weights[w], r.weights[w], 1e-12);
      EXPECT_NEAR((out[3 * i + k].fused - r.fused).cwiseAbs().maxCoeff(), 0.0, 1e-9);
    }
  }
}

TEST(KModeFusion, FusedModeIsItsWeightsOnThatModeAndTheEkfCandidatesOfTheHistory) {
  // Independent of the pipeline: the candidates from a fresh generator, the
  // combination written out by hand.
  const auto& set = fixture().set;
  FusionPipeline pipeline(fixture().model);
  const CandidateGenerator generator{PredictorConfig{}};
  std::vector<FusionResult> out(3);
  for (std::size_t i = 0; i < 10; ++i) {
    pipeline.fuse_modes(set.samples[i].history, set.baselines[i].modes, out);
    const CandidateSet ekf = generator.generate(set.samples[i].history);
    for (std::size_t k = 0; k < 3; ++k) {
      Trajectory expect = out[k].weights[0] * set.baselines[i].modes[k];
      for (int m = 0; m < kNumModes; ++m) expect += out[k].weights[m + 1] * ekf.candidates[m];
      EXPECT_NEAR((out[k].fused - expect).cwiseAbs().maxCoeff(), 0.0, 1e-12) << i << " " << k;
      // fuse_modes is fuse() per mode, the same single-agent arithmetic.
      EXPECT_TRUE(same(out[k], pipeline.fuse(set.samples[i].history, set.baselines[i].modes[k])));
    }
  }
}

TEST(KModeFusion, DifferentModesGiveDifferentFusedModes) {
  // The test above would pass for a pipeline that ignored C_0 in the EKF
  // share; this one fails if every mode came out the same.
  const auto& set = fixture().set;
  FusionPipeline pipeline(fixture().model);
  std::vector<FusionResult> out(3);
  pipeline.fuse_modes(set.samples[0].history, set.baselines[0].modes, out);
  EXPECT_GT((out[0].fused - out[1].fused).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_GT((out[2].fused - out[1].fused).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(KModeFusion, BadColumnsAreInputErrors) {
  const auto& set = fixture().set;
  Columns c = all_modes(set);
  FusionPipeline pipeline(fixture().model);
  std::vector<FusionResult> out(c.baselines.size());
  c.agent_of.back() = set.samples.size();  // no such agent
  EXPECT_THROW(pipeline.fuse_modes_batch(c.histories, c.agent_of, c.baselines, out), InputError);
  c.agent_of.pop_back();
  EXPECT_THROW(pipeline.fuse_modes_batch(c.histories, c.agent_of, c.baselines, out), InputError);
  std::vector<FusionResult> two(2);
  EXPECT_THROW(pipeline.fuse_modes(set.samples[0].history, set.baselines[0].modes, two), InputError);
}

}  // namespace
}  // namespace trajfuse
