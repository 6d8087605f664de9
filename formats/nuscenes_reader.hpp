#pragma once
// The nuScenes tables a trajectory import needs, with what the devkit builds
// at load time rebuilt here: each scene's key frames in order (the sample
// prev/next chain from first_sample_token), each key frame's ego pose (the
// sample's LIDAR_TOP key-frame sample_data -> ego_pose), each annotation's
// category (instance -> category) and attributes, and the annotation chains
// (prev/next) validated: no dangling token, no cycle, forward in time.
// Big tables (sample_data, ego_pose, sample_annotation) are streamed and only
// the fields used here are kept, packed (tokens as 16 bytes).
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "formats/import_config.hpp"
#include "formats/nuscenes_tables.hpp"

namespace trajfuse {

// The tables read, in the order they are read (later ones refer to earlier ones).
inline const std::vector<std::string>& nuscenes_tables() {
  static const std::vector<std::string> t = {"category", "attribute", "instance",   "log",
                                             "scene",    "sample",    "sensor",     "calibrated_sensor",
                                             "sample_data", "ego_pose", "sample_annotation"};
  return t;
}

struct NuPose {
  double x = 0.0, y = 0.0, yaw = 0.0;  // global frame; yaw from the rotation quaternion
};

struct NuScene {
  Token token;
  std::string name;      // "scene-0061"
  std::string location;  // the log's location
  std::vector<Token> keyframes;  // sample tokens in time order
  std::vector<NuPose> ego;       // ego pose at each key frame
};

struct NuSampleRef {
  std::uint32_t scene = 0;  // index into NuScenesData::scenes
  std::uint32_t frame = 0;  // key frame index within the scene
};

struct NuAnnotation {
  Token token, prev, next, instance;
  std::uint32_t scene = 0, frame = 0;
  double x = 0.0, y = 0.0, yaw = 0.0;  // box centre (global), heading
  float length = 0.0F, width = 0.0F;   // nuScenes size is [width, length, height]
  std::uint16_t category = 0;          // index into NuScenesData::categories
  bool excluded_attribute = false;     // holds an attribute of excluded_attributes (e.g. parked)
};

struct NuScenesData {
  std::string version_dir;
  std::vector<std::string> categories;
  std::vector<NuScene> scenes;
  std::unordered_map<Token, NuSampleRef, TokenHash> samples;  // sample token -> scene, frame
  std::vector<NuAnnotation> annotations;                      // file order
  std::unordered_map<Token, std::uint32_t, TokenHash> annotation_index;
  std::size_t record_counts[11] = {};  // per nuscenes_tables(), records read
};

// Yaw (rad, counter-clockwise about +z) of a nuScenes [w, x, y, z] quaternion.
double quaternion_yaw(double w, double x, double y, double z);

// Reads <dataroot>/<version>. InputError (exit 2) names the table and token
// at fault: a missing table, a dangling token, a prev/next cycle or a chain
// that goes back in time, a non-finite number, a key frame without an ego pose.
NuScenesData read_nuscenes(const std::string& dataroot, const std::string& version,
                           const NuScenesImportConfig& config);

}  // namespace trajfuse
