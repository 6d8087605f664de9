#pragma once
// Which scenes an import takes (docs/datasets.md, "Splits").
//
// Shipped: the devkit's mini_train and mini_val lists (nuscenes/utils/splits.py).
// The official train (700) and val (150) lists are not shipped (they were not
// available to copy exactly when this was written); give them with
// --split-file, one scene name a line, exported from the devkit.
//
// Held-out carve (scene level, seeded, from the listed train scenes, not from
// the ones present in the tables, so mini and trainval agree): rank every
// name by the hex SHA-256 of "<seed>:<name>" (ties by name) and hold out the
// first round-half-up(fraction * n). "<base>_fit" is the rest,
// "<base>_held_out" the carved part.
#include <string>
#include <vector>

namespace trajfuse {

const std::vector<std::string>& nuscenes_mini_train_scenes();
const std::vector<std::string>& nuscenes_mini_val_scenes();

// One scene name a line; blank lines and lines starting with '#' are skipped,
// surrounding spaces trimmed. InputError (file:line) on a repeated name.
std::vector<std::string> read_split_file(const std::string& path);

// The held-out scenes of `train`, in rank order.
std::vector<std::string> held_out_scenes(const std::vector<std::string>& train, double fraction, int seed);

struct SplitSelection {
  std::string name;                 // as given: "val", "mini_train_fit", "all", ...
  std::string base;                 // the list it comes from: "train", "val", "mini_train", ... or "all"
  std::string part;                 // "all", "fit" or "held_out"
  std::string list_source;          // "built-in", the split file, or "tables" for all
  std::string use;                  // "training", "checkpoint selection", "evaluation", "any"
  std::vector<std::string> scenes;  // sorted; empty with base "all" (every scene of the tables)
  bool every_scene = false;
};

// Resolves --split (and --split-file). Names: all, train, val, mini_train,
// mini_val, and train_fit, train_held_out, mini_train_fit, mini_train_held_out.
// train and val (and their parts) need a split file; mini lists use it when given.
SplitSelection resolve_split(const std::string& split, const std::string& split_file, double held_out_fraction,
                             int held_out_seed);

}  // namespace trajfuse
