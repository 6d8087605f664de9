#pragma once
// Generic recorded tracks (INTERACTION, highD, Argoverse-style CSV, fleet
// logs) -> tracks on the samples' clock: rows at any rate are resampled to
// the windows' dt (2 Hz) by linear interpolation in time between the two
// rows that bracket each grid time, never across a gap (two rows of one agent
// further apart than max_gap_periods / rate). Grid times are the scene's
// first row time plus multiples of dt, shared by every agent of the scene.
#include <cstdint>
#include <string>
#include <vector>

#include "formats/import_config.hpp"
#include "formats/tracks_csv.hpp"

namespace trajfuse {

inline constexpr const char* kCsvSource = "csv";
// Longest time span of one scene (its earliest to its latest row): one day.
// A longer span is a wrong time unit or a stray value, never a recording
// that fits in memory at 2 Hz per agent; it is exit 2 naming the row.
inline constexpr std::int64_t kMaxSceneSpanMs = 24LL * 3600 * 1000;

struct CsvImportRequest {
  std::string path;
  double rate_hz = 0.0;       // the recording's nominal rate
  std::string scene;          // scene name when the file has no scene column ("" = file stem)
  std::string source = kCsvSource;
};

struct CsvImportStats {
  std::size_t rows = 0;
  std::size_t rows_kept = 0;     // after the type filter
  std::size_t agents = 0;
  std::size_t scenes = 0;
  std::size_t gaps = 0;          // gaps found between consecutive rows of an agent
  std::size_t tracks = 0;        // resampled pieces
  std::size_t points = 0;        // resampled points
};

struct CsvImportResult {
  TrackSet tracks;  // sorted by scene, agent, time
  CsvImportStats stats;
};

// Reads and resamples. InputError names the file and line (and column) of a
// missing column, a bad number, a repeated time of one agent.
CsvImportResult import_csv_tracks(const CsvImportRequest& request, const CsvImportConfig& config,
                                  double dt_seconds);

// The resampling itself, on one agent's rows sorted by time (t_ms strictly
// increasing): grid times origin_ms + k * period_ms inside the rows' span,
// cut into pieces at gaps (rows more than max_gap_ms apart). Heading is
// interpolated along the shorter arc; other fields linearly; a field missing
// on either bracketing row stays missing.
std::vector<std::vector<TrackPoint>> resample_points(const std::vector<TrackPoint>& rows, std::int64_t origin_ms,
                                                     std::int64_t period_ms, double max_gap_ms);

}  // namespace trajfuse
