// nuScenes import on a fixture in the devkit's exact table layout
// (nuscenes_fixture.hpp). Expected counts are derived by hand from the
// fixture: a window needs 8 history + 6 future consecutive key frames, so a
// track of N frames gives max(0, N - 13) samples.
//
//   scene-0061 (mini_train, 24 key frames)
//     car_brake  vehicle.car, frames 0..23          24 - 13 = 11
//     truck_turn vehicle.truck, frames 2..19        18 - 13 =  5
//     parked     vehicle.car, vehicle.parked        dropped     0
//     bike       vehicle.bicycle                    dropped     0
//     walker     human.pedestrian.adult             dropped     0
//     gap_car    frames 0..14, 16..23 (no 15)       (15-13) + 0 = 2
//     pull_out   parked 0..9, moving 10..23         14 - 13 =  1
//     ego        24 frames, never a target                      0   -> 19
//   scene-0103 (mini_val, 16 frames): car_h 0..15 -> 3, bus_i 0..13 -> 1  -> 4
//   scene-0553 (mini_train, 10 frames): car_j -> 0
#include <gtest/gtest.h>

#include <set>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "formats/nuscenes_agents.hpp"
#include "formats/nuscenes_reader.hpp"
#include "formats/nuscenes_splits.hpp"
#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/sample.hpp"
#include "tests/formats/nuscenes_fixture.hpp"
#include "tests/support/test_support.hpp"

namespace trajfuse {
namespace {

using test::annotation_token;
using test::instance_token;

class NuScenesImport : public ::testing::Test {
 protected:
  void SetUp() override { test::standard_nuscenes_fixture().write(root(), "v1.0-mini"); }
  std::string root() const { return dir_.path().string(); }
  std::string version_dir() const { return dir_.file("v1.0-mini"); }
  test::CommandResult import(const std::string& split, const std::string& out_name = "samples.jsonl") const {
    return test::run_cli("import nuscenes --dataroot " + root() + " --version v1.0-mini --split " + split +
                         " --out " + dir_.file(out_name));
  }
  std::vector<Sample> imported(const std::string& split) const {
    const auto r = import(split);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return read_samples(dir_.file("samples.jsonl"));
  }
  test::TempDir dir_;
};

const Sample* find_sample(const std::vector<Sample>& samples, const std::string& id) {
  for (const auto& s : samples) {
    if (s.id == id) return &s;
  }
  return nullptr;
}

int count_agent(const std::vector<Sample>& samples, const std::string& agent) {
  int n = 0;
  for (const auto& s : samples) n += s.agent == agent ? 1 : 0;
  return n;
}

TEST_F(NuScenesImport, MiniTrainGivesTheHandCountedSamplesPerAgent) {
  const auto samples = imported("mini_train");
  EXPECT_EQ(samples.size(), 19U);
  EXPECT_EQ(count_agent(samples, instance_token("scene-0061", "car_brake")), 11);
  EXPECT_EQ(count_agent(samples, instance_token("scene-0061", "truck_turn")), 5);
  EXPECT_EQ(count_agent(samples, instance_token("scene-0061", "gap_car")), 2);
  EXPECT_EQ(count_agent(samples, instance_token("scene-0061", "pull_out")), 1);
  EXPECT_EQ(count_agent(samples, "ego"), 0);
  for (const auto& s : samples) {
    EXPECT_EQ(s.source, "nuscenes");
    EXPECT_EQ(s.scene, "scene-0061");
  }
}

// The same train-baseline, predict, train-fusion, fuse and evaluate commands run
// unchanged on imported samples (issue #9), and the report names the source.
TEST_F(NuScenesImport, TheWholeChainRunsOnImportedSamplesAndTheReportNamesTheSource) {
  ASSERT_EQ(import("mini_train", "train.jsonl").exit_code, 0);
  ASSERT_EQ(import("mini_val", "val.jsonl").exit_code, 0);
  const auto val = read_samples(dir_.file("val.jsonl"));
  ASSERT_FALSE(val.empty());
  std::set<std::string> scenes;
  std::size_t with_ego = 0;
  for (const auto& s : val) {
    scenes.insert(s.scene);
    with_ego += s.ego_future ? 1 : 0;
  }
  ASSERT_GT(with_ego, 0u);
  const auto f = [&](const char* name) { return dir_.file(name); };
  auto ok = [](const test::CommandResult& r) {
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0;
  };
  // No map in nuScenes samples here: the baseline learns from history and neighbours.
  ASSERT_TRUE(ok(test::run_cli("train-baseline --train " + f("train.jsonl") + " --heldout " + f("val.jsonl") +
                               " --epochs 2 --quiet --out " + f("cn.json"))));
  test::write_file(f("both.jsonl"), test::read_file(f("train.jsonl")) + test::read_file(f("val.jsonl")));
  ASSERT_TRUE(ok(test::run_cli("predict --predictor context_net --checkpoint " + f("cn.json") + " --samples " +
                               f("both.jsonl") + " --out " + f("base_both.jsonl"))));
  ASSERT_TRUE(ok(test::run_cli("predict --predictor context_net --checkpoint " + f("cn.json") + " --samples " +
                               f("val.jsonl") + " --out " + f("base_val.jsonl"))));
  ASSERT_TRUE(ok(test::run_cli("train-fusion --train " + f("train.jsonl") + " --heldout " + f("val.jsonl") +
                               " --baseline " + f("base_both.jsonl") + " --epochs 2 --quiet --out " + f("fusion.json"))));
  ASSERT_TRUE(ok(test::run_cli("fuse --model " + f("fusion.json") + " --samples " + f("val.jsonl") + " --baseline " +
                               f("base_val.jsonl") + " --out " + f("fused.jsonl"))));
  ASSERT_TRUE(ok(test::run_cli("evaluate --samples " + f("val.jsonl") + " --baseline " + f("base_val.jsonl") +
                               " --fused " + f("fused.jsonl") + " --out " + f("eval"))));
  const std::string md = test::read_file(f("eval/report.md"));
  const std::string expected = "- data: " + std::to_string(val.size()) + " samples from nuscenes (" +
                               std::to_string(scenes.size()) + (scenes.size() == 1 ? " scene)" : " scenes)");
  EXPECT_NE(md.find(expected), std::string::npos) << expected << "\n" << md.substr(0, 800);
  const auto metrics = read_json_file(f("eval/metrics.json"));
  EXPECT_EQ(metrics["sources"][0]["source"], "nuscenes");
  EXPECT_FALSE(metrics["warnings"].is_null());  // nuScenes samples carry the ego's future
}

TEST_F(NuScenesImport, MiniValAndAllSplitsCountTheirScenes) {
  EXPECT_EQ(imported("mini_val").size(), 4U);
  EXPECT_EQ(imported("all").size(), 23U);
}

TEST_F(NuScenesImport, ManifestReportsCountsAndDroppedAnnotations) {
  ASSERT_EQ(import("mini_train").exit_code, 0);
  const auto m = read_json_file(dir_.file("samples.jsonl.manifest.json"));
  EXPECT_EQ(m["format"], "trajfuse.import_manifest/1");
  EXPECT_EQ(m["samples"], "trajfuse.samples/1");
  EXPECT_EQ(m["split"]["scenes_listed"], 8);
  EXPECT_EQ(m["split"]["scenes_present"], 2);
  EXPECT_EQ(m["split"]["use"], "training");
  const auto& c = m["counts"];
  EXPECT_EQ(c["samples"], 19);
  EXPECT_EQ(c["keyframes"], 24 + 10);
  // 24 car_brake + 18 truck + 24 parked + 24 bike + 24 walker + 23 gap + 24 pull_out + 10 car_j
  EXPECT_EQ(c["annotations"], 171);
  EXPECT_EQ(c["vehicle_annotations"], 24 + 18 + 23 + 14 + 10);
  EXPECT_EQ(c["dropped"]["excluded_attribute"], 24 + 10);
  EXPECT_EQ(c["dropped"]["bicycle_or_motorcycle"], 24);
  EXPECT_EQ(c["dropped"]["not_vehicle"], 24);
  EXPECT_EQ(c["vehicle_instances"], 5);
  EXPECT_EQ(c["tracks"], 6);
  EXPECT_EQ(c["tracks_cut_at_gaps"], 1);
  EXPECT_FALSE(m["provenance"]["config_hash"].get<std::string>().empty());
}

TEST_F(NuScenesImport, IdsUseSceneInstanceTokenAndKeyFrameTime) {
  const auto samples = imported("mini_train");
  // First window of car_brake: "now" is key frame 7, t = 7 * 500 ms.
  const std::string car = instance_token("scene-0061", "car_brake");
  const Sample* s = find_sample(samples, "scene-0061/" + car + "/3500");
  ASSERT_NE(s, nullptr);
  EXPECT_DOUBLE_EQ(s->t, 3.5);
  // x = 50 + 12 t - t^2 at t = 0, 0.5, ..., 3.5 (history) and 4.0 .. 6.0 (future; stopped from 6 s).
  const double hist_x[8] = {50.0, 55.75, 61.0, 65.75, 70.0, 73.75, 77.0, 79.75};
  for (int k = 0; k < 8; ++k) {
    EXPECT_NEAR(s->history[static_cast<std::size_t>(k)].x(), hist_x[k], 1e-9) << k;
    EXPECT_NEAR(s->history[static_cast<std::size_t>(k)].y(), 23.5, 1e-9);
  }
  const double fut_x[6] = {82.0, 83.75, 85.0, 85.75, 86.0, 86.0};
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(s->future[static_cast<std::size_t>(k)].x(), fut_x[k], 1e-9) << k;
  EXPECT_EQ(s->regime, "decel");
}

TEST_F(NuScenesImport, EgoFutureComesFromTheLidarKeyFramePoses) {
  const auto samples = imported("mini_train");
  const Sample* s = find_sample(samples, "scene-0061/" + instance_token("scene-0061", "car_brake") + "/3500");
  ASSERT_NE(s, nullptr);
  ASSERT_TRUE(s->ego_future.has_value());
  ASSERT_EQ(s->ego_future->size(), 6U);
  // Ego at (100 + 5 k, 20); frames 8..13. The camera and sweep poses are 1000 m / 2000 m off.
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR((*s->ego_future)[static_cast<std::size_t>(k)].x(), 100.0 + 5.0 * (8 + k), 1e-9);
    EXPECT_NEAR((*s->ego_future)[static_cast<std::size_t>(k)].y(), 20.0, 1e-9);
  }
}

TEST_F(NuScenesImport, EgoIsANeighbourWithinTheRadius) {
  const auto samples = imported("mini_train");
  // At key frame 7 the ego is at (135, 20): gap_car at (91.5, 26.5) is 44.0 m away
  // (a neighbour, radius 50 m), car_brake at (79.75, 23.5) is 55.4 m away (not).
  auto has_ego = [](const Sample* s) {
    bool found = false;
    for (const auto& nb : s->neighbors) found = found || nb.id == "ego";
    return found;
  };
  const Sample* gap = find_sample(samples, "scene-0061/" + instance_token("scene-0061", "gap_car") + "/3500");
  const Sample* brake = find_sample(samples, "scene-0061/" + instance_token("scene-0061", "car_brake") + "/3500");
  ASSERT_NE(gap, nullptr);
  ASSERT_NE(brake, nullptr);
  EXPECT_TRUE(has_ego(gap));
  EXPECT_FALSE(has_ego(brake));
}

TEST_F(NuScenesImport, HeadingFromQuaternionAndSizeFromWidthLengthHeight) {
  const auto samples = imported("mini_train");
  // truck_turn's first window: now = frame 9, yaw = 0.4 * 4.5 = 1.8 rad; size [2.5, 8.0, 3.2].
  const Sample* s = find_sample(samples, "scene-0061/" + instance_token("scene-0061", "truck_turn") + "/4500");
  ASSERT_NE(s, nullptr);
  EXPECT_NEAR(s->heading, 1.8, 1e-6);
  EXPECT_DOUBLE_EQ(s->length, 8.0);
  EXPECT_DOUBLE_EQ(s->width, 2.5);
  EXPECT_EQ(s->regime, "left");
}

TEST_F(NuScenesImport, NoWindowSpansTheMissingKeyFrame) {
  const auto samples = imported("mini_train");
  const std::string gap = instance_token("scene-0061", "gap_car");
  // Frames 0..14: "now" at 7 and 8 only (future must end by frame 14).
  EXPECT_NE(find_sample(samples, "scene-0061/" + gap + "/3500"), nullptr);
  EXPECT_NE(find_sample(samples, "scene-0061/" + gap + "/4000"), nullptr);
  EXPECT_EQ(find_sample(samples, "scene-0061/" + gap + "/4500"), nullptr);
}

TEST_F(NuScenesImport, AVehicleBecomesAnAgentWhenItStopsBeingParked) {
  const auto samples = imported("mini_train");
  // pull_out moves from frame 10: its only window has now = 17.
  EXPECT_NE(find_sample(samples, "scene-0061/" + instance_token("scene-0061", "pull_out") + "/8500"), nullptr);
}

TEST_F(NuScenesImport, OutputIsByteIdenticalAcrossRuns) {
  ASSERT_EQ(import("all", "a.jsonl").exit_code, 0);
  ASSERT_EQ(import("all", "b.jsonl").exit_code, 0);
  EXPECT_EQ(test::read_file(dir_.file("a.jsonl")), test::read_file(dir_.file("b.jsonl")));
}

TEST_F(NuScenesImport, MissingTableIsAnErrorNamingIt) {
  std::filesystem::remove(version_dir() + "/ego_pose.json");
  const auto r = import("mini_train");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("table 'ego_pose' is missing"), std::string::npos) << r.err;
}

TEST_F(NuScenesImport, DanglingInstanceTokenNamesTableAndTokens) {
  const std::string ann = annotation_token("scene-0061", "car_brake", 3);
  const std::string bogus = test::nu_token("no such instance");
  test::edit_table(version_dir(), "sample_annotation", [&](nlohmann::ordered_json& t) {
    for (auto& r : t) {
      if (r["token"] == ann) r["instance_token"] = bogus;
    }
  });
  const auto r = import("mini_train");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("table 'sample_annotation', token " + ann), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(bogus), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not in table 'instance'"), std::string::npos) << r.err;
}

TEST_F(NuScenesImport, DanglingNextTokenNamesTheAnnotation) {
  const std::string ann = annotation_token("scene-0553", "car_j", 9);
  const std::string bogus = test::nu_token("nowhere");
  test::edit_table(version_dir(), "sample_annotation", [&](nlohmann::ordered_json& t) {
    for (auto& r : t) {
      if (r["token"] == ann) r["next"] = bogus;
    }
  });
  const auto r = import("all");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("token " + ann + ": field 'next' names " + bogus), std::string::npos) << r.err;
}

TEST_F(NuScenesImport, CycleInPrevNextIsAnError) {
  const std::string first = annotation_token("scene-0553", "car_j", 0);
  const std::string last = annotation_token("scene-0553", "car_j", 9);
  test::edit_table(version_dir(), "sample_annotation", [&](nlohmann::ordered_json& t) {
    for (auto& r : t) {
      if (r["token"] == first) r["prev"] = last;
      if (r["token"] == last) r["next"] = first;
    }
  });
  const auto r = import("all");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("table 'sample_annotation', token " + first), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cycle"), std::string::npos) << r.err;
}

TEST_F(NuScenesImport, NaNTranslationNamesTableTokenAndField) {
  const std::string ann = annotation_token("scene-0103", "car_h", 4);
  const std::string path = version_dir() + "/sample_annotation.json";
  std::string text = test::read_file(path);
  const auto at = text.find("\"translation\"", text.find(ann));
  ASSERT_NE(at, std::string::npos);
  const auto num = text.find_first_of("-0123456789", text.find('[', at));
  const auto end = text.find_first_of(",\n", num);
  text.replace(num, end - num, "NaN");  // what Python's json.dump writes for float('nan')
  test::write_file(path, text);
  const auto r = import("mini_val");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("table 'sample_annotation', token " + ann + ": field 'translation' holds a non-finite number"),
            std::string::npos)
      << r.err;
}

// The official lists are built in: the devkit's val holds scene-0103 (4 samples)
// and scene-0553 (0), not scene-0061 (more in test_nuscenes_splits.cpp).
TEST_F(NuScenesImport, ValWithoutASplitFileUsesTheBuiltInList) {
  EXPECT_EQ(imported("val").size(), 4U);
}

TEST_F(NuScenesImport, SplitFileSelectsItsScenes) {
  test::write_file(dir_.file("val.txt"), "# exported from the devkit\nscene-0103\nscene-0553\n");
  const auto r = test::run_cli("import nuscenes --dataroot " + root() + " --version v1.0-mini --split val --split-file " +
                               dir_.file("val.txt") + " --out " + dir_.file("samples.jsonl"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_samples(dir_.file("samples.jsonl")).size(), 4U);
}

TEST(NuScenesReader, QuaternionYawMatchesTheRotationAngle) {
  // q = [cos(a/2), 0, 0, sin(a/2)] is a rotation by a about +z.
  for (double a : {0.0, 0.7, -2.5, 3.0}) EXPECT_NEAR(quaternion_yaw(std::cos(a / 2), 0, 0, std::sin(a / 2)), a, 1e-12);
}

TEST(NuScenesAgents, SelectionFollowsTrajectronPlusPlus) {
  const NuScenesImportConfig c;
  EXPECT_EQ(classify_annotation("vehicle.car", false, c), AgentVerdict::kVehicle);
  EXPECT_EQ(classify_annotation("vehicle.bus.bendy", false, c), AgentVerdict::kVehicle);
  EXPECT_EQ(classify_annotation("vehicle.emergency.police", false, c), AgentVerdict::kVehicle);
  EXPECT_EQ(classify_annotation("vehicle.car", true, c), AgentVerdict::kExcludedAttribute);
  EXPECT_EQ(classify_annotation("vehicle.bicycle", false, c), AgentVerdict::kTwoWheeler);
  EXPECT_EQ(classify_annotation("vehicle.motorcycle", false, c), AgentVerdict::kTwoWheeler);
  EXPECT_EQ(classify_annotation("human.pedestrian.adult", false, c), AgentVerdict::kNotVehicle);
  EXPECT_EQ(classify_annotation("movable_object.barrier", false, c), AgentVerdict::kNotVehicle);
}

TEST(NuScenesSplits, HeldOutRuleMatchesAnIndependentPythonComputation) {
  const auto& train = nuscenes_mini_train_scenes();
  std::string names;
  for (const auto& n : train) names += "'" + n + "',";
  // hashlib's SHA-256, not ours: rank by hex digest of "<seed>:<name>", keep round-half-up(0.3 * 8) = 2.
  const auto r = test::run_command("/usr/bin/python3 -c \"import hashlib; n=[" + names +
                                   "]; r=sorted(n, key=lambda s: (hashlib.sha256(('7:'+s).encode()).hexdigest(), s)); "
                                   "print(' '.join(r[:2]))\"");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto held = held_out_scenes(train, 0.3, 7);
  ASSERT_EQ(held.size(), 2U);
  EXPECT_EQ(held[0] + " " + held[1] + "\n", r.out);
}

TEST(NuScenesSplits, FitAndHeldOutPartitionTheTrainList) {
  const auto fit = resolve_split("mini_train_fit", "", 0.1, 0);
  const auto held = resolve_split("mini_train_held_out", "", 0.1, 0);
  EXPECT_EQ(held.scenes.size(), 1U);  // round(0.8) = 1
  EXPECT_EQ(fit.scenes.size(), 7U);
  for (const auto& s : held.scenes) EXPECT_EQ(std::count(fit.scenes.begin(), fit.scenes.end(), s), 0);
  EXPECT_EQ(held.use, "checkpoint selection");
  EXPECT_EQ(resolve_split("mini_val", "", 0.1, 0).use, "evaluation");
  EXPECT_THROW(resolve_split("val_fit", "", 0.1, 0), InputError);
  EXPECT_THROW(resolve_split("test", "", 0.1, 0), InputError);
}

TEST(NuScenesSplits, SevenHundredScenesHoldOutSeventy) {
  std::vector<std::string> names;
  for (int i = 0; i < 700; ++i) names.push_back("scene-" + std::to_string(1000 + i));
  EXPECT_EQ(held_out_scenes(names, 0.1, 0).size(), 70U);
}

TEST(NuScenesTables, TokensRoundTripThroughHex) {
  Token t;
  ASSERT_TRUE(parse_token("0123456789abcdefFEDCBA9876543210", t));
  EXPECT_EQ(t.hex(), "0123456789abcdeffedcba9876543210");
  EXPECT_FALSE(parse_token("xyz", t));
  ASSERT_TRUE(parse_token("", t));
  EXPECT_TRUE(t.null());
}

}  // namespace
}  // namespace trajfuse
