#include "predictor/candidates_io.hpp"

#include "predictor/errors.hpp"
#include "predictor/sample.hpp"

namespace trajfuse {

HistoryRecord history_record_from_json(const nlohmann::json& j, int expected_length) {
  HistoryRecord r;
  auto id = j.find("id");
  if (id == j.end()) throw InputError("missing field 'id'");
  if (id->is_string()) {
    r.id = id->get<std::string>();
  } else if (id->is_number_integer()) {
    r.id = std::to_string(id->get<long long>());
  } else {
    throw InputError("field 'id' must be a string");
  }
  auto h = j.find("history");
  if (h == j.end()) throw InputError("missing field 'history'");
  r.history = points_from_json(*h, "history");
  validate_history(r.history, expected_length);
  return r;
}

nlohmann::ordered_json candidates_to_json(const std::string& id, const CandidateSet& set) {
  nlohmann::ordered_json j;
  j["id"] = id;
  j["state"] = {set.state[0], set.state[1], set.state[2], set.state[3]};
  nlohmann::ordered_json cov = nlohmann::ordered_json::array();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) cov.push_back(set.covariance(r, c));
  }
  j["covariance"] = std::move(cov);
  nlohmann::ordered_json modes = nlohmann::ordered_json::array();
  for (auto name : kModeNames) modes.push_back(std::string(name));
  j["modes"] = std::move(modes);
  nlohmann::ordered_json cands = nlohmann::ordered_json::array();
  for (const auto& c : set.candidates) cands.push_back(trajectory_to_json(c));
  j["candidates"] = std::move(cands);
  j["mode_probs"] = set.mode_probs;
  j["motion_summary"] = set.motion_summary;
  return j;
}

}  // namespace trajfuse
