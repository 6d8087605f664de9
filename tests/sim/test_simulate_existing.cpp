// Existing SUMO scenarios: a .sumocfg run unchanged, the same wrapped by a
// scenario YAML that adds stressors, perception noise and an ego; and the
// built-in noisy variant. Noise reaches the histories only: futures stay the
// recorded truth, bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "formats/tracks_csv.hpp"
#include "predictor/sample.hpp"
#include "tests/support/sim_test_support.hpp"

namespace trajfuse::sim {
namespace {

using namespace test;

// A 2 km two-lane road with a steady flow, as a complete .sumocfg.
std::string make_sumocfg(const TempDir& dir) {
  make_network(dir, "road", "<node id=\"a\" x=\"0\" y=\"0\"/><node id=\"b\" x=\"2000\" y=\"0\"/>\n",
               "<edge id=\"road\" from=\"a\" to=\"b\" numLanes=\"2\" speed=\"25\"/>\n");
  write_file(dir.file("road.rou.xml"), R"(<routes>
  <vType id="car" length="4.5" sigma="0.3"/>
  <flow id="f" type="car" begin="0" end="1000" vehsPerHour="1800" from="road" to="road" departLane="random" departSpeed="max"/>
</routes>
)");
  write_file(dir.file("road.sumocfg"), R"(<configuration>
  <input><net-file value="road.net.xml"/><route-files value="road.rou.xml"/></input>
  <time><begin value="0"/></time>
</configuration>
)");
  return dir.file("road.sumocfg");
}

// Positions of every track point by (agent, t in ms).
std::map<std::pair<std::string, std::int64_t>, Point2> truth_of(const std::string& tracks_csv) {
  std::map<std::pair<std::string, std::int64_t>, Point2> truth;
  for (const auto& tr : read_tracks_csv(tracks_csv)) {
    for (const auto& p : tr.points) truth[{tr.agent, p.t_ms}] = Point2(p.x, p.y);
  }
  return truth;
}

std::int64_t ms(double t) { return std::llround(t * 1000.0); }

struct Residuals {
  double sd = 0.0;
  std::size_t futures_checked = 0;
};

// History residuals against the truth (their s.d.), and that every future
// point equals the truth exactly.
Residuals check_against_truth(const TempDir& out) {
  const auto truth = truth_of(out.file("tracks.csv"));
  Residuals res;
  double sum2 = 0;
  std::size_t n = 0;
  for (const auto& s : read_samples(out.file("samples.jsonl"))) {
    const std::int64_t now = ms(s.t);
    for (std::size_t k = 0; k < s.future.size(); ++k) {
      const Point2& y = truth.at({s.agent, now + 500 * static_cast<std::int64_t>(k + 1)});
      EXPECT_EQ(s.future[k], y) << s.id;
      ++res.futures_checked;
    }
    const Point2 e = s.history.back() - truth.at({s.agent, now});
    sum2 += e.squaredNorm();
    n += 2;
  }
  res.sd = n ? std::sqrt(sum2 / static_cast<double>(n)) : 0.0;
  return res;
}

TEST(SimulateExisting, ASumocfgRunsUnchangedWithExactHistories) {
  TempDir dir, out;
  const std::string cfg = make_sumocfg(dir);
  const auto r = simulate("--sumocfg " + cfg + " --seed 3 --duration 60 --out " + out.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m = manifest(out);
  EXPECT_EQ(m["scenario"]["name"], "road");
  EXPECT_EQ(m["scenario"]["family"], "sumo");
  EXPECT_EQ(m["sumo"]["inputs"]["config"]["file"], "road.sumocfg");
  EXPECT_EQ(m["events"]["stressors"]["hard_braking"], 0);
  EXPECT_GT(m["counts"]["samples"].get<int>(), 100);
  const auto res = check_against_truth(out);
  EXPECT_GT(res.futures_checked, 0u);
  EXPECT_EQ(res.sd, 0.0);
}

TEST(SimulateExisting, AWrapperAddsStressorsNoiseAndAnEgo) {
  TempDir dir, out;
  make_sumocfg(dir);
  write_file(dir.file("wrapped.yaml"), R"(name: wrapped_road
family: sumo
duration: 90
warmup: 20
sumo:
  config: road.sumocfg
stressors:
  drivers: {sigma: 0.8}
  assertive_lane_changes: {share: 0.5}
  hard_braking: {rate: 60, decel: [5, 7], duration: 2}
  cut_ins: {rate: 60}
perception:
  position_sigma: 0.3
ego:
  id: ego
  depart: 25
  route: [road]
)");
  const auto r = simulate("--scenario " + dir.file("wrapped.yaml") + " --seed 4 --out " + out.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m = manifest(out);
  EXPECT_EQ(m["scenario"]["name"], "wrapped_road");
  EXPECT_GT(m["events"]["stressors"]["hard_braking"].get<int>(), 0);
  EXPECT_GT(m["events"]["stressors"]["cut_ins"].get<int>(), 0);
  EXPECT_GT(m["events"]["stressors"]["vehicles_with_driver_parameters"].get<int>(), 0);
  EXPECT_EQ(m["ego"]["id"], "ego");
  EXPECT_EQ(m["ego"]["seen"], true);

  // ego_future: the ego's own recorded future at the sample's times.
  const auto truth = truth_of(out.file("tracks.csv"));
  int with_ego = 0;
  for (const auto& s : read_samples(out.file("samples.jsonl"))) {
    if (!s.ego_future) continue;
    ++with_ego;
    ASSERT_EQ(s.ego_future->size(), 6u);
    EXPECT_EQ((*s.ego_future)[5], truth.at({"ego", ms(s.t) + 3000})) << s.id;
  }
  EXPECT_GT(with_ego, 100);

  const auto res = check_against_truth(out);
  EXPECT_GT(res.futures_checked, 0u);
  EXPECT_NEAR(res.sd, 0.3, 0.3 * 0.15);
}

TEST(SimulateExisting, TheNoisyHighwayVariantHasAboutTwentyCentimetresOfNoise) {
  TempDir out;
  const auto r = simulate("--scenario " + scenario_file("highway_noisy") + " --seed 2 --warmup 30 --duration 30 --out " +
                          out.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto res = check_against_truth(out);
  EXPECT_GT(res.futures_checked, 1000u);
  EXPECT_NEAR(res.sd, 0.2, 0.2 * 0.1);
}

// Issue 19: `--quiet` lets nothing through to stdout, not even what a
// scenario's own config asks SUMO to report. This config turns on SUMO's
// verbose loading messages, its end-of-run statistics and rerouting (whose
// router prints "DijkstraRouter answered ..." when the simulation closes);
// all of it must land in the run's sumo.log (sim/session.cpp captures the
// start and the close of libsumo), none on stdout or stderr.
TEST(SimulateExisting, QuietKeepsSumosReportsAndRouterStatisticsOutOfStdout) {
  TempDir dir, out;
  make_sumocfg(dir);
  write_file(dir.file("chatty.sumocfg"), R"(<configuration>
  <input><net-file value="road.net.xml"/><route-files value="road.rou.xml"/></input>
  <routing><device.rerouting.probability value="1"/><device.rerouting.period value="5"/></routing>
  <report><verbose value="true"/><duration-log.statistics value="true"/></report>
</configuration>
)");
  const auto r = simulate("--sumocfg " + dir.file("chatty.sumocfg") + " --seed 3 --duration 30 --out " + out.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "") << "stdout of simulate --quiet";
  EXPECT_EQ(r.err, "") << "stderr of simulate --quiet";
  // The reports were made (so the test can fail), and went to the log.
  const std::string log = read_file(out.file("sumo.log"));
  EXPECT_NE(log.find("DijkstraRouter answered"), std::string::npos) << log;
  EXPECT_NE(log.find("Statistics"), std::string::npos) << log;

  // A shipped scenario, the same.
  TempDir shipped;
  const auto h = simulate("--scenario " + scenario_file("highway") + " --seed 1 --warmup 10 --duration 10 --out " +
                          shipped.path().string());
  ASSERT_EQ(h.exit_code, 0) << h.err;
  EXPECT_EQ(h.out, "") << "stdout of simulate --quiet";
}

}  // namespace
}  // namespace trajfuse::sim
