#pragma once
// JSON forms of `trajfuse candidates` (docs/architecture.md): history records in,
// candidate records out, in the input's frame.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "predictor/mode_candidates.hpp"

namespace trajfuse {

struct HistoryRecord {
  std::string id;
  std::vector<Point2> history;
};

// Validates fully: id, history of `expected_length` finite points.
HistoryRecord history_record_from_json(const nlohmann::json& j, int expected_length);

nlohmann::ordered_json candidates_to_json(const std::string& id, const CandidateSet& set);

}  // namespace trajfuse
