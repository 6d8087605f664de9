#include "formats/tracks_csv.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <ostream>
#include <tuple>

#include "formats/csv_field.hpp"
#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/path_guard.hpp"
#include "predictor/validation.hpp"

namespace trajfuse {

namespace {

constexpr int kNumColumns = 14;
constexpr const char* kColumns[kNumColumns] = {"source", "scene", "agent",  "t",      "x",
                                                "y",      "heading", "speed", "accel", "length",
                                                "width",  "type",  "lane",   "edge"};
enum Column { kSource, kScene, kAgent, kT, kX, kY, kHeading, kSpeed, kAccel, kLength, kWidth, kType, kLane, kEdge };

double pow10(int decimals) {
  double p = 1.0;
  for (int i = 0; i < decimals; ++i) p *= 10.0;
  return p;
}

void append_number(std::string& out, double value, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, quantize(value, decimals));
  out += buf;
}

void append_optional(std::string& out, const std::optional<double>& value, int decimals) {
  if (value) append_number(out, *value, decimals);
}


// Splits one CSV line (RFC 4180 quoting, no embedded line breaks).
bool split_csv_line(const std::string& line, std::vector<std::string>& fields) {
  fields.clear();
  std::string cur;
  bool quoted = false;
  bool was_quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          cur.push_back('"');
          ++i;
        } else {
          quoted = false;
        }
      } else {
        cur.push_back(c);
      }
    } else if (c == '"' && cur.empty() && !was_quoted) {
      quoted = true;
      was_quoted = true;
    } else if (c == ',') {
      fields.push_back(std::move(cur));
      cur.clear();
      was_quoted = false;
    } else if (c == '\r' && i + 1 == line.size()) {
      // tolerate CRLF line ends
    } else {
      if (was_quoted) return false;  // text after a closing quote
      cur.push_back(c);
    }
  }
  if (quoted) return false;
  fields.push_back(std::move(cur));
  return true;
}

std::optional<double> parse_double(const std::string& text) {
  if (text.empty()) return std::nullopt;
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace

double quantize(double value, int decimals) {
  const double scale = pow10(decimals);
  const double q = std::round(value * scale) / scale;
  return q == 0.0 ? 0.0 : q;  // no "-0.0000" in files
}

void quantize_track_point(TrackPoint& p) {
  p.x = quantize(p.x, kPositionDecimals);
  p.y = quantize(p.y, kPositionDecimals);
  auto q = [](std::optional<double>& v, int d) {
    if (v) v = quantize(*v, d);
  };
  q(p.heading, kHeadingDecimals);
  q(p.speed, kSpeedDecimals);
  q(p.accel, kSpeedDecimals);
  q(p.length, kSizeDecimals);
  q(p.width, kSizeDecimals);
}

void sort_tracks(TrackSet& tracks) {
  for (auto& t : tracks) {
    std::sort(t.points.begin(), t.points.end(),
              [](const TrackPoint& a, const TrackPoint& b) { return a.t_ms < b.t_ms; });
  }
  std::sort(tracks.begin(), tracks.end(), [](const Track& a, const Track& b) {
    return std::tie(a.scene, a.agent, a.source) < std::tie(b.scene, b.agent, b.source);
  });
}

std::size_t count_points(const TrackSet& tracks) {
  std::size_t n = 0;
  for (const auto& t : tracks) n += t.points.size();
  return n;
}

void write_tracks_csv(std::ostream& out, const TrackSet& tracks) {
  out << kTracksCsvHeader << '\n';
  std::string row;
  for (const auto& track : tracks) {
    for (const auto& p : track.points) {
      row.clear();
      append_csv_field(row, track.source);
      row.push_back(',');
      append_csv_field(row, track.scene);
      row.push_back(',');
      append_csv_field(row, track.agent);
      row.push_back(',');
      append_number(row, static_cast<double>(p.t_ms) / 1000.0, kTimeDecimals);
      row.push_back(',');
      append_number(row, p.x, kPositionDecimals);
      row.push_back(',');
      append_number(row, p.y, kPositionDecimals);
      row.push_back(',');
      append_optional(row, p.heading, kHeadingDecimals);
      row.push_back(',');
      append_optional(row, p.speed, kSpeedDecimals);
      row.push_back(',');
      append_optional(row, p.accel, kSpeedDecimals);
      row.push_back(',');
      append_optional(row, p.length, kSizeDecimals);
      row.push_back(',');
      append_optional(row, p.width, kSizeDecimals);
      row.push_back(',');
      append_csv_field(row, track.type);
      row.push_back(',');
      append_csv_field(row, p.lane);
      row.push_back(',');
      append_csv_field(row, p.edge);
      row.push_back('\n');
      out << row;
    }
  }
}

void write_tracks_csv(const std::string& path, const TrackSet& tracks) {
  AtomicFileWriter w(path);
  write_tracks_csv(w.stream(), tracks);
  w.commit();
}

std::optional<std::int64_t> seconds_to_ms(const std::string& text) {
  const auto v = parse_double(text);
  if (!v) return std::nullopt;
  const double ms = *v * 1000.0;
  const double r = std::round(ms);
  if (std::abs(ms - r) > 1e-3 || std::abs(r) > 9e15) return std::nullopt;
  return static_cast<std::int64_t>(r);
}

TrackSet read_tracks_csv(const std::string& path) {
  check_input_file(path, "tracks CSV");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open for reading");
  std::string line;
  int line_no = 0;
  if (!std::getline(in, line)) throw InputError(path + ":1: empty file, expected the tracks CSV header");
  ++line_no;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != kTracksCsvHeader) {
    throw InputError(path + ":1: header must be '" + std::string(kTracksCsvHeader) + "'");
  }

  std::map<std::tuple<std::string, std::string, std::string>, std::size_t> index;
  TrackSet tracks;
  std::vector<std::string> f;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = path + ":" + std::to_string(line_no);
    if (!split_csv_line(line, f)) throw InputError(where + ": malformed quoting");
    if (f.size() != kNumColumns) {
      throw InputError(where + ": expected " + std::to_string(kNumColumns) + " fields, found " +
                       std::to_string(f.size()));
    }
    auto bad = [&](int col, const std::string& what) {
      throw InputError(where + ": column '" + kColumns[col] + "' " + what);
    };
    for (int col : {kScene, kAgent, kT, kX, kY}) {
      if (f[col].empty()) bad(col, "must not be empty");
    }
    TrackPoint p;
    const auto t = seconds_to_ms(f[kT]);
    if (!t) bad(kT, "must be a time in seconds aligned to integer milliseconds, got '" + f[kT] + "'");
    p.t_ms = *t;
    auto required = [&](int col) {
      const auto v = parse_double(f[col]);
      if (!v) bad(col, "must be a finite number, got '" + f[col] + "'");
      return *v;
    };
    auto optional = [&](int col) -> std::optional<double> {
      if (f[col].empty()) return std::nullopt;
      return required(col);
    };
    p.x = required(kX);
    p.y = required(kY);
    p.heading = optional(kHeading);
    p.speed = optional(kSpeed);
    p.accel = optional(kAccel);
    p.length = optional(kLength);
    p.width = optional(kWidth);
    try {
      check_track_row(p.x, p.y, p.heading, p.speed, p.length, p.width);
    } catch (const InputError& e) {
      throw InputError(where + ": " + e.what());
    }
    for (int col : {kSource, kScene, kAgent, kType, kLane, kEdge}) {
      if (!is_valid_utf8(f[col])) bad(col, "is not valid UTF-8 text");
    }
    p.lane = f[kLane];
    p.edge = f[kEdge];

    auto key = std::make_tuple(f[kSource], f[kScene], f[kAgent]);
    auto it = index.find(key);
    if (it == index.end()) {
      it = index.emplace(key, tracks.size()).first;
      Track track;
      track.source = f[kSource];
      track.scene = f[kScene];
      track.agent = f[kAgent];
      track.type = f[kType];
      tracks.push_back(std::move(track));
    }
    Track& track = tracks[it->second];
    if (track.type != f[kType]) bad(kType, "changes within the track of agent " + shown_id(track.agent));
    track.points.push_back(std::move(p));
  }

  sort_tracks(tracks);
  for (const auto& track : tracks) {
    for (std::size_t i = 1; i < track.points.size(); ++i) {
      if (track.points[i].t_ms == track.points[i - 1].t_ms) {
        throw InputError(path + ": agent " + shown_id(track.agent) + " in scene " + shown_id(track.scene) +
                         " has two rows at t=" + std::to_string(track.points[i].t_ms) + " ms");
      }
    }
  }
  return tracks;
}

}  // namespace trajfuse
