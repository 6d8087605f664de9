#pragma once
// The one validation of what every reader takes in: samples, prediction
// records and track rows (docs/validation.md). Readers parse; these checks
// decide whether a parsed value is acceptable, so that the JSONL readers, the
// evaluation reader, the CSV and nuScenes importers and the Python bindings
// refuse the same things with the same words. Every check throws InputError
// naming the field; callers prefix "file:line: ".
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>

#include "predictor/errors.hpp"
#include "predictor/types.hpp"

namespace trajfuse {

// |x| and |y| of any position, in metres. Larger values are a unit or epoch
// mistake (or an overflow waiting to happen in a squared distance), never a
// place: 1e7 m is the size of the UTM zone's false northing.
inline constexpr double kMaxCoordinate = 1e7;
// Length or width of a vehicle, metres (a road train is about 53 m).
inline constexpr double kMaxVehicleDimension = 60.0;
// |sum(probs) - 1| allowed: external predictors often print 4-6 digits.
inline constexpr double kProbSumTolerance = 1e-3;
// Characters of an id echoed in a message; longer ids are cut and end in "...".
inline constexpr std::size_t kMaxShownIdChars = 80;
// |dt - configured dt| below which the two are the same step, seconds.
inline constexpr double kDtTolerance = 1e-9;

// `id` quoted and cut to a readable length for messages.
std::string shown_id(std::string_view id);

// A finite number with |v| <= kMaxCoordinate.
void check_coordinate(double v, std::string_view field);
// Every point finite and within kMaxCoordinate; errors name the point index.
void check_points(std::span<const Point2> points, std::string_view field);
// A vehicle size: [0, 0] means "not known" (tracks without size columns);
// otherwise both positive and at most kMaxVehicleDimension.
void check_size(double length, double width, std::string_view field);
// Each probability in [0, 1], the sum 1 within kProbSumTolerance.
void check_probs(std::span<const double> probs);

// |speed| in m/s and |heading| in rad beyond which a value is garbage.
inline constexpr double kMaxSpeed = 1000.0;
inline constexpr double kMaxHeading = 1000.0;
// One track row (CSV tracks, imported CSV, nuScenes annotations): position
// within kMaxCoordinate, heading and speed finite and bounded, a given length
// or width positive and at most kMaxVehicleDimension. Fields are named by
// quantity (x, y, heading, speed, length, width).
void check_track_row(double x, double y, std::optional<double> heading, std::optional<double> speed,
                     std::optional<double> length, std::optional<double> width);

// Text that JSON can carry: well-formed UTF-8 (no stray 0xFF bytes).
bool is_valid_utf8(std::string_view text);

// The sampling a command is configured with. An unset field is taken from the
// first record checked, so a file is at least consistent with itself.
struct SampleShape {
  std::optional<std::size_t> history;  // points per history
  std::optional<std::size_t> horizon;  // points per future and per predicted mode
  std::optional<double> dt;            // s between points
};

// The shape of a command's configuration (history, horizon, dt).
SampleShape sample_shape(int history, int horizon, double dt);

// The configured or inferred shape, applied record by record.
class ShapeCheck {
 public:
  explicit ShapeCheck(SampleShape shape = {}) : shape_(shape) {}
  void history(std::size_t points);
  // A future is either absent (0 points: no truth) or exactly the horizon.
  void future(std::size_t points);
  void prediction(std::size_t points);  // every mode: the horizon
  void dt(double seconds);
  const SampleShape& shape() const { return shape_; }

 private:
  SampleShape shape_;
};

// Ids seen so far with the line they came from; add() throws InputError on a
// repeat naming the first line.
class UniqueIds {
 public:
  void add(const std::string& id, int line);
  bool contains(const std::string& id) const { return lines_.count(id) > 0; }
  std::size_t size() const { return lines_.size(); }

 private:
  std::unordered_map<std::string, int> lines_;
};

// The line of the first JSONL record of `path` whose id is `id` (0 when
// none): messages name it; only called on the error path.
int find_record_line(const std::string& path, const std::string& id);

// Every record id (a prediction per sample) is the id of one of `samples`: a
// prediction for a sample that is not there is a mix-up of files.
template <class Records, class Samples>
void check_ids_subset(const Records& records, const std::string& records_file, const Samples& samples,
                      const std::string& samples_file) {
  std::unordered_set<std::string_view> ids;
  ids.reserve(samples.size());
  for (const auto& s : samples) ids.insert(s.id);
  for (const auto& r : records) {
    if (ids.count(r.id)) continue;
    throw InputError(records_file + ":" + std::to_string(find_record_line(records_file, r.id)) + ": field 'id': " +
                     shown_id(r.id) + " is not a sample of " + samples_file);
  }
}

}  // namespace trajfuse
