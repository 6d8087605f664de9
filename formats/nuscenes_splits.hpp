#pragma once
// Which scenes an import takes (docs/datasets.md, "Splits").
//
// Built in: the devkit's train (700), val (150), mini_train (8) and mini_val (2)
// lists (python-sdk/nuscenes/utils/splits.py), kept as data in
// formats/data/nuscenes_splits/*.txt and compiled in at build time
// (nuscenes_split_data.hpp). --split-file replaces the list of any split with
// one scene name a line. The devkit's mini_train is not a subset of its train:
// scene-0553 and scene-0796 are val scenes.
//
// Held-out carve (scene level, seeded, from the listed train scenes, not from
// the ones present in the tables, so mini and trainval agree): rank every
// name by the hex SHA-256 of "<seed>:<name>" (ties by name) and hold out the
// first round-half-up(fraction * n). "<base>_fit" is the rest,
// "<base>_held_out" the carved part.
#include <string>
#include <vector>

namespace trajfuse {

// The built-in lists, in the devkit's order.
const std::vector<std::string>& nuscenes_train_scenes();
const std::vector<std::string>& nuscenes_val_scenes();
const std::vector<std::string>& nuscenes_mini_train_scenes();
const std::vector<std::string>& nuscenes_mini_val_scenes();

// Lower-case hex SHA-256 of the names one a line, each ending in '\n': the
// bytes the devkit export of docs/datasets.md writes, so `sha256sum train.txt`
// of an export matches the manifest's split.list_sha256 of the built-in list.
std::string scene_list_sha256(const std::vector<std::string>& names);

// One scene name a line; blank lines and lines starting with '#' are skipped,
// surrounding spaces trimmed. InputError (file:line) on a repeated name.
std::vector<std::string> read_split_file(const std::string& path);

// The held-out scenes of `train`, in rank order.
std::vector<std::string> held_out_scenes(const std::vector<std::string>& train, double fraction, int seed);

struct SplitSelection {
  std::string name;                 // as given: "val", "mini_train_fit", "all", ...
  std::string base;                 // the list it comes from: "train", "val", "mini_train", ... or "all"
  std::string part;                 // "all", "fit" or "held_out"
  std::string list_source;          // "built-in (nuScenes devkit splits.py)", the split file, or "tables" for all
  std::string list_sha256;          // of the split file's bytes, or scene_list_sha256 of a built-in list; "" for all
  std::string use;                  // "training", "checkpoint selection", "evaluation", "any"
  std::vector<std::string> scenes;  // sorted; empty with base "all" (every scene of the tables)
  bool every_scene = false;
};

// Resolves --split (and --split-file). Names: all, train, val, mini_train,
// mini_val, and train_fit, train_held_out, mini_train_fit, mini_train_held_out.
// Every list is built in; a split file, when given, replaces it.
SplitSelection resolve_split(const std::string& split, const std::string& split_file, double held_out_fraction,
                             int held_out_seed);

}  // namespace trajfuse
