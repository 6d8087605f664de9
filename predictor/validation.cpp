#include "predictor/validation.hpp"

#include <cmath>

#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"

namespace trajfuse {

namespace {

std::string quoted(std::string_view field) { return "field '" + std::string(field) + "'"; }

// A number for a message: %.17g would print 1e300 as is, which is the point.
std::string shown(double v) { return std::isfinite(v) ? format_double(v) : (std::isnan(v) ? "nan" : "inf"); }

}  // namespace

std::string shown_id(std::string_view id) {
  if (id.size() <= kMaxShownIdChars) return "'" + std::string(id) + "'";
  // Cut on a UTF-8 boundary so the message stays valid text.
  std::size_t n = kMaxShownIdChars;
  while (n > 0 && (static_cast<unsigned char>(id[n]) & 0xC0) == 0x80) --n;
  return "'" + std::string(id.substr(0, n)) + "...' (" + std::to_string(id.size()) + " bytes)";
}

void check_coordinate(double v, std::string_view field) {
  if (!std::isfinite(v)) throw InputError(quoted(field) + " is not finite");
  if (std::abs(v) > kMaxCoordinate) {
    throw InputError(quoted(field) + " is " + shown(v) + ", beyond the bound of " + shown(kMaxCoordinate) + " m");
  }
}

void check_points(std::span<const Point2> points, std::string_view field) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Point2& p = points[i];
    // One comparison per coordinate on the hot path; the message is built only on failure.
    if (std::abs(p.x()) <= kMaxCoordinate && std::abs(p.y()) <= kMaxCoordinate) continue;
    const double bad = std::abs(p.x()) <= kMaxCoordinate ? p.y() : p.x();
    if (!std::isfinite(bad)) throw InputError(quoted(field) + " point " + std::to_string(i) + " is not finite");
    throw InputError(quoted(field) + " point " + std::to_string(i) + " has a coordinate of " + shown(bad) +
                     ", beyond the bound of " + shown(kMaxCoordinate) + " m");
  }
}

void check_size(double length, double width, std::string_view field) {
  if (length == 0.0 && width == 0.0) return;
  const bool ok = length > 0 && width > 0 && length <= kMaxVehicleDimension && width <= kMaxVehicleDimension;
  if (!ok) {
    throw InputError(quoted(field) + " is [" + shown(length) + ", " + shown(width) +
                     "]: length and width must be positive and at most " + shown(kMaxVehicleDimension) +
                     " m ([0, 0] = unknown)");
  }
}

void check_probs(std::span<const double> probs) {
  double sum = 0.0;
  for (std::size_t k = 0; k < probs.size(); ++k) {
    if (!(probs[k] >= 0.0 && probs[k] <= 1.0)) {
      throw InputError("field 'probs' entry " + std::to_string(k) + " is " + shown(probs[k]) + ", not in [0, 1]");
    }
    sum += probs[k];
  }
  if (std::abs(sum - 1.0) > kProbSumTolerance) {
    throw InputError("field 'probs' sums to " + shown(sum) + ", not 1 (tolerance " + shown(kProbSumTolerance) + ")");
  }
}

void check_track_row(double x, double y, std::optional<double> heading, std::optional<double> speed,
                     std::optional<double> length, std::optional<double> width) {
  check_coordinate(x, "x");
  check_coordinate(y, "y");
  auto bounded = [](const std::optional<double>& v, const char* field, double limit, const char* unit) {
    if (v && !(std::abs(*v) <= limit)) {
      throw InputError(std::string("field '") + field + "' is " + shown(*v) + ", beyond the bound of " +
                       shown(limit) + " " + unit);
    }
  };
  bounded(heading, "heading", kMaxHeading, "rad");
  bounded(speed, "speed", kMaxSpeed, "m/s");
  auto dimension = [](const std::optional<double>& v, const char* field) {
    if (v && !(*v > 0 && *v <= kMaxVehicleDimension)) {
      throw InputError(std::string("field '") + field + "' is " + shown(*v) + ", expected more than 0 and at most " +
                       shown(kMaxVehicleDimension) + " m");
    }
  };
  dimension(length, "length");
  dimension(width, "width");
}

bool is_valid_utf8(std::string_view text) {
  std::size_t i = 0;
  const std::size_t n = text.size();
  while (i < n) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t len = 0;
    unsigned int cp = 0;
    if ((c & 0xE0) == 0xC0) {
      len = 2;
      cp = c & 0x1Fu;
    } else if ((c & 0xF0) == 0xE0) {
      len = 3;
      cp = c & 0x0Fu;
    } else if ((c & 0xF8) == 0xF0) {
      len = 4;
      cp = c & 0x07u;
    } else {
      return false;
    }
    if (i + len > n) return false;
    for (std::size_t k = 1; k < len; ++k) {
      const auto cc = static_cast<unsigned char>(text[i + k]);
      if ((cc & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (cc & 0x3Fu);
    }
    // Overlong forms, surrogates and values past U+10FFFF are not UTF-8.
    static constexpr unsigned int kMin[5] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < kMin[len] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += len;
  }
  return true;
}

namespace {
void check_count(std::optional<std::size_t>& expected, std::size_t got, const char* field, const char* noun) {
  if (!expected) expected = got;
  if (got != *expected) {
    throw InputError(std::string("field '") + field + "' has " + std::to_string(got) + " points, expected " +
                     std::to_string(*expected) + " (" + noun + ")");
  }
}
}  // namespace

SampleShape sample_shape(int history, int horizon, double dt) {
  return SampleShape{static_cast<std::size_t>(history), static_cast<std::size_t>(horizon), dt};
}

void ShapeCheck::history(std::size_t points) { check_count(shape_.history, points, "history", "the history length"); }

void ShapeCheck::future(std::size_t points) {
  if (points == 0) return;
  check_count(shape_.horizon, points, "future", "the horizon, or none");
}

void ShapeCheck::prediction(std::size_t points) { check_count(shape_.horizon, points, "modes", "the horizon"); }

void ShapeCheck::dt(double seconds) {
  if (!(seconds > 0) || !std::isfinite(seconds)) throw InputError("field 'dt' is " + shown(seconds) + ", not a positive time step");
  if (!shape_.dt) shape_.dt = seconds;
  if (std::abs(seconds - *shape_.dt) > kDtTolerance) {
    throw InputError("field 'dt' is " + shown(seconds) + " s, expected " + shown(*shape_.dt) + " s");
  }
}

int find_record_line(const std::string& path, const std::string& id) {
  try {
    JsonlReader reader(path);
    nlohmann::json j;
    std::string error;
    while (reader.next(j, &error)) {
      const auto it = j.is_object() ? j.find("id") : j.end();
      if (it != j.end() && it->is_string() && it->get<std::string>() == id) return reader.line_number();
      if (it != j.end() && it->is_number_integer() && std::to_string(it->get<long long>()) == id) {
        return reader.line_number();
      }
    }
  } catch (const std::exception&) {
    // The file was read once already; a second failure only loses the line.
  }
  return 0;
}

void UniqueIds::add(const std::string& id, int line) {
  const auto [it, fresh] = lines_.emplace(id, line);
  if (!fresh) {
    throw InputError("field 'id': " + shown_id(id) + " appears again (first at line " + std::to_string(it->second) + ")");
  }
}

}  // namespace trajfuse
