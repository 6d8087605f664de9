#include "tests/formats/nuscenes_fixture.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "common/hash.hpp"

namespace trajfuse::test {

namespace {

using Json = nlohmann::ordered_json;

Json quaternion(double yaw) { return Json::array({std::cos(yaw / 2), 0.0, 0.0, std::sin(yaw / 2)}); }

std::string or_empty(bool cond, const std::string& token) { return cond ? token : ""; }

void write_table(const std::filesystem::path& dir, const std::string& table, const Json& records) {
  std::ofstream out(dir / (table + ".json"));
  out << records.dump(1) << '\n';
}

std::string sample_token(const std::string& scene, int k) { return nu_token("sample/" + scene + "/" + std::to_string(k)); }

}  // namespace

std::string nu_token(const std::string& name) { return sha256_hex(name).substr(0, 32); }
std::string instance_token(const std::string& scene, const std::string& agent) {
  return nu_token("instance/" + scene + "/" + agent);
}
std::string annotation_token(const std::string& scene, const std::string& agent, int frame) {
  return nu_token("annotation/" + scene + "/" + agent + "/" + std::to_string(frame));
}

void NuScenesFixture::write(const std::string& dataroot, const std::string& version) const {
  const std::filesystem::path dir = std::filesystem::path(dataroot) / version;
  std::filesystem::create_directories(dir);
  Json category = Json::array(), attribute = Json::array(), instance = Json::array(), log = Json::array();
  Json scene = Json::array(), sample = Json::array(), sample_data = Json::array(), ego_pose = Json::array();
  Json annotation = Json::array();
  const Json sensor = Json::array({{{"token", nu_token("sensor/LIDAR_TOP")}, {"channel", "LIDAR_TOP"}, {"modality", "lidar"}},
                                   {{"token", nu_token("sensor/CAM_FRONT")}, {"channel", "CAM_FRONT"}, {"modality", "camera"}}});
  Json calibrated = Json::array();
  for (const char* ch : {"LIDAR_TOP", "CAM_FRONT"}) {
    calibrated.push_back({{"token", nu_token(std::string("calibrated/") + ch)},
                          {"sensor_token", nu_token(std::string("sensor/") + ch)},
                          {"translation", {0.9, 0.0, 1.8}},
                          {"rotation", {1.0, 0.0, 0.0, 0.0}},
                          {"camera_intrinsic", Json::array()}});
  }
  std::set<std::string> categories, attributes;
  for (const auto& s : scenes) {
    for (const auto& a : s.agents) {
      categories.insert(a.category);
      for (const auto& f : a.frames) {
        if (!f.attribute.empty()) attributes.insert(f.attribute);
      }
    }
  }
  attributes.insert("vehicle.moving");
  for (const auto& c : categories) category.push_back({{"token", nu_token("category/" + c)}, {"name", c}, {"description", ""}});
  for (const auto& a : attributes) attribute.push_back({{"token", nu_token("attribute/" + a)}, {"name", a}, {"description", ""}});

  std::int64_t clock_us = 1531883530000000;  // key frames 0.5 s apart with a little jitter, as recorded
  for (const auto& s : scenes) {
    const std::string log_token = nu_token("log/" + s.name);
    log.push_back({{"token", log_token}, {"logfile", "log-" + s.name}, {"vehicle", "n015"},
                   {"date_captured", "2018-07-18"}, {"location", "singapore-onenorth"}});
    scene.push_back({{"token", nu_token("scene/" + s.name)}, {"log_token", log_token}, {"nbr_samples", s.frames},
                     {"first_sample_token", sample_token(s.name, 0)},
                     {"last_sample_token", sample_token(s.name, s.frames - 1)}, {"name", s.name},
                     {"description", "fixture"}});
    for (int k = 0; k < s.frames; ++k) {
      const std::string tok = sample_token(s.name, k);
      const std::int64_t t = clock_us + k * 500000 + (k % 3) * 1200;
      sample.push_back({{"token", tok}, {"timestamp", t}, {"prev", or_empty(k > 0, sample_token(s.name, k - 1))},
                        {"next", or_empty(k + 1 < s.frames, sample_token(s.name, k + 1))},
                        {"scene_token", nu_token("scene/" + s.name)}});
      double x = 0, y = 0, yaw = 0;
      s.ego(k, x, y, yaw);
      // The LIDAR_TOP key frame carries the true pose; a camera key frame and
      // a lidar sweep carry others, so picking the wrong record shows.
      struct Entry {
        const char* channel;
        bool key;
        double dx;
        std::int64_t dt;
      };
      for (const Entry& e : {Entry{"CAM_FRONT", true, 1000.0, 12000}, Entry{"LIDAR_TOP", true, 0.0, 0},
                             Entry{"LIDAR_TOP", false, 2000.0, 50000}}) {
        const std::string name = s.name + "/" + std::to_string(k) + "/" + e.channel + (e.key ? "/key" : "/sweep");
        const std::string pose = nu_token("ego_pose/" + name);
        ego_pose.push_back({{"token", pose}, {"timestamp", t + e.dt}, {"rotation", quaternion(yaw)},
                            {"translation", {x + e.dx, y, 0.0}}});
        sample_data.push_back({{"token", nu_token("sample_data/" + name)}, {"sample_token", tok},
                               {"ego_pose_token", pose},
                               {"calibrated_sensor_token", nu_token(std::string("calibrated/") + e.channel)},
                               {"timestamp", t + e.dt}, {"fileformat", "pcd"}, {"is_key_frame", e.key},
                               {"height", 0}, {"width", 0}, {"filename", "samples/" + name}, {"prev", ""},
                               {"next", ""}});
      }
    }
    clock_us += 3600LL * 1000000;
    for (const auto& a : s.agents) {
      const std::string inst = instance_token(s.name, a.name);
      instance.push_back({{"token", inst}, {"category_token", nu_token("category/" + a.category)},
                          {"nbr_annotations", a.frames.size()},
                          {"first_annotation_token", annotation_token(s.name, a.name, a.frames.front().frame)},
                          {"last_annotation_token", annotation_token(s.name, a.name, a.frames.back().frame)}});
      for (std::size_t i = 0; i < a.frames.size(); ++i) {
        const NuAgentFrame& f = a.frames[i];
        Json attrs = Json::array();
        if (!f.attribute.empty()) attrs.push_back(nu_token("attribute/" + f.attribute));
        annotation.push_back(
            {{"token", annotation_token(s.name, a.name, f.frame)}, {"sample_token", sample_token(s.name, f.frame)},
             {"instance_token", inst}, {"visibility_token", "4"}, {"attribute_tokens", attrs},
             {"translation", {f.x, f.y, 1.0}}, {"size", {a.width, a.length, a.height}}, {"rotation", quaternion(f.yaw)},
             {"prev", or_empty(i > 0, i > 0 ? annotation_token(s.name, a.name, a.frames[i - 1].frame) : "")},
             {"next", or_empty(i + 1 < a.frames.size(),
                               i + 1 < a.frames.size() ? annotation_token(s.name, a.name, a.frames[i + 1].frame) : "")},
             {"num_lidar_pts", 10}, {"num_radar_pts", 1}});
      }
    }
  }
  write_table(dir, "category", category);
  write_table(dir, "attribute", attribute);
  write_table(dir, "visibility", Json::array({{{"token", "4"}, {"level", "v80-100"}, {"description", ""}}}));
  write_table(dir, "instance", instance);
  write_table(dir, "sensor", sensor);
  write_table(dir, "calibrated_sensor", calibrated);
  write_table(dir, "ego_pose", ego_pose);
  write_table(dir, "log", log);
  write_table(dir, "scene", scene);
  write_table(dir, "sample", sample);
  write_table(dir, "sample_data", sample_data);
  write_table(dir, "sample_annotation", annotation);
  write_table(dir, "map", Json::array());
}

NuScenesFixture standard_nuscenes_fixture() {
  NuScenesFixture fx;
  auto straight_ego = [](int k, double& x, double& y, double& yaw) {
    x = 100.0 + 5.0 * k;
    y = 20.0;
    yaw = 0.0;
  };
  auto line = [](const std::string& name, const std::string& category, int first, int last, double x0, double y0,
                 double speed, const std::string& attribute) {
    NuAgent a;
    a.name = name;
    a.category = category;
    for (int k = first; k <= last; ++k) a.frames.push_back({k, x0 + speed * 0.5 * k, y0, 0.0, attribute});
    return a;
  };
  NuSceneSpec s61;
  s61.name = "scene-0061";
  s61.frames = 24;
  s61.ego = straight_ego;
  {
    // Brakes from 12 m/s at 2 m/s^2: x = 50 + 12 t - t^2 until it stops at t = 6 s.
    NuAgent brake;
    brake.name = "car_brake";
    brake.category = "vehicle.car";
    for (int k = 0; k < 24; ++k) {
      const double t = std::min(0.5 * k, 6.0);
      brake.frames.push_back({k, 50.0 + 12.0 * t - t * t, 23.5, 0.0, "vehicle.moving"});
    }
    s61.agents.push_back(brake);
    // Turns left on a 20 m circle at 8 m/s (yaw rate 0.4 rad/s), frames 2..19.
    NuAgent truck;
    truck.name = "truck_turn";
    truck.category = "vehicle.truck";
    truck.width = 2.5;
    truck.length = 8.0;
    truck.height = 3.2;
    for (int k = 2; k <= 19; ++k) {
      const double phi = 0.4 * 0.5 * k;
      truck.frames.push_back({k, 120.0 + 20.0 * std::sin(phi), 40.0 - 20.0 * std::cos(phi), phi, "vehicle.moving"});
    }
    s61.agents.push_back(truck);
  }
  s61.agents.push_back(line("parked", "vehicle.car", 0, 23, 80.0, 16.0, 0.0, "vehicle.parked"));
  s61.agents.push_back(line("bike", "vehicle.bicycle", 0, 23, 90.0, 17.0, 4.0, "cycle.with_rider"));
  s61.agents.push_back(line("walker", "human.pedestrian.adult", 0, 23, 95.0, 15.0, 1.2, "pedestrian.moving"));
  {
    NuAgent gap = line("gap_car", "vehicle.car", 0, 23, 60.0, 26.5, 9.0, "vehicle.moving");
    gap.frames.erase(gap.frames.begin() + 15);  // not annotated at key frame 15: the chain jumps 14 -> 16
    s61.agents.push_back(gap);
    NuAgent pull = line("pull_out", "vehicle.car", 0, 23, 70.0, 13.0, 0.0, "vehicle.parked");
    for (int k = 10; k < 24; ++k) {
      const double t = 0.5 * (k - 10);
      pull.frames[static_cast<std::size_t>(k)] = {k, 70.0 + 0.75 * t * t, 13.0, 0.0, "vehicle.moving"};
    }
    s61.agents.push_back(pull);
  }
  fx.scenes.push_back(s61);

  NuSceneSpec s103;
  s103.name = "scene-0103";
  s103.frames = 16;
  s103.ego = [](int k, double& x, double& y, double& yaw) {
    x = 300.0;
    y = -50.0 + 4.0 * k;
    yaw = 1.5707963267948966;
  };
  s103.agents.push_back(line("car_h", "vehicle.car", 0, 15, 290.0, -40.0, 6.0, "vehicle.moving"));
  NuAgent bus = line("bus_i", "vehicle.bus.rigid", 0, 13, 280.0, -30.0, 5.0, "vehicle.moving");
  bus.length = 12.0;
  bus.width = 2.9;
  s103.agents.push_back(bus);
  fx.scenes.push_back(s103);

  NuSceneSpec s553;
  s553.name = "scene-0553";
  s553.frames = 10;
  s553.ego = straight_ego;
  s553.agents.push_back(line("car_j", "vehicle.car", 0, 9, 110.0, 23.0, 7.0, "vehicle.moving"));
  fx.scenes.push_back(s553);
  return fx;
}

NuScenesFixture scaled_nuscenes_fixture(int scenes, int agents) {
  NuScenesFixture fx;
  for (int s = 0; s < scenes; ++s) {
    NuSceneSpec spec;
    char name[32];
    std::snprintf(name, sizeof name, "scene-%04d", s + 1);
    spec.name = name;
    spec.frames = 40;
    spec.ego = [](int k, double& x, double& y, double& yaw) {
      x = 5.0 * k;
      y = 0.0;
      yaw = 0.0;
    };
    for (int a = 0; a < agents; ++a) {
      NuAgent ag;
      ag.name = "v" + std::to_string(a);
      ag.category = a % 7 == 0 ? "human.pedestrian.adult" : "vehicle.car";
      for (int k = 0; k < spec.frames; ++k) {
        ag.frames.push_back({k, 3.0 * a + 4.0 * 0.5 * k, 3.5 * (a % 4), 0.0, a % 5 == 0 ? "vehicle.parked" : "vehicle.moving"});
      }
      spec.agents.push_back(ag);
    }
    fx.scenes.push_back(spec);
  }
  return fx;
}

void edit_table(const std::string& version_dir, const std::string& table,
                const std::function<void(nlohmann::ordered_json&)>& edit) {
  const auto path = std::filesystem::path(version_dir) / (table + ".json");
  nlohmann::ordered_json j;
  {
    std::ifstream in(path);
    j = nlohmann::ordered_json::parse(in);
  }
  edit(j);
  std::ofstream out(path);
  out << j.dump(1) << '\n';
}

}  // namespace trajfuse::test
