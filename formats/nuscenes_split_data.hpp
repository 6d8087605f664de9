#pragma once
// The nuScenes devkit's scene lists as compiled-in data. The source of truth is
// formats/data/nuscenes_splits/<name>.txt; the build turns them into a generated
// source (formats/data/nuscenes_splits/embed_splits.cmake), so nothing is read at
// run time. Use nuscenes_splits.hpp; this is its data layer.
#include <span>
#include <string_view>

namespace trajfuse::nuscenes_split_data {

struct BuiltInList {
  std::string_view name;                    // "train", "val", "mini_train", "mini_val"
  std::span<const std::string_view> scenes;  // in the devkit's order
};

std::span<const BuiltInList> built_in_lists();

}  // namespace trajfuse::nuscenes_split_data
