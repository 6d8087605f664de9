#pragma once
// Every tunable number of `trajfuse import` (docs/datasets.md). The defaults
// below are the one place they are defined in code; configs/import.yaml
// states them again for users, and a test checks that the two agree.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "formats/windows.hpp"

namespace trajfuse {

// nuScenes: agent selection as Trajectron++'s process_data.py does it, the
// key-frame clock, the ego's footprint and the held-out carve (nuscenes_splits.hpp).
struct NuScenesImportConfig {
  double keyframe_period = 0.5;  // s; key frame k of a scene is at t = k * this
  std::string vehicle_category = "vehicle";                       // category name must contain this
  std::vector<std::string> excluded_category_words = {"bicycle", "motorcycle"};
  std::vector<std::string> excluded_attributes = {"vehicle.parked"};  // any of these drops the annotation
  std::string ego_channel = "LIDAR_TOP";  // key-frame sample_data whose ego_pose is the sample's ego pose
  std::string ego_agent = "ego";          // agent id of the ego's track
  double ego_length = 4.084;              // m, Renault Zoe footprint used for warnings
  double ego_width = 1.730;               // m
  double held_out_fraction = 0.1;         // share of train scenes carved out for checkpoint selection
  int held_out_seed = 0;
};

// Generic recorded tracks CSV: which input column holds which quantity (an
// empty name: the file has no such column) and how it is resampled. The
// defaults read INTERACTION-style files as they come:
// track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy,psi_rad,length,width.
struct CsvColumns {
  std::string scene;  // optional; without it every row is in one scene (--scene or the file name)
  std::string agent = "track_id";
  std::string time = "timestamp_ms";
  std::string x = "x";
  std::string y = "y";
  std::string heading = "psi_rad";
  std::string speed;  // optional; else |(vx, vy)| when both are mapped
  std::string vx = "vx";
  std::string vy = "vy";
  std::string length = "length";
  std::string width = "width";
  std::string type = "agent_type";
};

struct CsvImportConfig {
  CsvColumns columns;
  std::string time_unit = "ms";  // "ms" or "s"
  // Two consecutive rows of one agent further apart than this many nominal
  // periods (1 / --rate) are a gap: nothing is interpolated across it.
  double max_gap_periods = 1.5;
  std::vector<std::string> types;  // agent types kept (empty: all)
};

struct ImportConfig {
  WindowConfig windows;  // samples geometry, as configs/sim.yaml's windows section
  NuScenesImportConfig nuscenes;
  CsvImportConfig csv;

  // Throws InputError naming `where` and the key.
  void validate(const std::string& where) const;
};

ImportConfig load_import_config(const std::string& path);
ImportConfig import_config_from_yaml(const std::string& text, const std::string& name);

// The resolved config in the YAML file's nesting, for manifests and hashing.
nlohmann::ordered_json import_config_to_json(const ImportConfig& c);

// Applies "quantity=column,quantity=column" (quantities as in the YAML's
// csv.columns, an empty column unmaps it) on top of `columns`; InputError
// names the bad entry. `where` names the option in errors.
void apply_column_mapping(CsvColumns& columns, const std::string& mapping, const std::string& where);

}  // namespace trajfuse
