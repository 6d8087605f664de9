#pragma once
// Writes nuScenes tables in the devkit's exact layout (<dataroot>/<version>/
// <table>.json, records keyed by 32-hex tokens, prev/next chains, key-frame
// and sweep sample_data on several channels) from a small description, so
// tests and benchmarks can build datasets whose sample counts are derived by
// hand. Tokens are the first 32 hex digits of SHA-256 of a readable name.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace trajfuse::test {

std::string nu_token(const std::string& name);

struct NuAgentFrame {
  int frame = 0;           // key frame index in the scene
  double x = 0, y = 0, yaw = 0;
  std::string attribute;   // attribute name, "" for none
};

struct NuAgent {
  std::string name;        // instance name (token: instance_token(scene, name))
  std::string category;    // e.g. "vehicle.car"
  double width = 1.9, length = 4.6, height = 1.6;
  std::vector<NuAgentFrame> frames;  // ascending; a skipped frame is a gap in the chain
};

struct NuSceneSpec {
  std::string name;        // "scene-0061"
  int frames = 0;          // key frames
  std::function<void(int frame, double& x, double& y, double& yaw)> ego;  // ego pose at a key frame
  std::vector<NuAgent> agents;
};

struct NuScenesFixture {
  std::vector<NuSceneSpec> scenes;
  // Writes the 11 tables (and visibility, map) under dataroot/version.
  void write(const std::string& dataroot, const std::string& version) const;
};

std::string instance_token(const std::string& scene, const std::string& agent);
std::string annotation_token(const std::string& scene, const std::string& agent, int frame);

// The hand-counted fixture of tests/formats/test_nuscenes_import.cpp (see there).
NuScenesFixture standard_nuscenes_fixture();
// A scaled one for benchmarks: `scenes` scenes of 40 key frames, `agents` vehicles each.
NuScenesFixture scaled_nuscenes_fixture(int scenes, int agents);

// Rewrites one table in place (the test's corruption of a valid dataset).
void edit_table(const std::string& version_dir, const std::string& table,
                const std::function<void(nlohmann::ordered_json&)>& edit);

}  // namespace trajfuse::test
