#include "formats/nuscenes_splits.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <string_view>
#include <utility>

#include "common/hash.hpp"
#include "formats/nuscenes_split_data.hpp"
#include "predictor/errors.hpp"

namespace trajfuse {

namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

// A copy of one compiled-in list (formats/data/nuscenes_splits/<name>.txt).
std::vector<std::string> built_in_list(std::string_view name) {
  for (const auto& list : nuscenes_split_data::built_in_lists()) {
    if (list.name == name) return {list.scenes.begin(), list.scenes.end()};
  }
  // Only reachable if eval/CMakeLists.txt stops embedding a list this file asks for.
  throw RuntimeFailure("the built-in nuScenes list '" + std::string(name) + "' is missing from the build");
}

}  // namespace

const std::vector<std::string>& nuscenes_train_scenes() {
  static const auto s = built_in_list("train");
  return s;
}

const std::vector<std::string>& nuscenes_val_scenes() {
  static const auto s = built_in_list("val");
  return s;
}

const std::vector<std::string>& nuscenes_mini_train_scenes() {
  static const auto s = built_in_list("mini_train");
  return s;
}

const std::vector<std::string>& nuscenes_mini_val_scenes() {
  static const auto s = built_in_list("mini_val");
  return s;
}

std::string scene_list_sha256(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& n : names) text += n + "\n";
  return sha256_hex(text);
}

std::vector<std::string> read_split_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the split file");
  std::vector<std::string> names;
  std::set<std::string> seen;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string name = trim(line);
    if (name.empty() || name[0] == '#') continue;
    if (!seen.insert(name).second) {
      throw InputError(path + ":" + std::to_string(number) + ": scene '" + name + "' is listed twice");
    }
    names.push_back(name);
  }
  if (names.empty()) throw InputError(path + ": the split file lists no scene");
  return names;
}

std::vector<std::string> held_out_scenes(const std::vector<std::string>& train, double fraction, int seed) {
  std::vector<std::pair<std::string, std::string>> ranked;  // (hash, name)
  ranked.reserve(train.size());
  for (const auto& name : train) ranked.emplace_back(sha256_hex(std::to_string(seed) + ":" + name), name);
  std::sort(ranked.begin(), ranked.end());
  // round half up; the small epsilon keeps 0.1 * 5 = 0.5 from rounding down
  const auto n = static_cast<std::size_t>(std::floor(fraction * static_cast<double>(train.size()) + 0.5 + 1e-9));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n && i < ranked.size(); ++i) out.push_back(ranked[i].second);
  return out;
}

SplitSelection resolve_split(const std::string& split, const std::string& split_file, double held_out_fraction,
                             int held_out_seed) {
  SplitSelection sel;
  sel.name = split;
  sel.part = "all";
  sel.base = split;
  for (const char* part : {"fit", "held_out"}) {
    const std::string suffix = std::string("_") + part;
    if (ends_with(split, suffix)) {
      sel.base = split.substr(0, split.size() - suffix.size());
      sel.part = part;
    }
  }
  const std::set<std::string> bases = {"all", "train", "val", "mini_train", "mini_val"};
  if (bases.count(sel.base) == 0 || (sel.part != "all" && sel.base != "train" && sel.base != "mini_train")) {
    throw InputError("--split '" + split + "': unknown split (all, train, train_fit, train_held_out, val, "
                     "mini_train, mini_train_fit, mini_train_held_out, mini_val)");
  }
  if (sel.base == "all") {
    if (!split_file.empty()) throw InputError("--split all takes every scene; drop --split-file");
    sel.every_scene = true;
    sel.list_source = "tables";
    sel.use = "any";
    return sel;
  }
  std::vector<std::string> listed;
  if (!split_file.empty()) {
    listed = read_split_file(split_file);
    sel.list_source = split_file;
    sel.list_sha256 = sha256_file(split_file);
  } else {
    listed = built_in_list(sel.base);
    sel.list_source = "built-in (nuScenes devkit splits.py)";
    sel.list_sha256 = scene_list_sha256(listed);
  }
  if (sel.part == "all") {
    sel.scenes = listed;
  } else {
    const auto held = held_out_scenes(listed, held_out_fraction, held_out_seed);
    const std::set<std::string> held_set(held.begin(), held.end());
    for (const auto& name : listed) {
      if ((held_set.count(name) > 0) == (sel.part == "held_out")) sel.scenes.push_back(name);
    }
  }
  std::sort(sel.scenes.begin(), sel.scenes.end());
  sel.use = sel.base.find("val") != std::string::npos ? "evaluation"
            : sel.part == "held_out"                  ? "checkpoint selection"
                                                      : "training";
  return sel;
}

}  // namespace trajfuse
