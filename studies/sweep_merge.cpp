#include "studies/sweep_merge.hpp"

#include <filesystem>
#include <map>
#include <set>

#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "studies/sweep_runner.hpp"
#include "studies/sweep_summary.hpp"

namespace trajfuse::sim {

namespace fs = std::filesystem;

namespace {

struct ShardRecord {
  std::string dir;
  nlohmann::json doc;
  int index = 0;
  int count = 0;
};

std::string list_text(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& i : items) s += (s.empty() ? "" : ", ") + i;
  return s;
}

}  // namespace

MergeResult merge_sweeps(const std::vector<std::string>& dirs, const std::string& out_dir) {
  if (dirs.empty()) throw InputError("give the shard folders to merge");
  std::vector<ShardRecord> shards;
  std::vector<std::string> unfinished;
  for (const auto& d : dirs) {
    const fs::path rec = fs::path(d) / "sweep.json";
    if (!fs::is_regular_file(rec)) {
      // A shard that never ran has no folder (or an empty one), one still
      // running has its jobs/: both are unfinished (exit 3, named). A folder
      // holding other things is a wrong argument (exit 2).
      std::error_code ec;
      if (fs::is_directory(d, ec) && !fs::is_empty(d, ec) && !fs::is_directory(fs::path(d) / "jobs", ec)) {
        throw InputError(d + ": is not a sweep shard folder (no sweep.json, no jobs/)");
      }
      unfinished.push_back(d);
      continue;
    }
    ShardRecord s;
    s.dir = d;
    s.doc = read_json_file(rec.string());
    try {
      if (s.doc.at("format").get<std::string>() != kSweepRecordFormat) {
        throw InputError(rec.string() + ": format is not " + kSweepRecordFormat);
      }
      s.index = s.doc.at("shard").at("index").get<int>();
      s.count = s.doc.at("shard").at("count").get<int>();
    } catch (const nlohmann::json::exception& e) {
      throw InputError(rec.string() + ": malformed sweep record: " + e.what());
    }
    shards.push_back(std::move(s));
  }
  if (shards.empty()) {
    throw RuntimeFailure("no shard has finished: no sweep.json in " + list_text(unfinished));
  }
  const ShardRecord& first = shards.front();
  const std::string hash = first.doc.value("config_hash", "");
  std::map<int, std::string> seen;
  for (const auto& s : shards) {
    if (s.doc.value("config_hash", "") != hash) {
      throw InputError(s.dir + ": is a shard of another sweep than " + first.dir + " (config hashes differ)");
    }
    if (s.count != first.count) {
      throw InputError(s.dir + ": is shard " + std::to_string(s.index) + "/" + std::to_string(s.count) + ", but " +
                       first.dir + " is one of " + std::to_string(first.count));
    }
    const auto [it, fresh] = seen.emplace(s.index, s.dir);
    if (!fresh) throw InputError("shard " + std::to_string(s.index) + " is given twice: " + it->second + " and " + s.dir);
  }
  std::vector<std::string> missing;
  for (int i = 0; i < first.count; ++i) {
    if (!seen.count(i)) missing.push_back(std::to_string(i));
  }
  if (!missing.empty()) {
    std::string msg = "missing shards " + list_text(missing) + " of " + std::to_string(first.count) + " (sweep '" +
                      first.doc.value("sweep", "") + "')";
    if (!unfinished.empty()) msg += "; unfinished (no sweep.json): " + list_text(unfinished);
    throw RuntimeFailure(msg);
  }

  const std::string where0 = (fs::path(first.dir) / "sweep.json").string();
  std::vector<SweepField> fields;
  std::vector<SweepRow> rows;
  std::set<std::string> ids;
  MergeResult result;
  std::string where = where0;
  try {
    fields = fields_from_json(first.doc.at("fields"), where0);
    for (const auto& s : shards) {
      where = (fs::path(s.dir) / "sweep.json").string();
      for (const auto& j : s.doc.at("jobs")) {
        SweepRow r = row_from_json(j, fields, where);
        if (!ids.insert(r.id).second) throw InputError(where + ": job " + r.id + " appears in two shards");
        if (r.status != "ok") result.failed_jobs.push_back(r.id + " (shard " + std::to_string(s.index) + ")");
        rows.push_back(std::move(r));
      }
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(where + ": malformed sweep record: " + e.what());
  }
  const std::size_t expected = first.doc.value("jobs_in_sweep", std::size_t{0});
  if (rows.size() != expected) {
    throw InputError("the shards hold " + std::to_string(rows.size()) + " jobs, the sweep has " +
                     std::to_string(expected));
  }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (!fs::is_directory(out_dir)) throw InputError(out_dir + ": cannot create the output folder: " + ec.message());
  write_sweep_summary(out_dir,
                      SweepSummaryHeader{first.doc.value("sweep", ""), first.doc.value("command", ""), hash, fields},
                      rows);
  result.jobs = rows.size();
  return result;
}

}  // namespace trajfuse::sim
