#pragma once
// Hand-built closed-loop run folders, file for file as the contract lays
// them out (docs/closed_loop.md, "Run folder"), so that the study's
// aggregation and report are tested without SUMO and with known numbers.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/support/test_support.hpp"

namespace trajfuse::sim::test {

struct FakeTick {
  double t;
  std::string ego, other;
  int predicted_step, true_step;
  bool warning;
};

struct FakeCollision {
  double t;
  std::string collider, victim;
  bool involves_ego;
};

// A point of tracks.csv.
struct FakeTrackPoint {
  std::string agent;
  double t, x, y, heading;
};

struct FakeRun {
  std::string scenario = "conflict_test";
  std::string variant = "cv";
  std::uint64_t seed = 1;
  int egos = 1;
  double distance_m = 1000.0;
  double time_s = 60.0;
  int collisions = 0;
  int collisions_all = 0;
  int hard_brakes = 0;
  double progress_m = 1000.0;
  nlohmann::json min_ttc = nullptr, max_drac = nullptr, min_pet = nullptr;
  int ticks = 120;
  std::vector<std::string> ego_ids = {"ego"};
  std::vector<FakeTick> tick_rows;
  std::vector<FakeCollision> collision_rows;
  std::vector<FakeTrackPoint> track_points;
  bool manifest = true;
};

inline std::string run_dir(const std::string& root, const FakeRun& r) {
  return root + "/runs/" + r.scenario + "/" + r.variant + "/seed-" + std::to_string(r.seed);
}

// Writes the run folder under root/runs/<scenario>/<variant>/seed-<n>; returns it.
inline std::string write_fake_run(const std::string& root, const FakeRun& r) {
  using trajfuse::test::write_file;
  const std::string dir = run_dir(root, r);
  std::filesystem::create_directories(dir + "/inputs");
  nlohmann::json m = {{"format", "trajfuse.closed_loop_metrics/1"},
                      {"scenario", r.scenario},
                      {"seed", r.seed},
                      {"variant", r.variant},
                      {"egos", r.egos},
                      {"ego_distance_m", r.distance_m},
                      {"ego_time_s", r.time_s},
                      {"collisions", r.collisions},
                      {"collisions_all", r.collisions_all},
                      {"hard_brakes", r.hard_brakes},
                      {"progress_m", r.progress_m},
                      {"min_ttc", r.min_ttc},
                      {"max_drac", r.max_drac},
                      {"min_pet", r.min_pet},
                      {"ticks", r.ticks},
                      {"predicted_agents", {{"full", 100}, {"ekf_short", 5}, {"cv_short", 2}, {"standstill", 1}}},
                      {"warnings", nlohmann::json::object()},
                      {"tick_cost_us", nullptr}};
  write_file(dir + "/metrics.json", m.dump(2));
  std::string ego = "t,ego,x,y,heading,speed,accel,commanded_speed,nominal_accel,chosen_accel,warning,signal_stop\n";
  for (const auto& id : r.ego_ids) ego += "0," + id + ",0,0,0,10,0,10,0,0,0,0\n";
  write_file(dir + "/ego.csv", ego);
  std::string ticks = "t,ego,other,distance,predicted_step,true_step,warning\n";
  for (const auto& t : r.tick_rows) {
    ticks += std::to_string(t.t) + "," + t.ego + "," + t.other + ",12.5," + std::to_string(t.predicted_step) + "," +
             std::to_string(t.true_step) + "," + (t.warning ? "1" : "0") + "\n";
  }
  write_file(dir + "/ticks.csv", ticks);
  std::string col = "t,collider,victim,type,lane,pos,involves_ego\n";
  for (const auto& c : r.collision_rows) {
    col += std::to_string(c.t) + "," + c.collider + "," + c.victim + ",collision,E0_0,100.5," +
           (c.involves_ego ? "1" : "0") + "\n";
  }
  write_file(dir + "/collisions.csv", col);
  std::string tracks = "source,scene,agent,t,x,y,heading,speed,accel,length,width,type,lane,edge\n";
  for (const auto& p : r.track_points) {
    tracks += "sumo," + r.scenario + "-" + std::to_string(r.seed) + "," + p.agent + "," + std::to_string(p.t) + "," +
              std::to_string(p.x) + "," + std::to_string(p.y) + "," + std::to_string(p.heading) +
              ",10,0,4.5,1.8,car,E0_0,E0\n";
  }
  write_file(dir + "/tracks.csv", tracks);
  if (r.manifest) {
    nlohmann::json man = {{"format", "trajfuse.closed_loop_run/1"},
                          {"scenario", r.scenario},
                          {"seed", r.seed},
                          {"variant", r.variant},
                          {"provenance", nlohmann::json::object()},
                          {"config_hash", "x"},
                          {"sumo_version", "SUMO 1.15.0"},
                          {"sumo_inputs", nlohmann::json::array()},
                          {"files", {"metrics.json", "ego.csv", "ticks.csv", "tracks.csv", "collisions.csv"}}};
    write_file(dir + "/manifest.json", man.dump(2));
  }
  return dir;
}

}  // namespace trajfuse::sim::test
