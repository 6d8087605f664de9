#pragma once
// The summary of a sweep over all its jobs: summary.json
// (trajfuse.sweep-summary/1), summary.md and summary.csv. It is built from
// per-job rows sorted by id, from nothing that depends on the machine, the
// shard or the order jobs finished in, so a single-machine sweep and the merge
// of its shards write the same bytes.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "studies/sweep_grid.hpp"

namespace trajfuse::sim {

inline constexpr const char* kSweepSummaryFormat = "trajfuse.sweep-summary/1";

struct SweepRow {
  std::string id;
  std::string scenario;
  std::string variant;
  std::int64_t seed = 0;
  Assignment params;
  std::string status = "ok";  // ok | failed | timeout
  int exit_code = 0;          // of the last attempt
  std::vector<std::optional<double>> values;  // one per summary field; empty when absent
  std::string sumo_version;   // from the job's manifest, "" when it has none
};

// What is common to every row: the sweep's identity and what to tabulate.
struct SweepSummaryHeader {
  std::string name;
  std::string command;
  std::string config_hash;
  std::vector<SweepField> fields;
};

// The row of a finished job, read from the files in its folder.
SweepRow read_job_row(const SweepJob& job, const std::string& dir, const std::vector<SweepField>& fields);

// The row of a job that failed.
SweepRow failed_job_row(const SweepJob& job, const std::string& status, int exit_code, std::size_t field_count);

// A value at a dotted path (an element of a list by its index): a number as
// is, true/false as 1/0, a list or mapping as its size; empty when absent.
std::optional<double> field_value(const nlohmann::json& doc, const std::string& path);

nlohmann::ordered_json row_to_json(const SweepRow& row, const std::vector<SweepField>& fields);
// Throws InputError naming `where` for a malformed row.
SweepRow row_from_json(const nlohmann::json& j, const std::vector<SweepField>& fields, const std::string& where);

nlohmann::ordered_json fields_to_json(const std::vector<SweepField>& fields);
std::vector<SweepField> fields_from_json(const nlohmann::json& j, const std::string& where);

// Writes summary.json, summary.md and summary.csv into `dir` (each atomically).
// `rows` are sorted by id here.
void write_sweep_summary(const std::string& dir, const SweepSummaryHeader& header, std::vector<SweepRow> rows);

}  // namespace trajfuse::sim
