#pragma once
// A scenario: which road network and traffic SUMO runs, which stressors are
// injected, what perception noise the predictors see, and whether there is an
// ego. Read strictly from YAML (scenarios/*.yaml, docs/scenarios.md); the
// defaults of each built-in family are defined here once and
// scenarios/<family>.yaml spells them out again (a test checks both agree).
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "formats/windows.hpp"

namespace YAML {
class Node;
}

namespace trajfuse::sim {

enum class Family { kHighway, kStopAndGo, kOnrampMerge, kUrbanGrid, kCurves, kRoundabout, kSumo };
inline constexpr Family kBuiltinFamilies[] = {Family::kHighway,   Family::kStopAndGo, Family::kOnrampMerge,
                                              Family::kUrbanGrid, Family::kCurves,    Family::kRoundabout};
std::string family_name(Family f);
// Throws InputError for an unknown name.
Family family_from_name(const std::string& name);

// ---- Roads of the built-in families (key `road:`) --------------------------

struct HighwayRoad {
  double length = 3000.0;      // m
  int lanes = 3;
  double speed_limit = 33.33;  // m/s (120 km/h)
};

// A straight road whose lanes narrow at a bottleneck: queues and shock waves.
struct StopAndGoRoad {
  double length = 2500.0;
  int lanes = 2;
  double speed_limit = 27.78;
  double bottleneck_start = 1500.0;  // m from the entry
  double bottleneck_length = 300.0;
  int bottleneck_lanes = 1;
  double bottleneck_speed = 13.89;
};

// Main road, an acceleration lane where the on-ramp joins, then the main road again.
struct OnrampMergeRoad {
  double upstream_length = 800.0;
  double merge_length = 250.0;  // m of acceleration lane
  double downstream_length = 800.0;
  int lanes = 2;                // main-road lanes
  double speed_limit = 30.56;   // m/s (110 km/h)
  double ramp_length = 250.0;
  double ramp_angle = 8.0;      // degrees between ramp and main road
  double ramp_speed = 16.67;    // m/s (60 km/h)
  double ramp_share = 0.3;      // share of the demand entering from the ramp
};

// Signalised grid: rows x cols junctions, an arm leaving every border junction.
struct UrbanGridRoad {
  int rows = 3;
  int cols = 3;
  double block_length = 150.0;  // m between junctions
  double arm_length = 120.0;    // m of the border arms
  int lanes = 1;                // per direction
  double speed_limit = 13.89;   // m/s (50 km/h)
  int green_time = 25;          // s of green per phase (netconvert --tls.green.time)
  int yellow_time = 3;          // s
};

// A winding road: for every radius one left and one right bend, straights between.
struct CurvesRoad {
  std::vector<double> radii = {60.0, 100.0, 150.0, 250.0};  // m
  double bend_angle = 90.0;       // degrees turned in each bend
  double straight_length = 150.0;
  int lanes = 1;
  double speed_limit = 22.22;     // m/s on straights (80 km/h)
  double lateral_accel = 2.0;     // m/s^2: a bend's limit is min(speed_limit, sqrt(a R))
  double shape_step = 4.0;        // m between the shape points of a bend
};

struct RoundaboutRoad {
  int arms = 4;
  double radius = 25.0;       // m, ring centreline
  double arm_length = 200.0;
  int ring_lanes = 1;
  double ring_speed = 8.33;   // m/s
  double arm_speed = 13.89;
  double shape_step = 3.0;    // m between the shape points of the ring
};

// An existing SUMO scenario, run unchanged (key `sumo:`). Either `config`
// (.sumocfg) or `net` plus optional `routes` and `additional`. Paths are
// relative to the scenario file.
struct ExternalScenario {
  std::string config;
  std::string net;
  std::vector<std::string> routes;
  std::vector<std::string> additional;
  // s; unset: configs/sim.yaml's (0.1 s). The harness always sets SUMO's step
  // (a .sumocfg often leaves SUMO's 1 s default, too coarse for 2 Hz).
  std::optional<double> step_length;
  std::vector<std::string> args;      // extra sumo options, passed as given
};

using Road = std::variant<HighwayRoad, StopAndGoRoad, OnrampMergeRoad, UrbanGridRoad, CurvesRoad,
                          RoundaboutRoad, ExternalScenario>;

// ---- Traffic of the built-in families (key `traffic:`) ---------------------

struct VehicleClass {
  double length = 4.5;
  double width = 1.8;
  double accel = 2.6;            // m/s^2
  double decel = 4.5;            // comfortable braking
  double emergency_decel = 9.0;  // the hardest braking the model allows
  double max_speed = 50.0;       // m/s
  double min_gap = 2.5;          // m standstill gap
};

struct Traffic {
  double demand = 3000.0;   // vehicles per hour entering the network
  double truck_share = 0.1;
  double speed_dev = 0.1;   // spread of desired speeds around the limit (SUMO speedDev)
  VehicleClass car;
  VehicleClass truck{12.0, 2.5, 1.3, 4.0, 7.0, 25.0, 3.0};
};

// ---- Stressors (key `stressors:`) -----------------------------------------

struct Range {
  double lo = 0.0;
  double hi = 0.0;
};

// Every event rate is per vehicle-hour; each event picks one vehicle among
// the eligible ones uniformly with the scenario seed. `vehicle_share` is the
// share of vehicles that may ever be picked (chosen by the seed).
struct HardBraking {
  double rate = 0.0;
  double vehicle_share = 1.0;
  Range decel{4.0, 8.0};     // m/s^2, drawn uniformly; at most 8
  Range duration{1.0, 3.0};  // s
  double min_speed = 8.0;    // m/s, only vehicles at least this fast
};

struct AccelerationBursts {
  double rate = 0.0;
  double vehicle_share = 1.0;
  Range accel{2.0, 3.5};
  Range duration{2.0, 4.0};
  double min_gap_ahead = 40.0;  // m of free road ahead
};

struct CutIns {
  double rate = 0.0;
  double vehicle_share = 1.0;
  Range gap_behind{3.0, 20.0};  // m to the vehicle that gets cut off
  double min_speed = 5.0;
  double duration = 3.0;        // s the forced lane change may take
};

struct RightOfWayViolations {
  double rate = 0.0;
  double vehicle_share = 1.0;
  double approach_distance = 30.0;  // m before the junction
  double duration = 8.0;            // s the vehicle ignores right of way and signals
};

// Driver imperfection (Krauss sigma) and reaction time; unset keeps SUMO's own.
struct DriverImperfection {
  std::optional<double> sigma;
  std::optional<double> tau;
};

// A share of vehicles with assertive lane-changing parameters. In an existing
// SUMO scenario they are set per vehicle at departure, where SUMO cannot
// change lc_impatience (it applies to built-in families only).
struct AssertiveLaneChanges {
  double share = 0.0;
  double lc_assertive = 3.0;
  double lc_speed_gain = 3.0;
  double lc_cooperative = 0.2;
  double lc_impatience = 0.8;
  double min_gap = 1.0;
};

// A scripted event aimed at the ego (closed loop, docs/scenarios.md
// "Conflict scenarios"): the harness adds the intruding vehicle itself, so
// the conflict happens on every seed. Needs an ego.
struct EgoEvent {
  std::string kind = "cut_in";  // cut_in | pull_out | red_light_runner | turn_across | ramp_merge
  double at = 10.0;             // s after the ego entered the network (earliest start)
  // cut_in: an intruder enters the lane beside the ego (`side`: left or
  // right, the other one if that does not exist) `behind` m behind it,
  // overtakes `speed_delta` m/s faster, and when its rear is `gap` m ahead of
  // the ego's front changes into the ego's lane over `lane_change_duration`
  // s at the ego's speed plus `cut_speed_delta`; `brake_delay` s after that
  // it brakes at `brake_decel` m/s^2 (0 = never) for `brake_duration` s.
  std::string side = "left";
  double behind = 15.0;
  double speed_delta = 4.0;
  double gap = 4.0;
  double lane_change_duration = 1.5;
  double cut_speed_delta = 0.0;
  double brake_decel = 0.0;
  double brake_delay = 0.0;
  double brake_duration = 3.0;
  // A gentle first stage (0 = none, as before): the intruder brakes at
  // `pre_brake_decel` for `pre_brake_duration` s before `brake_decel`, so the
  // regime shows in its history before the hard braking (docs/stress.md).
  double pre_brake_decel = 0.0;
  double pre_brake_duration = 0.0;
  // Free road for the approach (false = no check, as before): the intruder
  // is added only once nothing stands in its way: no vehicle beside its
  // insertion point, none ahead in the approach lane that it would catch
  // before its cut-in, and room in the ego's lane (30 m beyond `gap`); until
  // then the event waits. Without it a slower car in the approach lane holds
  // the intruder back until its approach times out, so whether the conflict
  // happens at all is decided by the seed's traffic, not by the difficulty
  // (docs/stress.md "Why the curves were flat").
  bool free_approach = false;
  // pull_out: a car is added standing in the lane beside the ego (`side`),
  // its rear `ahead` m ahead of the ego's front; it accelerates at
  // `pull_accel` m/s^2 along its lane (up to the lane's limit) and, once the
  // faster ego has closed to `gap` m, changes into the ego's lane over
  // `lane_change_duration` s, still accelerating. Its standstill and
  // acceleration are in its history before it enters the ego's lane.
  double ahead = 40.0;
  double pull_accel = 2.0;
  // red_light_runner: once the ego is `trigger_distance` m from the end of
  // its lane and has green, a vehicle is added on `route` (first edge: the
  // crossing approach), placed to reach the end of that edge when the ego
  // reaches the end of its lane, and ignores its red light and right of way.
  // Its two difficulty keys: `runner_speed` (m/s; 0 = the approach's limit)
  // and `arrival_offset` (s the runner reaches the end of its approach after
  // the ego reaches the end of its lane; 0 = together, the hardest timing).
  std::vector<std::string> route;
  double trigger_distance = 60.0;
  double runner_speed = 0.0;
  double arrival_offset = 0.0;
  // `runner_accel` (m/s^2, 0 = none, as before): the runner reaches the end
  // of its approach at the same moment and speed, but accelerating at this
  // rate from a lower speed (from standstill if it must), so that its
  // acceleration is in its history before the conflict (docs/stress.md).
  double runner_accel = 0.0;
  // turn_across (docs/scenarios.md): triggered as red_light_runner, a car
  // is added on `route` (first edge: the ego's oncoming approach, second:
  // the edge it turns into across the ego's lane), placed to reach the end
  // of its approach `arrival_offset` s after the ego reaches the end of its
  // lane, slowing at 2 m/s^2 from the street's speed to `turn_speed` m/s,
  // and turns through the junction at that speed ignoring right of way.
  double turn_speed = 5.0;
  // ramp_merge: once the ego is `trigger_distance` m from the end of its
  // lane and its next edge is `route`'s second (the acceleration lane's
  // edge), a car is added on `route` (first edge: the ramp), placed to
  // reach the end of the ramp at `merge_speed` m/s `arrival_offset` s after
  // the ego reaches the end of its lane, accelerating at `merge_accel`
  // m/s^2 all along (up to the main road's limit). On the acceleration lane
  // it drifts into the ego's lane, scripted, over `lane_change_duration` s
  // at a constant lateral acceleration for the first half and the same
  // deceleration for the second, timed so that its centre crosses the lane
  // line when its rear is `gap` m ahead of the ego's front (at the ego's
  // speed when the drift is scheduled), still accelerating.
  double merge_speed = 10.0;
  double merge_accel = 1.5;
};

struct Stressors {
  DriverImperfection drivers;
  AssertiveLaneChanges assertive_lane_changes;
  HardBraking hard_braking;
  AccelerationBursts acceleration_bursts;
  CutIns cut_ins;
  RightOfWayViolations right_of_way_violations;
  std::vector<EgoEvent> ego_events;  // closed-loop conflict scenarios; empty elsewhere
};

struct Collisions {
  std::string action = "warn";  // SUMO --collision.action: none|warn|teleport|remove
  bool check_junctions = true;  // SUMO --collision.check-junctions
  double time_to_teleport = 300.0;  // s stuck before SUMO teleports a vehicle (-1: never)
};

// A scripted speed for the ego (ego.speed_profile, sim/ego_speed_profile.hpp):
// phases one after another, each ramping to a target speed and holding it, so
// the vehicles queued behind it react to what it will do next. Drawn with
// the run seed.
struct EgoSpeedProfile {
  Range speed{5.0, 25.0};   // m/s, target of a moving phase, uniform
  double stop_share = 0.2;  // share of phases whose target is a standstill
  Range accel{1.0, 2.5};    // m/s^2, ramp of a phase that speeds up
  Range decel{1.0, 7.0};    // m/s^2, ramp of a phase that slows down
  Range hold{1.0, 6.0};     // s the target is held once reached
};

// The vehicle whose future is every sample's ego_future. With `depart` it is
// inserted by the harness on `route` (default: the family's main route);
// without, it names a vehicle the scenario itself already has.
struct Ego {
  std::string id;
  std::optional<double> depart;
  std::vector<std::string> route;
  std::string type;  // default: the family's car type (built-in) or SUMO's default
  std::optional<EgoSpeedProfile> speed_profile;  // unset: SUMO drives the ego
  // m: `trajfuse simulate` writes only samples of targets this close to the
  // ego (centre to centre at the sample's time; the ego's own left out).
  // Unset: every sample.
  std::optional<double> sample_radius;
};

struct Scenario {
  std::string name;
  Family family = Family::kHighway;
  std::string description;
  double duration = 300.0;  // s recorded
  double warmup = 60.0;     // s simulated before recording starts
  Road road = HighwayRoad{};
  Traffic traffic;
  Stressors stressors;
  PerceptionConfig perception;
  Collisions collisions;
  std::optional<Ego> ego;

  std::string file;      // where it was read from ("" for built-in defaults)
  std::string base_dir;  // folder relative paths are resolved against
};

// The defaults of a built-in family, as scenarios/<family>.yaml states them.
Scenario default_scenario(Family family);

// Reads a scenario YAML. Unknown keys, wrong types and out-of-range values are
// InputErrors naming file, line and key path; referenced files must exist.
Scenario load_scenario(const std::string& path);
Scenario scenario_from_yaml(const std::string& text, const std::string& name,
                            const std::string& base_dir);
// The same from an already parsed document (scenario overrides patch it first).
Scenario scenario_from_node(const YAML::Node& node, const std::string& name, const std::string& base_dir);

// An existing SUMO scenario given on the command line.
Scenario external_scenario(const std::string& name, ExternalScenario files);

// The fully resolved scenario (every key, defaults included) in the YAML's
// nesting: for manifests, hashing and the defaults test.
nlohmann::ordered_json scenario_to_json(const Scenario& s);

// Throws InputError naming `where` and the key path of a bad value.
void validate_scenario(const Scenario& s, const std::string& where);

// `path` as given when absolute, else relative to `base_dir` (the folder of
// the scenario file).
std::string resolve_path(const std::string& base_dir, const std::string& path);

}  // namespace trajfuse::sim
