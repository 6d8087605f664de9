// Track continuity: a vehicle SUMO teleports does not get one track with a
// jump in it but a new track "<id>~1" after the gap, and no sample spans it.
#include <gtest/gtest.h>

#include "formats/tracks_csv.hpp"
#include "predictor/sample.hpp"
#include "tests/support/sim_test_support.hpp"

namespace trajfuse::sim {
namespace {

using namespace test;

TEST(SimulateTracks, ATeleportedVehicleContinuesOnANewTrack) {
  TempDir dir;
  make_network(dir, "jam",
               "<node id=\"a\" x=\"0\" y=\"0\"/><node id=\"b\" x=\"500\" y=\"0\"/><node id=\"c\" x=\"1500\" y=\"0\"/>\n",
               "<edge id=\"first\" from=\"a\" to=\"b\" speed=\"15\"/><edge id=\"second\" from=\"b\" to=\"c\" speed=\"15\"/>\n");
  // `block` parks on the single lane; `stuck` waits behind it until SUMO
  // teleports it (after 10 s of standing) onto the next edge.
  write_file(dir.file("jam.rou.xml"), R"(<routes>
  <vehicle id="block" depart="0" departPos="10" departSpeed="0">
    <route edges="first"/><stop lane="first_0" endPos="300" duration="1000"/>
  </vehicle>
  <vehicle id="stuck" depart="5" departPos="10" departSpeed="0"><route edges="first second"/></vehicle>
</routes>
)");
  write_file(dir.file("jam.yaml"), R"(family: sumo
duration: 120
warmup: 0
sumo: {net: jam.net.xml, routes: [jam.rou.xml]}
collisions: {time_to_teleport: 10}
)");
  TempDir out;
  const auto r = simulate("--scenario " + dir.file("jam.yaml") + " --seed 1 --out " + out.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GE(manifest(out)["events"]["teleports"].get<int>(), 1);

  const TrackSet tracks = read_tracks_csv(out.file("tracks.csv"));
  const Track *before = nullptr, *after = nullptr;
  for (const auto& tr : tracks) {
    if (tr.agent == "stuck") before = &tr;
    if (tr.agent == "stuck~1") after = &tr;
  }
  ASSERT_NE(before, nullptr);
  ASSERT_NE(after, nullptr);
  EXPECT_LT(before->points.back().x, 300.0);   // waiting behind the parked vehicle
  EXPECT_EQ(after->points.front().edge, "second");  // reappears beyond it
  EXPECT_GT(after->points.front().t_ms, before->points.back().t_ms);
  for (const auto* tr : {before, after}) {
    for (std::size_t i = 1; i < tr->points.size(); ++i) {
      EXPECT_EQ(tr->points[i].t_ms - tr->points[i - 1].t_ms, 500) << tr->agent;
    }
  }
  for (const auto& s : read_samples(out.file("samples.jsonl"))) {
    for (std::size_t k = 1; k < s.history.size(); ++k) {
      EXPECT_LT((s.history[k] - s.history[k - 1]).norm(), 10.0) << s.id << " spans a jump";
    }
  }
}

}  // namespace
}  // namespace trajfuse::sim
