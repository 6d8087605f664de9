#pragma once
// The sample and prediction value types that cross components, and their
// JSON Lines forms (docs/architecture.md, "File formats"). World frame throughout.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "predictor/types.hpp"
#include "predictor/validation.hpp"

namespace trajfuse {

struct Neighbor {
  std::string id;
  std::vector<Point2> history;  // up to 8 points, oldest first, last is "now"
  double heading = 0.0;         // radians, counter-clockwise from +x
  double speed = 0.0;           // m/s
  double length = 0.0;
  double width = 0.0;
};

struct LaneCenterline {
  std::string lane;  // lane id in the source network
  std::vector<Point2> points;
};

struct Sample {
  std::string id;      // stable across runs: scenario/seed/agent/t
  std::string source;  // "sumo", "nuscenes", "csv", ...
  std::string scene;
  std::string agent;
  double t = 0.0;   // time of "now", seconds
  double dt = 0.5;  // sampling step
  std::vector<Point2> history;  // oldest first, last is "now"
  std::vector<Point2> future;   // truth, Y_1..Y_T
  double heading = 0.0;
  double length = 0.0;
  double width = 0.0;
  std::vector<Neighbor> neighbors;
  std::vector<LaneCenterline> map;
  std::optional<std::vector<Point2>> ego_future;
  std::string regime;  // cv|accel|decel|left|right|stationary
};

// A K-mode prediction for one sample; probs sum to 1.
struct Prediction {
  std::string id;
  std::vector<Trajectory> modes;
  std::vector<double> probs;
  // C_0 of method.md section 1: the most probable mode (first on ties).
  const Trajectory& most_probable() const;
  std::size_t most_probable_index() const;
};

// JSON conversion. Parsing validates fully (types, finiteness, lengths) and
// throws InputError whose text names the field; callers prefix file:line.
Sample sample_from_json(const nlohmann::json& j);
nlohmann::ordered_json sample_to_json(const Sample& s);
Prediction prediction_from_json(const nlohmann::json& j);
nlohmann::ordered_json prediction_to_json(const Prediction& p);

// Points <-> JSON arrays [[x, y], ...]; `field` names the field in errors.
std::vector<Point2> points_from_json(const nlohmann::json& j, const std::string& field);
nlohmann::ordered_json points_to_json(std::span<const Point2> pts);
nlohmann::ordered_json trajectory_to_json(const Trajectory& t);
Trajectory trajectory_from_json(const nlohmann::json& j, const std::string& field);

// Whole files. Errors carry "file:line: ...". Every record is validated
// (predictor/validation.hpp): lengths and dt against `shape` (unset fields
// from the first record), bounded coordinates, sizes, probabilities, unique
// ids. A directory or other non-regular path is refused.
std::vector<Sample> read_samples(const std::string& path, const SampleShape& shape = {});
void write_samples(const std::string& path, const std::vector<Sample>& samples);
std::vector<Prediction> read_predictions(const std::string& path, const SampleShape& shape = {});
void write_predictions(const std::string& path, const std::vector<Prediction>& predictions);

}  // namespace trajfuse
