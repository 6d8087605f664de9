#include "predictor/baseline_file.hpp"

#include "predictor/errors.hpp"
#include "predictor/validation.hpp"

namespace trajfuse {

std::string list_first_ids(const std::vector<std::string>& ids, std::size_t shown) {
  std::string s;
  for (std::size_t i = 0; i < ids.size() && i < shown; ++i) {
    if (i) s += ", ";
    s += shown_id(ids[i]);
  }
  if (ids.size() > shown) s += " and " + std::to_string(ids.size() - shown) + " more";
  return s;
}

FilePredictor::FilePredictor(const std::string& path) : path_(path) {
  // read_predictions refuses a repeated id (naming both lines).
  for (auto& p : read_predictions(path)) {
    const std::string id = p.id;
    by_id_.emplace(id, std::move(p));
  }
}

void FilePredictor::predict(std::span<const Sample> agents, int horizon, std::vector<Prediction>& out) {
  out.resize(agents.size());
  std::vector<std::string> missing;
  for (std::size_t i = 0; i < agents.size(); ++i) {
    auto it = by_id_.find(agents[i].id);
    if (it == by_id_.end()) {
      missing.push_back(agents[i].id);
      continue;
    }
    if (it->second.modes.front().rows() < horizon) {
      throw InputError(path_ + ": prediction '" + agents[i].id + "' has " +
                       std::to_string(it->second.modes.front().rows()) + " points, need " +
                       std::to_string(horizon));
    }
    out[i] = it->second;
    for (auto& m : out[i].modes) m.conservativeResize(horizon, 2);
  }
  if (!missing.empty()) {
    throw InputError(path_ + ": no prediction for " + std::to_string(missing.size()) + " sample id(s): " +
                     list_first_ids(missing));
  }
}

}  // namespace trajfuse
