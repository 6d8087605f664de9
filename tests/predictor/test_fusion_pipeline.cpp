// The fusion pipeline: convex output, batch = single, and agreement with the
// training-time evaluation of the same network.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "predictor/errors.hpp"
#include "predictor/fusion_pipeline.hpp"
#include "tests/predictor/test_fusion_fixture.hpp"

namespace trajfuse {
namespace {

double cross(const Point2& o, const Point2& a, const Point2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Andrew's monotone chain, counter-clockwise, collinear points dropped.
std::vector<Point2> convex_hull(std::vector<Point2> p) {
  std::sort(p.begin(), p.end(), [](const Point2& a, const Point2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  std::vector<Point2> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

bool inside_hull(const std::vector<Point2>& hull, const Point2& q, double tol) {
  if (hull.size() < 3) {  // degenerate: on the segment between the extremes
    const Point2 a = hull.front(), b = hull.back();
    const double len = (b - a).norm();
    return len == 0 ? (q - a).norm() <= tol : std::abs(cross(a, b, q)) / len <= tol;
  }
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Point2& a = hull[i];
    const Point2& b = hull[(i + 1) % hull.size()];
    if (cross(a, b, q) / (b - a).norm() < -tol) return false;
  }
  return true;
}

struct PipelineFixture {
  FusionModel model = test::small_trained_model();
  test::SyntheticSet set = test::make_synthetic_set("p", 60, 33);
};

const PipelineFixture& pipeline_fixture() {
  static const PipelineFixture f;
  return f;
}

TEST(FusionPipeline, WeightsArePositiveAndSumToOne) {
  FusionPipeline pipeline(pipeline_fixture().model);
  for (std::size_t i = 0; i < pipeline_fixture().set.samples.size(); ++i) {
    const FusionResult r = pipeline.fuse(pipeline_fixture().set.samples[i].history, pipeline_fixture().set.baselines[i].most_probable());
    double sum = 0;
    ASSERT_EQ(r.count, kNumFusionCandidates);  // the paper: C_0..C_5
    for (double w : r.used_weights()) {
      EXPECT_GT(w, 0.0);
      sum += w;
    }
    EXPECT_EQ(r.weights[kNumFusionCandidates], 0.0);  // the unused slot
    EXPECT_NEAR(sum, 1.0, 1e-12);
  }
}

TEST(FusionPipeline, FusedPointLiesInTheCandidatesConvexHullAtEveryStep) {
  FusionPipeline pipeline(pipeline_fixture().model);
  for (std::size_t i = 0; i < pipeline_fixture().set.samples.size(); ++i) {
    const FusionResult r = pipeline.fuse(pipeline_fixture().set.samples[i].history, pipeline_fixture().set.baselines[i].most_probable());
    const FusionInputs& in = pipeline.last_inputs();
    for (int t = 0; t < 6; ++t) {
      std::vector<Point2> points;
      for (int k = 0; k < r.count; ++k) points.push_back(in.world[k].row(t).transpose());
      EXPECT_TRUE(inside_hull(convex_hull(points), r.fused.row(t).transpose(), 1e-9))
          << "sample " << i << " step " << t;
    }
  }
}

TEST(FusionPipeline, BaselineInTheInputsIsTheGivenC0AndCandidatesAreTheEkfOnes) {
  FusionPipeline pipeline(pipeline_fixture().model);
  const Sample& s = pipeline_fixture().set.samples[3];
  const Trajectory& c0 = pipeline_fixture().set.baselines[3].most_probable();
  pipeline.fuse(s.history, c0);
  EXPECT_EQ(pipeline.last_inputs().world[0], c0);
  const CandidateSet ekf = CandidateGenerator(PredictorConfig{}).generate(s.history);
  for (int k = 0; k < kNumModes; ++k) EXPECT_EQ(pipeline.last_inputs().world[k + 1], ekf.candidates[k]);
}

TEST(FusionPipeline, BatchFormAgreesWithSingleAgentForm) {
  FusionPipeline single(pipeline_fixture().model), batch(pipeline_fixture().model);
  const auto& samples = pipeline_fixture().set.samples;
  std::vector<HistoryView> histories;
  std::vector<const Trajectory*> baselines;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    histories.emplace_back(samples[i].history);
    baselines.push_back(&pipeline_fixture().set.baselines[i].most_probable());
  }
  std::vector<FusionResult> out(samples.size());
  batch.fuse_batch(histories, baselines, out);  // 60 agents: one full block of 32 and a partial one
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const FusionResult r = single.fuse(histories[i], *baselines[i]);
    for (int k = 0; k < kNumFusionCandidates; ++k) EXPECT_NEAR(out[i].weights[k], r.weights[k], 1e-12);
    EXPECT_NEAR((out[i].fused - r.fused).cwiseAbs().maxCoeff(), 0.0, 1e-9);
  }
}

TEST(FusionPipeline, HeldOutAdeEqualsTheTrainingSummary) {
  // train_fusion recomputes the kept network's held-out ADE in the feature
  // frame; the pipeline works in the world frame on the raw samples.
  const test::SyntheticSet held = test::make_synthetic_set("h", 100, 22);
  FusionPipeline pipeline(pipeline_fixture().model);
  double ade = 0;
  for (std::size_t i = 0; i < held.samples.size(); ++i) {
    const FusionResult r = pipeline.fuse(held.samples[i].history, held.baselines[i].most_probable());
    for (int t = 0; t < 6; ++t) ade += (r.fused.row(t).transpose() - held.samples[i].future[t]).norm() / 6.0;
  }
  EXPECT_NEAR(ade / 100.0, pipeline_fixture().model.training.heldout_ade, 1e-9);
}

TEST(FusionPipeline, TranslateFrameModelAlsoGivesConvexOutput) {
  // The translate frame (features.hpp) puts the origin at the last history
  // point and keeps the world axes: cos = 1, sin = 0, and every local
  // candidate is its world one minus that origin. The output is still the
  // convex combination sum_k w_k C_k of the world-frame candidates.
  FusionPipeline pipeline(test::small_trained_model(FeatureFrame::kTranslate));
  const Sample& s = pipeline_fixture().set.samples[0];
  const FusionResult r = pipeline.fuse(s.history, pipeline_fixture().set.baselines[0].most_probable());
  const FusionInputs& in = pipeline.last_inputs();
  EXPECT_EQ(in.frame.origin.x(), s.history.back().x());
  EXPECT_EQ(in.frame.origin.y(), s.history.back().y());
  EXPECT_EQ(in.frame.cos_theta, 1.0);
  EXPECT_EQ(in.frame.sin_theta, 0.0);
  Trajectory combination = Trajectory::Zero(r.fused.rows(), 2);
  double sum = 0;
  for (int k = 0; k < kNumFusionCandidates; ++k) {
    EXPECT_GT(r.weights[k], 0.0);
    sum += r.weights[k];
    combination += r.weights[k] * in.world[k];
    for (int t = 0; t < in.world[k].rows(); ++t) {
      const Point2 expected = in.world[k].row(t).transpose() - s.history.back();
      EXPECT_NEAR((in.local[k].row(t).transpose() - expected).norm(), 0.0, 1e-9) << "candidate " << k << " step " << t;
    }
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_NEAR((r.fused - combination).cwiseAbs().maxCoeff(), 0.0, 1e-9);
}

TEST(FusionPipeline, TranslateFrameOutputMovesWithTheInput) {
  // Features in the translate frame do not depend on where the agent is:
  // shifting history and baseline by d leaves the weights as they were and
  // shifts the fused trajectory by d.
  FusionPipeline pipeline(test::small_trained_model(FeatureFrame::kTranslate));
  const Sample& s = pipeline_fixture().set.samples[5];
  const Trajectory& c0 = pipeline_fixture().set.baselines[5].most_probable();
  const FusionResult r = pipeline.fuse(s.history, c0);
  const Point2 d(125.0, -40.0);
  std::vector<Point2> shifted_history;
  for (const Point2& p : s.history) shifted_history.push_back(p + d);
  Trajectory shifted_c0 = c0;
  shifted_c0.rowwise() += d.transpose();
  const FusionResult moved = pipeline.fuse(shifted_history, shifted_c0);
  for (int k = 0; k < kNumFusionCandidates; ++k) EXPECT_NEAR(moved.weights[k], r.weights[k], 1e-9);
  Trajectory expected = r.fused;
  expected.rowwise() += d.transpose();
  EXPECT_NEAR((moved.fused - expected).cwiseAbs().maxCoeff(), 0.0, 1e-8);
}

TEST(FusionPipeline, RejectsHistoryOfWrongLength) {
  FusionPipeline pipeline(pipeline_fixture().model);
  std::vector<Point2> h(pipeline_fixture().set.samples[0].history.begin(), pipeline_fixture().set.samples[0].history.end() - 1);
  EXPECT_THROW(pipeline.fuse(h, pipeline_fixture().set.baselines[0].most_probable()), InputError);
}

}  // namespace
}  // namespace trajfuse
