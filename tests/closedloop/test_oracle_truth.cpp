// The recorded-truth oracle's lookup and its error measure, on hand-built tracks.
#include "closedloop/oracle_truth.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "predictor/errors.hpp"
#include "tests/support/sim_test_support.hpp"

namespace trajfuse::sim {
namespace {

Track track(const std::string& agent, std::vector<std::array<double, 3>> pts) {
  Track t;
  t.source = "sumo";
  t.scene = "s/1";
  t.agent = agent;
  t.type = "car";
  for (const auto& p : pts) {
    TrackPoint q;
    q.t_ms = static_cast<std::int64_t>(p[0]);
    q.x = p[1];
    q.y = p[2];
    t.points.push_back(q);
  }
  return t;
}

TEST(RecordedFutures, ReadsTheFollowingTicksAndHoldsTheLastPointWhereTheRecordingEnds) {
  // car_a at 1000, 1500, 2000 ms, then a gap and its second piece "car_a~2" at 3000 ms.
  const TrackSet tracks{track("car_a", {{1000, 0, 0}, {1500, 5, 0}, {2000, 10, 1}}), track("car_a~2", {{3000, 20, 2}})};
  const RecordedFutures truth(tracks);
  const Point2 now(-1, -1);
  const auto f = truth.future("car_a", 1000, 500, 4, now);
  ASSERT_EQ(f.size(), 4u);
  EXPECT_EQ(f[0], Point2(5, 0));   // 1500
  EXPECT_EQ(f[1], Point2(10, 1));  // 2000
  EXPECT_EQ(f[2], Point2(10, 1));  // 2500 missing: held
  EXPECT_EQ(f[3], Point2(20, 2));  // 3000 from the piece after the gap
  // A vehicle the recording never had stands where it is now.
  for (const auto& p : truth.future("car_b", 1000, 500, 3, now)) EXPECT_EQ(p, now);
  EXPECT_EQ(truth.at("car_a", 1200), nullptr);
  ASSERT_NE(truth.at("car_a", 3000), nullptr);
}

TEST(RecordedFutures, MaxForecastErrorIsTheLargestDistanceToWhatHappened) {
  const TrackSet happened{track("v", {{0, 0, 0}, {500, 10, 0}, {1000, 20, 0}})};
  // Forecast at t=0: 1 m off at 500 ms (3-4-5: 0.6, 0.8), 2 m off at 1000 ms.
  std::vector<OracleForecast> f{{"v", 0, {Point2(10.6, 0.8), Point2(22, 0)}},
                                {"gone", 0, {Point2(100, 100)}}};  // no track: skipped
  EXPECT_NEAR(max_forecast_error(f, happened, 500), 2.0, 1e-12);
  f[0].steps[1] = Point2(20, 0);
  EXPECT_NEAR(max_forecast_error(f, happened, 500), 1.0, 1e-12);
  EXPECT_EQ(max_forecast_error({}, happened, 500), 0.0);
}

TEST(RecordedFutures, AFolderWithoutTracksIsAnInputError) {
  test::TempDir dir;
  EXPECT_THROW(RecordedFutures::read(dir.path().string()), InputError);
}


// A stand-in for `trajfuse closed-loop`: writes OUT/metrics.json with the
// forecast error of iteration k (the folder's name): 0.5, 0.01, then 0.
const char* kFakeRun = R"(
while [ $# -gt 0 ]; do if [ "$1" = --out ]; then out=$2; fi; shift; done
mkdir -p "$out"
case $(basename "$out") in 0) e=null;; 1) e=0.5;; 2) e=0.01;; *) e=0;; esac
printf '{"oracle_max_error_m": %s}\n' "$e" > "$out/metrics.json"
)";

OracleIterationRequest fake_request(const std::string& work_dir, int max_iterations) {
  OracleIterationRequest r;
  r.base_argv = {"/bin/sh", "-c", kFakeRun, "sh"};
  r.work_dir = work_dir;
  r.max_iterations = max_iterations;
  return r;
}

TEST(OracleFixedPoint, IteratesUntilTheForecastErrorIsWithinToleranceAndKeepsOnlyTheLastRun) {
  test::TempDir dir;
  const std::string work = (dir.path() / "oracle_iterations").string();
  std::filesystem::create_directories(work + "/7");  // a stale folder of an earlier fixed point
  const OracleIterationResult r = iterate_oracle(fake_request(work, 10));
  // Errors 0.5, 0.01, 0: the third oracle run is within 1e-3.
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.iterations, 3);
  EXPECT_EQ(r.error_m, 0.0);
  EXPECT_EQ(r.last_dir, work + "/3");
  std::vector<std::string> left;
  for (const auto& e : std::filesystem::directory_iterator(work)) left.push_back(e.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"3"});
}

TEST(OracleFixedPoint, StopsAtTheIterationLimitWithoutConverging) {
  test::TempDir dir;
  const OracleIterationResult r = iterate_oracle(fake_request((dir.path() / "w").string(), 2));
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.iterations, 2);
  EXPECT_EQ(r.error_m, 0.01);
  EXPECT_EQ(r.last_dir, (dir.path() / "w" / "2").string());
}

TEST(OracleFixedPoint, AFailingIterationIsARuntimeFailureNamingIt) {
  test::TempDir dir;
  OracleIterationRequest r = fake_request((dir.path() / "w").string(), 3);
  r.base_argv = {"/bin/sh", "-c", "echo 'Error: no such scenario'; exit 2", "sh"};
  try {
    iterate_oracle(r);
    FAIL() << "expected RuntimeFailure";
  } catch (const RuntimeFailure& e) {
    EXPECT_NE(std::string(e.what()).find("oracle iteration 0 failed (exit 2: Error: no such scenario); log "), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace trajfuse::sim
