#include "studies/sweep_summary.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/version.hpp"

namespace trajfuse::sim {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// Per scenario x variant: count, mean, min, max of every field over the jobs that have it.
struct Aggregate {
  std::size_t jobs = 0, ok = 0;
  std::vector<std::size_t> n;
  std::vector<double> sum, min, max;
  explicit Aggregate(std::size_t fields)
      : n(fields, 0),
        sum(fields, 0.0),
        min(fields, std::numeric_limits<double>::infinity()),
        max(fields, -std::numeric_limits<double>::infinity()) {}
  void add(const SweepRow& r) {
    ++jobs;
    if (r.status == "ok") ++ok;
    for (std::size_t f = 0; f < n.size(); ++f) {
      if (!r.values[f]) continue;
      const double v = *r.values[f];
      ++n[f];
      sum[f] += v;
      min[f] = std::min(min[f], v);
      max[f] = std::max(max[f], v);
    }
  }
};

using GroupKey = std::pair<std::string, std::string>;  // scenario, variant

std::map<GroupKey, Aggregate> aggregate(const std::vector<SweepRow>& rows, std::size_t fields) {
  std::map<GroupKey, Aggregate> groups;
  for (const auto& r : rows) groups.try_emplace({r.scenario, r.variant}, fields).first->second.add(r);
  return groups;
}

std::string params_text(const Assignment& a) {
  std::string s;
  for (const auto& [k, v] : a) s += (s.empty() ? "" : " ") + k + "=" + v;
  return s;
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

std::optional<double> field_value(const nlohmann::json& doc, const std::string& path) {
  const nlohmann::json* node = &doc;
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t dot = path.find('.', start);
    const std::string part = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (node->is_object()) {
      const auto it = node->find(part);
      if (it == node->end()) return std::nullopt;
      node = &*it;
    } else if (node->is_array() && !part.empty() && std::all_of(part.begin(), part.end(), ::isdigit)) {
      const std::size_t i = std::stoul(part);
      if (i >= node->size()) return std::nullopt;
      node = &(*node)[i];
    } else {
      return std::nullopt;
    }
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  if (node->is_number()) return node->get<double>();
  if (node->is_boolean()) return node->get<bool>() ? 1.0 : 0.0;
  if (node->is_array() || node->is_object()) return static_cast<double>(node->size());
  return std::nullopt;
}

SweepRow read_job_row(const SweepJob& job, const std::string& dir, const std::vector<SweepField>& fields) {
  SweepRow r = failed_job_row(job, "ok", 0, fields.size());
  std::map<std::string, nlohmann::json> docs;
  auto doc = [&](const std::string& file) -> const nlohmann::json& {
    auto it = docs.find(file);
    if (it == docs.end()) {
      const fs::path p = fs::path(dir) / file;
      nlohmann::json j = fs::is_regular_file(p) ? read_json_file(p.string()) : nlohmann::json();
      it = docs.emplace(file, std::move(j)).first;
    }
    return it->second;
  };
  for (std::size_t f = 0; f < fields.size(); ++f) r.values[f] = field_value(doc(fields[f].file), fields[f].path);
  const auto& m = doc("manifest.json");
  if (m.is_object() && m.contains("sumo") && m["sumo"].is_object() && m["sumo"].contains("version") &&
      m["sumo"]["version"].is_string()) {
    r.sumo_version = m["sumo"]["version"].get<std::string>();
  }
  return r;
}

SweepRow failed_job_row(const SweepJob& job, const std::string& status, int exit_code, std::size_t field_count) {
  SweepRow r;
  r.id = job.id;
  r.scenario = job.scenario;
  r.variant = job.variant;
  r.seed = job.seed;
  r.params = job.params;
  r.status = status;
  r.exit_code = exit_code;
  r.values.assign(field_count, std::nullopt);
  return r;
}

Json row_to_json(const SweepRow& r, const std::vector<SweepField>& fields) {
  Json params = Json::object();
  for (const auto& [k, v] : r.params) params[k] = v;
  Json values = Json::object();
  for (std::size_t f = 0; f < fields.size(); ++f) values[fields[f].label] = r.values[f] ? Json(*r.values[f]) : Json();
  return Json{{"id", r.id},         {"scenario", r.scenario}, {"variant", r.variant},
              {"seed", r.seed},     {"params", params},       {"status", r.status},
              {"exit_code", r.exit_code}, {"values", values}, {"sumo_version", r.sumo_version}};
}

SweepRow row_from_json(const nlohmann::json& j, const std::vector<SweepField>& fields, const std::string& where) {
  try {
    SweepRow r;
    r.id = j.at("id").get<std::string>();
    r.scenario = j.at("scenario").get<std::string>();
    r.variant = j.at("variant").get<std::string>();
    r.seed = j.at("seed").get<std::int64_t>();
    for (const auto& [k, v] : j.at("params").items()) r.params.emplace_back(k, v.get<std::string>());
    std::sort(r.params.begin(), r.params.end());
    r.status = j.at("status").get<std::string>();
    r.exit_code = j.at("exit_code").get<int>();
    r.sumo_version = j.at("sumo_version").get<std::string>();
    for (const auto& f : fields) {
      const auto& v = j.at("values").at(f.label);
      r.values.push_back(v.is_null() ? std::nullopt : std::optional<double>(v.get<double>()));
    }
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(where + ": malformed job record: " + e.what());
  }
}

Json fields_to_json(const std::vector<SweepField>& fields) {
  Json a = Json::array();
  for (const auto& f : fields) a.push_back({{"label", f.label}, {"file", f.file}, {"path", f.path}});
  return a;
}

std::vector<SweepField> fields_from_json(const nlohmann::json& j, const std::string& where) {
  std::vector<SweepField> out;
  try {
    for (const auto& f : j) out.push_back({f.at("label").get<std::string>(), f.at("file").get<std::string>(),
                                           f.at("path").get<std::string>()});
  } catch (const nlohmann::json::exception& e) {
    throw InputError(where + ": malformed summary fields: " + e.what());
  }
  return out;
}

void write_sweep_summary(const std::string& dir, const SweepSummaryHeader& h, std::vector<SweepRow> rows) {
  std::sort(rows.begin(), rows.end(), [](const SweepRow& a, const SweepRow& b) { return a.id < b.id; });
  const std::size_t nf = h.fields.size();
  const auto groups = aggregate(rows, nf);
  std::size_t ok = 0;
  std::set<std::string> sumo_versions, param_keys;
  for (const auto& r : rows) {
    ok += r.status == "ok";
    if (!r.sumo_version.empty()) sumo_versions.insert(r.sumo_version);
    for (const auto& [k, v] : r.params) param_keys.insert(k);
  }

  // summary.json
  Json j;
  j["format"] = kSweepSummaryFormat;
  j["sweep"] = h.name;
  j["command"] = h.command;
  j["provenance"] = {{"trajfuse_version", kVersion},
                     {"git_commit", kGitCommit},
                     {"build_type", kBuildType},
                     {"config_hash", h.config_hash},
                     {"sumo_versions", sumo_versions}};
  j["fields"] = fields_to_json(h.fields);
  j["counts"] = {{"jobs", rows.size()}, {"ok", ok}, {"failed", rows.size() - ok}};
  Json jobs = Json::array();
  for (const auto& r : rows) {
    Json row = row_to_json(r, h.fields);
    row.erase("sumo_version");
    jobs.push_back(std::move(row));
  }
  j["jobs"] = std::move(jobs);
  Json gs = Json::array();
  for (const auto& [key, g] : groups) {
    Json fs_json = Json::object();
    for (std::size_t f = 0; f < nf; ++f) {
      fs_json[h.fields[f].label] =
          g.n[f] == 0 ? Json{{"n", 0}, {"mean", nullptr}, {"min", nullptr}, {"max", nullptr}}
                      : Json{{"n", g.n[f]}, {"mean", g.sum[f] / static_cast<double>(g.n[f])}, {"min", g.min[f]}, {"max", g.max[f]}};
    }
    gs.push_back({{"scenario", key.first}, {"variant", key.second}, {"jobs", g.jobs}, {"ok", g.ok},
                  {"failed", g.jobs - g.ok}, {"fields", fs_json}});
  }
  j["groups"] = std::move(gs);
  write_text_file_atomic((fs::path(dir) / "summary.json").string(), dump_json(j) + "\n");

  // summary.csv: one line a job.
  std::ostringstream csv;
  csv << "id,scenario,variant,seed";
  for (const auto& k : param_keys) csv << ',' << csv_cell(k);
  csv << ",status,exit_code";
  for (const auto& f : h.fields) csv << ',' << csv_cell(f.label);
  csv << '\n';
  for (const auto& r : rows) {
    csv << csv_cell(r.id) << ',' << csv_cell(r.scenario) << ',' << csv_cell(r.variant) << ',' << r.seed;
    for (const auto& k : param_keys) {
      const auto it = std::find_if(r.params.begin(), r.params.end(), [&](const auto& kv) { return kv.first == k; });
      csv << ',' << (it == r.params.end() ? "" : csv_cell(it->second));
    }
    csv << ',' << r.status << ',' << r.exit_code;
    for (const auto& v : r.values) csv << ',' << (v ? format_double(*v) : "");
    csv << '\n';
  }
  write_text_file_atomic((fs::path(dir) / "summary.csv").string(), csv.str());

  // summary.md: the groups, then every job.
  std::ostringstream md;
  md << "# Sweep " << h.name << "\n\n"
     << rows.size() << " jobs (`trajfuse " << h.command << "`), " << ok << " ok, " << rows.size() - ok
     << " failed. Config hash `" << h.config_hash.substr(0, 16) << "`.\n\n";
  md << "## Per scenario and variant (mean [min, max] over the jobs that have the field)\n\n| scenario | variant | jobs | failed |";
  for (const auto& f : h.fields) md << ' ' << f.label << " |";
  md << "\n|---|---|---:|---:|";
  for (std::size_t f = 0; f < nf; ++f) md << "---:|";
  md << '\n';
  for (const auto& [key, g] : groups) {
    md << "| " << key.first << " | " << (key.second.empty() ? "-" : key.second) << " | " << g.jobs << " | "
       << g.jobs - g.ok << " |";
    for (std::size_t f = 0; f < nf; ++f) {
      if (g.n[f] == 0) {
        md << " - |";
      } else {
        md << ' ' << short_number(g.sum[f] / static_cast<double>(g.n[f])) << " [" << short_number(g.min[f]) << ", "
           << short_number(g.max[f]) << "] |";
      }
    }
    md << '\n';
  }
  md << "\n## Jobs\n\n| job | parameters | status |";
  for (const auto& f : h.fields) md << ' ' << f.label << " |";
  md << "\n|---|---|---|";
  for (std::size_t f = 0; f < nf; ++f) md << "---:|";
  md << '\n';
  for (const auto& r : rows) {
    md << "| " << r.id << " | " << (r.params.empty() ? "-" : params_text(r.params)) << " | " << r.status
       << (r.status == "ok" ? "" : " (exit " + std::to_string(r.exit_code) + ")") << " |";
    for (const auto& v : r.values) md << ' ' << (v ? short_number(*v) : "-") << " |";
    md << '\n';
  }
  write_text_file_atomic((fs::path(dir) / "summary.md").string(), md.str());
}

}  // namespace trajfuse::sim
