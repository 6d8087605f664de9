#pragma once
// Which nuScenes annotations are prediction agents, and their tracks.
// VEHICLE agents as Trajectron++'s process_data.py selects them: the
// category name contains "vehicle" but neither "bicycle" nor "motorcycle",
// and the annotation is not "vehicle.parked" (checked per annotation, so a
// car that pulls out of a parking spot becomes an agent when it moves).
// A track follows one instance's prev/next chain at 2 Hz key frames and is
// cut where a key frame is missing or an annotation is dropped: no window
// ever spans a gap. Key frame k is at t = k * keyframe_period from the
// scene's first key frame, the clock sample ids use (docs/datasets.md).
#include <cstddef>
#include <string>
#include <vector>

#include "formats/nuscenes_reader.hpp"
#include "formats/tracks_csv.hpp"

namespace trajfuse {

inline constexpr const char* kNuScenesSource = "nuscenes";

enum class AgentVerdict { kVehicle, kNotVehicle, kTwoWheeler, kExcludedAttribute };

AgentVerdict classify_annotation(const std::string& category, bool excluded_attribute,
                                 const NuScenesImportConfig& config);

struct NuScenesTrackStats {
  std::size_t scenes = 0;
  std::size_t keyframes = 0;
  std::size_t annotations = 0;          // in the selected scenes
  std::size_t vehicle_annotations = 0;  // kept
  std::size_t not_vehicle = 0;          // pedestrians, barriers, cones, animals ...
  std::size_t two_wheeler = 0;          // bicycles, motorcycles
  std::size_t excluded_attribute = 0;   // parked vehicles
  std::size_t vehicle_instances = 0;
  std::size_t tracks = 0;  // agent tracks (not the ego's)
  std::size_t cut_at_gaps = 0;  // extra tracks made by missing key frames or dropped annotations
};

struct NuScenesTracks {
  TrackSet tracks;  // sorted (sort_tracks), the ego's included
  NuScenesTrackStats stats;
};

// `selected[s]` says whether scene s of `data` is imported.
NuScenesTracks build_nuscenes_tracks(const NuScenesData& data, const std::vector<bool>& selected,
                                     const NuScenesImportConfig& config);

}  // namespace trajfuse
