#pragma once
// Tracks: the 2 Hz (or any rate) per-agent time series that every dataset
// source produces and the windows turn into samples, and their CSV form
// (docs/architecture.md, "File formats"):
//
//   source,scene,agent,t,x,y,heading,speed,accel,length,width,type,lane,edge
//
// t in seconds (aligned to integer milliseconds), positions are the vehicle's
// centre in metres, heading in radians counter-clockwise from +x. A field the
// source does not have is left empty.
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace trajfuse {

inline constexpr const char* kTracksCsvFormat = "trajfuse.tracks_csv/1";
inline constexpr const char* kTracksCsvHeader =
    "source,scene,agent,t,x,y,heading,speed,accel,length,width,type,lane,edge";

// Decimals written for each quantity. Values are rounded to these at the
// source (quantize_track_point), so that a written file reads back to the very
// same doubles and samples built before and after a CSV round trip agree.
inline constexpr int kTimeDecimals = 3;      // milliseconds
inline constexpr int kPositionDecimals = 4;  // 0.1 mm
inline constexpr int kHeadingDecimals = 6;   // 1 microradian
inline constexpr int kSpeedDecimals = 4;     // speed and acceleration
inline constexpr int kSizeDecimals = 3;      // length and width, 1 mm

struct TrackPoint {
  std::int64_t t_ms = 0;  // time, integer milliseconds
  double x = 0.0;
  double y = 0.0;
  std::optional<double> heading;  // rad, counter-clockwise from +x
  std::optional<double> speed;    // m/s
  std::optional<double> accel;    // m/s^2
  std::optional<double> length;   // m
  std::optional<double> width;    // m
  std::string lane;               // empty when unknown
  std::string edge;
};

// One agent's uninterrupted time series; points strictly increasing in time.
struct Track {
  std::string source;
  std::string scene;
  std::string agent;
  std::string type;
  std::vector<TrackPoint> points;
};

using TrackSet = std::vector<Track>;

// Rounds a value to `decimals` places exactly as the CSV writes it (and turns
// -0 into 0), so that parse(format(q)) == q.
double quantize(double value, int decimals);
void quantize_track_point(TrackPoint& p);

// Orders tracks by (scene, agent) and each track's points by time: the order
// the CSV is written in, independent of how the tracks were gathered.
void sort_tracks(TrackSet& tracks);

// Writes the header and one row per point, in the order given. Strings that
// hold a comma or a quote are quoted (RFC 4180).
void write_tracks_csv(std::ostream& out, const TrackSet& tracks);
// Same, atomically (the file appears only when complete).
void write_tracks_csv(const std::string& path, const TrackSet& tracks);
std::size_t count_points(const TrackSet& tracks);

// Reads a tracks CSV. The header must be exactly kTracksCsvHeader; rows of one
// (source, scene, agent) may come in any order and are sorted by time. Errors
// (InputError) name the file, line and column: a malformed number, a time not
// aligned to milliseconds, a repeated time, a type that changes within a track.
TrackSet read_tracks_csv(const std::string& path);

// Parses "12.345" seconds into milliseconds; nullopt when not a finite number
// within 1e-6 s of an integer millisecond.
std::optional<std::int64_t> seconds_to_ms(const std::string& text);

}  // namespace trajfuse
