// The recorder's pieces as trajfuse live reads them (no SUMO: states are
// handed in): a vehicle that teleports or vanishes for a tick starts a new
// piece, never stitched into its old history; the live mode keeps only the
// last points and frees a vehicle that left.
#include <gtest/gtest.h>

#include "sim/recorder.hpp"

namespace trajfuse::sim {
namespace {

constexpr std::int64_t kTick = 500;

VehicleState state(const std::string& id, double x) {
  VehicleState s;
  s.id = id;
  s.front_x = x;
  s.front_y = 0.0;
  s.angle = 90.0;  // east
  s.speed = 10.0;
  s.lane = "road_0";
  return s;
}

VehicleInfo info(const std::string&) { return {"car", 4.0, 2.0}; }

void record(Recorder& r, int tick, const std::vector<std::string>& ids) {
  std::vector<VehicleState> states;
  for (const auto& id : ids) states.push_back(state(id, 5.0 * tick));
  r.record_states(tick * kTick, states, info);
}

TEST(RecorderLive, ATeleportStartsANewPieceWithOnlyTheNewPoints) {
  Recorder r("sumo", "s/1", kTick);
  for (int k = 0; k < 4; ++k) record(r, k, {"a"});
  r.mark_gap("a");  // SUMO's starting-teleport list named it
  for (int k = 4; k < 11; ++k) record(r, k, {"a"});
  const Track* t = r.current_track("a");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->agent, "a~1");
  ASSERT_EQ(t->points.size(), 7u);
  EXPECT_EQ(t->points.front().t_ms, 4 * kTick);
  // The centre is half a length behind the front bumper, heading east.
  EXPECT_DOUBLE_EQ(t->points.back().x, 50.0 - 2.0);
}

TEST(RecorderLive, AVehicleMissingForATickStartsANewPiece) {
  Recorder r("sumo", "s/1", kTick);
  for (int k = 0; k < 4; ++k) record(r, k, {"b", "c"});
  record(r, 4, {"c"});  // b is not on the road at this tick
  for (int k = 5; k < 13; ++k) record(r, k, {"b", "c"});
  EXPECT_EQ(r.current_track("b")->agent, "b~1");
  EXPECT_EQ(r.current_track("b")->points.front().t_ms, 5 * kTick);
  EXPECT_EQ(r.current_track("c")->agent, "c");
  EXPECT_EQ(r.current_track("c")->points.size(), 13u);
}

TEST(RecorderLive, LiveModeKeepsTheLastPointsAndFreesVehiclesThatLeft) {
  Recorder r("sumo", "s/1", kTick);
  r.keep_last(9);
  for (int k = 0; k < 20; ++k) record(r, k, {"d"});
  const Track* t = r.current_track("d");
  ASSERT_EQ(t->points.size(), 9u);
  EXPECT_EQ(t->points.front().t_ms, 11 * kTick);
  EXPECT_EQ(t->points.back().t_ms, 19 * kTick);
  r.drop("d");
  EXPECT_TRUE(r.current_track("d")->points.empty());
  // Should the id come back, it is a new piece, not the old history.
  record(r, 20, {"d"});
  EXPECT_EQ(r.current_track("d")->agent, "d~1");
  EXPECT_EQ(r.current_track("d")->points.size(), 1u);
}

}  // namespace
}  // namespace trajfuse::sim
