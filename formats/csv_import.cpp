#include "formats/csv_import.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <tuple>

#include "predictor/errors.hpp"
#include "predictor/math.hpp"
#include "predictor/path_guard.hpp"
#include "predictor/validation.hpp"

namespace trajfuse {

namespace {

constexpr double kMaxAbsTimeMs = 1e17;

// Splits one CSV line (RFC 4180 quotes, no embedded newlines).
std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field.push_back('"');
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field.push_back(c);
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(field);
      field.clear();
    } else if (c != '\r') {
      field.push_back(c);
    }
  }
  out.push_back(field);
  return out;
}

struct Row {
  std::string scene, agent, type;
  TrackPoint point;
  int line = 0;
};

class CsvRowReader {
 public:
  CsvRowReader(const CsvImportRequest& req, const CsvImportConfig& config) : req_(req), config_(config) {
    check_input_file(req.path, "--tracks");
    in_.open(req.path);
    if (!in_) throw InputError(req.path + ": cannot read the tracks file");
    std::string header;
    if (!std::getline(in_, header)) throw InputError(req.path + ": empty file (expected a header line)");
    line_ = 1;
    const auto names = split_csv_line(header);
    // A repeated column name would silently map to its first occurrence.
    std::set<std::string> unique_names;
    for (const auto& n : names) {
      if (!unique_names.insert(n).second) {
        throw InputError(req.path + ":1: column " + shown_id(n) + " appears twice in the header");
      }
    }
    auto column = [&](const std::string& quantity, const std::string& name) -> int {
      if (name.empty()) return -1;
      const auto it = std::find(names.begin(), names.end(), name);
      if (it == names.end()) {
        throw InputError(req.path + ":1: column '" + name + "' (mapped to " + quantity +
                         ") is not in the header; map columns with --columns quantity=column");
      }
      return static_cast<int>(it - names.begin());
    };
    const CsvColumns& c = config.columns;
    scene_ = column("scene", c.scene);
    agent_ = column("agent", c.agent);
    time_ = column("time", c.time);
    x_ = column("x", c.x);
    y_ = column("y", c.y);
    heading_ = column("heading", c.heading);
    speed_ = column("speed", c.speed);
    vx_ = column("vx", c.vx);
    vy_ = column("vy", c.vy);
    length_ = column("length", c.length);
    width_ = column("width", c.width);
    type_ = column("type", c.type);
    columns_ = names;
    default_scene_ = req.scene.empty() ? std::filesystem::path(req.path).stem().string() : req.scene;
  }

  bool next(Row& row) {
    std::string line;
    while (std::getline(in_, line)) {
      ++line_;
      if (line.empty() || line == "\r") continue;
      fields_ = split_csv_line(line);
      if (fields_.size() != columns_.size()) {
        fail("", "has " + std::to_string(fields_.size()) + " fields, the header " + std::to_string(columns_.size()));
      }
      row = Row{};
      current_ = &row;
      row.line = line_;
      row.scene = scene_ >= 0 ? text(scene_) : default_scene_;
      row.agent = text(agent_);
      if (row.agent.empty()) fail(columns_[static_cast<std::size_t>(agent_)], "is empty");
      row.type = type_ >= 0 ? text(type_) : "";
      const double t = number(time_);
      const double ms = config_.time_unit == "s" ? t * 1000.0 : t;
      if (std::abs(ms - std::round(ms)) > 1e-6) fail(columns_[static_cast<std::size_t>(time_)], "is not a whole millisecond");
      // Beyond 1e17 ms (3 million years) llround overflows; a span limit
      // (import_csv_tracks) catches anything far smaller than this.
      if (std::abs(ms) > kMaxAbsTimeMs) fail(columns_[static_cast<std::size_t>(time_)], "is out of range");
      row.point.t_ms = static_cast<std::int64_t>(std::llround(ms));
      row.point.x = number(x_);
      row.point.y = number(y_);
      row.point.heading = optional(heading_);
      row.point.speed = optional(speed_);
      if (!row.point.speed && vx_ >= 0) {
        const auto vx = optional(vx_), vy = optional(vy_);
        if (vx && vy) row.point.speed = std::hypot(*vx, *vy);
      }
      row.point.length = optional(length_);
      row.point.width = optional(width_);
      check_row();
      return true;
    }
    return false;
  }

  std::string where(int line) const { return req_.path + ":" + std::to_string(line); }

 private:
  // Ids end up in JSON, which must be UTF-8: a stray 0xFF byte is the
  // row's fault, not a JSON library's.
  std::string text(int col) const {
    const std::string& s = fields_[static_cast<std::size_t>(col)];
    if (!is_valid_utf8(s)) fail(columns_[static_cast<std::size_t>(col)], "is not valid UTF-8 text");
    return s;
  }
  [[noreturn]] void fail(const std::string& column, const std::string& what) const {
    throw InputError(where(line_) + (column.empty() ? ": row " : ": column '" + column + "' ") + what);
  }
  double parse(int col) const {
    const std::string& s = fields_[static_cast<std::size_t>(col)];
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != s.size() || !std::isfinite(v)) {
      fail(columns_[static_cast<std::size_t>(col)], "'" + s + "' is not a finite number");
    }
    return v;
  }
  double number(int col) const { return parse(col); }
  // The track-row checks every importer shares (predictor/validation.hpp).
  void check_row() const {
    try {
      const TrackPoint& p = current_->point;
      check_track_row(p.x, p.y, p.heading, p.speed, p.length, p.width);
    } catch (const InputError& e) {
      throw InputError(where(line_) + ": " + e.what());
    }
  }
  std::optional<double> optional(int col) const {
    if (col < 0 || fields_[static_cast<std::size_t>(col)].empty()) return std::nullopt;
    return parse(col);
  }

  const CsvImportRequest& req_;
  const CsvImportConfig& config_;
  const Row* current_ = nullptr;
  std::ifstream in_;
  int line_ = 0;
  std::vector<std::string> columns_, fields_;
  std::string default_scene_;
  int scene_ = -1, agent_ = -1, time_ = -1, x_ = -1, y_ = -1, heading_ = -1, speed_ = -1, vx_ = -1, vy_ = -1,
      length_ = -1, width_ = -1, type_ = -1;
};

std::optional<double> lerp(const std::optional<double>& a, const std::optional<double>& b, double w) {
  if (!a || !b) return std::nullopt;
  return (1.0 - w) * *a + w * *b;
}

}  // namespace

std::vector<std::vector<TrackPoint>> resample_points(const std::vector<TrackPoint>& rows, std::int64_t origin_ms,
                                                     std::int64_t period_ms, double max_gap_ms) {
  std::vector<std::vector<TrackPoint>> pieces;
  if (rows.empty()) return pieces;
  // run[i]: how many gaps lie before row i; grid points of one piece all come
  // from rows of one run, so a piece never spans a gap.
  std::vector<std::size_t> run(rows.size(), 0);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    run[i] = run[i - 1] + (static_cast<double>(rows[i].t_ms - rows[i - 1].t_ms) > max_gap_ms ? 1 : 0);
  }
  const std::int64_t first = rows.front().t_ms;
  const std::int64_t k = first <= origin_ms ? 0 : (first - origin_ms + period_ms - 1) / period_ms;
  std::vector<TrackPoint> current;
  std::size_t current_run = 0;
  std::size_t i = 0;  // rows[i].t_ms <= t < rows[i + 1].t_ms
  for (std::int64_t t = origin_ms + k * period_ms; t <= rows.back().t_ms; t += period_ms) {
    while (i + 1 < rows.size() && rows[i + 1].t_ms <= t) ++i;
    TrackPoint p;
    if (rows[i].t_ms == t) {
      p = rows[i];
    } else {
      const TrackPoint& a = rows[i];
      const TrackPoint& b = rows[i + 1];
      if (run[i + 1] != run[i]) {
        // t falls inside a gap: go straight to the last grid time before the
        // row after it (the loop's step then reaches the first one at or
        // after it), so a gap of any length costs nothing.
        const std::int64_t skip = (b.t_ms - t) / period_ms;
        if (skip > 1) t += (skip - 1) * period_ms;
        continue;
      }
      const double w = static_cast<double>(t - a.t_ms) / static_cast<double>(b.t_ms - a.t_ms);
      p.t_ms = t;
      p.x = (1.0 - w) * a.x + w * b.x;
      p.y = (1.0 - w) * a.y + w * b.y;
      if (a.heading && b.heading) p.heading = wrap_angle(*a.heading + w * wrap_angle(*b.heading - *a.heading));
      p.speed = lerp(a.speed, b.speed, w);
      p.accel = lerp(a.accel, b.accel, w);
      p.length = lerp(a.length, b.length, w);
      p.width = lerp(a.width, b.width, w);
    }
    if (!current.empty() && run[i] != current_run) {
      pieces.push_back(std::move(current));
      current.clear();
    }
    current_run = run[i];
    quantize_track_point(p);
    current.push_back(p);
  }
  if (!current.empty()) pieces.push_back(std::move(current));
  return pieces;
}

CsvImportResult import_csv_tracks(const CsvImportRequest& request, const CsvImportConfig& config,
                                  double dt_seconds) {
  if (!(request.rate_hz > 0) || !std::isfinite(request.rate_hz)) throw InputError("--rate must be a positive number (Hz)");
  CsvRowReader reader(request, config);
  CsvImportResult result;
  // (scene, agent) -> rows; the first line of each for messages.
  std::map<std::pair<std::string, std::string>, std::vector<TrackPoint>> by_agent;
  std::map<std::pair<std::string, std::string>, std::string> types;
  std::map<std::string, std::int64_t> scene_start;
  // Earliest and latest row of each scene, with their lines, for the span limit.
  struct Span {
    std::int64_t first_ms, last_ms;
    int first_line, last_line;
  };
  std::map<std::string, Span> spans;
  Row row;
  std::map<std::tuple<std::string, std::string, std::int64_t>, int> seen;  // for repeated times
  while (reader.next(row)) {
    ++result.stats.rows;
    if (!config.types.empty() && std::find(config.types.begin(), config.types.end(), row.type) == config.types.end()) {
      continue;
    }
    ++result.stats.rows_kept;
    const auto key = std::make_pair(row.scene, row.agent);
    const auto [it, fresh] = seen.emplace(std::make_tuple(row.scene, row.agent, row.point.t_ms), row.line);
    if (!fresh) {
      throw InputError(reader.where(row.line) + ": agent " + shown_id(row.agent) + " has a second row at t = " +
                       std::to_string(row.point.t_ms) + " ms (first at line " + std::to_string(it->second) + ")");
    }
    auto [type_it, new_agent] = types.emplace(key, row.type);
    if (!new_agent && type_it->second != row.type) {
      throw InputError(reader.where(row.line) + ": agent " + shown_id(row.agent) + " changes type from " + shown_id(type_it->second) +
                       " to " + shown_id(row.type));
    }
    by_agent[key].push_back(row.point);
    auto [start, new_scene] = scene_start.emplace(row.scene, row.point.t_ms);
    if (!new_scene) start->second = std::min(start->second, row.point.t_ms);
    Span& span = spans.try_emplace(row.scene, Span{row.point.t_ms, row.point.t_ms, row.line, row.line}).first->second;
    if (row.point.t_ms < span.first_ms) span = {row.point.t_ms, span.last_ms, row.line, span.last_line};
    if (row.point.t_ms > span.last_ms) span = {span.first_ms, row.point.t_ms, span.first_line, row.line};
    if (span.last_ms - span.first_ms > kMaxSceneSpanMs) {
      // One stray value (an epoch in microseconds among milliseconds) would
      // otherwise make a grid of billions of points.
      const int other = row.line == span.last_line ? span.first_line : span.last_line;
      throw InputError(reader.where(row.line) + ": column '" + config.columns.time + "' (time) puts scene " +
                       shown_id(row.scene) + " over " + std::to_string((span.last_ms - span.first_ms) / 3600000) +
                       " h from its row at line " + std::to_string(other) + "; a scene may span at most " +
                       std::to_string(kMaxSceneSpanMs / 3600000) + " h (check the time unit, --config csv.time_unit)");
    }
  }
  const auto period_ms = static_cast<std::int64_t>(std::llround(dt_seconds * 1000.0));
  const double max_gap_ms = config.max_gap_periods * 1000.0 / request.rate_hz;
  for (auto& [key, points] : by_agent) {
    std::sort(points.begin(), points.end(), [](const TrackPoint& a, const TrackPoint& b) { return a.t_ms < b.t_ms; });
    for (std::size_t i = 1; i < points.size(); ++i) {
      if (static_cast<double>(points[i].t_ms - points[i - 1].t_ms) > max_gap_ms) ++result.stats.gaps;
    }
    for (auto& piece : resample_points(points, scene_start.at(key.first), period_ms, max_gap_ms)) {
      Track t;
      t.source = request.source;
      t.scene = key.first;
      t.agent = key.second;
      t.type = types.at(key);
      result.stats.points += piece.size();
      t.points = std::move(piece);
      result.tracks.push_back(std::move(t));
    }
  }
  result.stats.agents = by_agent.size();
  result.stats.scenes = scene_start.size();
  result.stats.tracks = result.tracks.size();
  return result;
}

}  // namespace trajfuse
