// trajfuse import nuscenes|csv: recorded data -> samples (docs/datasets.md).
// Writes the samples JSONL, a manifest next to it (<out>.manifest.json unless
// --manifest) and, on request, the tracks CSV; all atomically.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <string>

#include "apps/command.hpp"
#include "formats/csv_import.hpp"
#include "common/hash.hpp"
#include "formats/import_config.hpp"
#include "formats/nuscenes_agents.hpp"
#include "formats/nuscenes_reader.hpp"
#include "formats/nuscenes_splits.hpp"
#include "formats/windows.hpp"
#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/path_guard.hpp"
#include "predictor/sample_json.hpp"
#include "predictor/validation.hpp"
#include "predictor/version.hpp"

namespace trajfuse::cli {

namespace {

using Json = nlohmann::ordered_json;
constexpr const char* kImportManifestFormat = "trajfuse.import_manifest/1";

struct CommonOptions {
  std::string out;
  std::string manifest;
  std::string tracks_out;
  std::string config;
};

struct NuScenesOptions {
  CommonOptions common;
  std::string dataroot;
  std::string version = "v1.0-trainval";
  std::string split;
  std::string split_file;
};

struct CsvOptions {
  CommonOptions common;
  std::string tracks;
  std::string columns;
  double rate = 0.0;
  std::string scene;
  std::string source = kCsvSource;
  std::string types;
  bool has_types = false;
};

ImportConfig load_config(const CommonOptions& c) {
  return c.config.empty() ? ImportConfig{} : load_import_config(c.config);
}

std::string manifest_path(const CommonOptions& c) { return c.manifest.empty() ? c.out + ".manifest.json" : c.manifest; }

// Every output of an import (and its inputs) checked before reading a byte:
// a manifest folder that is missing used to fail after the samples were
// committed, leaving samples without their manifest.
void check_paths(const CommonOptions& c, PathGuard guard) {
  guard.input("--config", c.config)
      .output_file("--out", c.out)
      .output_file("--manifest", manifest_path(c))
      .output_file("--tracks-out", c.tracks_out)
      .check();
}

// Windows -> samples file. The ego is a neighbour and gives ego_future, but
// is never a prediction target (Trajectron++'s robot node is not predicted).
WindowStats write_samples_file(const TrackSet& tracks, const ImportConfig& config, const std::string& ego,
                               const std::string& path) {
  WindowContext ctx;
  ctx.ego_agent = ego;
  WindowStats stats;
  AtomicFileWriter out(path);
  std::string line;
  build_windows(tracks, config.windows, ctx, [&](const Sample& s) {
    if (!ego.empty() && s.agent == ego) return;
    ++stats.samples;
    ++stats.regimes[static_cast<int>(regime_from_name(s.regime))];
    write_sample_line(out.stream(), s, line);
  });
  out.commit();
  return stats;
}

Json provenance(const ImportConfig& config, const std::string& config_file) {
  const Json resolved = import_config_to_json(config);
  return {{"trajfuse_version", kVersion},
          {"git_commit", kGitCommit},
          {"build_type", kBuildType},
          {"config_hash", sha256_hex(dump_json(resolved))},
          {"config_file", config_file}};
}

void write_manifest(const CommonOptions& c, const ImportConfig& config, Json body, const WindowStats& stats,
                    std::size_t track_points) {
  Json m;
  m["format"] = kImportManifestFormat;
  for (auto& [key, value] : body.items()) m[key] = value;
  m["provenance"] = provenance(config, c.config);
  m["samples"] = kSamplesFormat;
  Json files;
  files["samples"] = {{"path", std::filesystem::path(c.out).filename().string()},
                      {"format", kSamplesFormat},
                      {"count", stats.samples}};
  if (!c.tracks_out.empty()) {
    files["tracks"] = {{"path", c.tracks_out}, {"format", kTracksCsvFormat}, {"rows", track_points}};
  }
  m["files"] = files;
  m["counts"]["samples"] = stats.samples;
  m["counts"]["regimes"] = stats.regimes_to_json();
  m["resolved"] = import_config_to_json(config);
  write_text_file_atomic(manifest_path(c), m.dump(2) + "\n");
}

int run_nuscenes(const NuScenesOptions& opt) {
  check_paths(opt.common, PathGuard().input("--split-file", opt.split_file));
  const auto t0 = std::chrono::steady_clock::now();
  const ImportConfig config = load_config(opt.common);
  const NuScenesImportConfig& nc = config.nuscenes;
  const SplitSelection split = resolve_split(opt.split, opt.split_file, nc.held_out_fraction, nc.held_out_seed);
  const NuScenesData data = read_nuscenes(opt.dataroot, opt.version, nc);

  std::vector<bool> selected(data.scenes.size(), split.every_scene);
  const std::set<std::string> wanted(split.scenes.begin(), split.scenes.end());
  std::set<std::string> present;
  for (std::size_t s = 0; s < data.scenes.size(); ++s) {
    if (wanted.count(data.scenes[s].name) > 0) {
      selected[s] = true;
      present.insert(data.scenes[s].name);
    }
  }
  if (!opt.split_file.empty() && present.empty() && !split.scenes.empty()) {
    // Zero samples from a list that matches nothing is a wrong list or a
    // wrong --version, not a result.
    throw InputError(opt.split_file + ":1: none of its " +
                     std::to_string(split.scenes.size()) + " scenes (first " + shown_id(split.scenes.front()) +
                     ") is in " + opt.dataroot + "/" + opt.version);
  }
  const NuScenesTracks tracks = build_nuscenes_tracks(data, selected, nc);
  if (!opt.common.tracks_out.empty()) write_tracks_csv(opt.common.tracks_out, tracks.tracks);
  const WindowStats stats = write_samples_file(tracks.tracks, config, nc.ego_agent, opt.common.out);

  const NuScenesTrackStats& st = tracks.stats;
  Json body;
  body["source"] = kNuScenesSource;
  body["dataset"] = {{"dataroot", opt.dataroot}, {"version", opt.version}, {"scenes_in_tables", data.scenes.size()}};
  Json tables;
  for (std::size_t i = 0; i < nuscenes_tables().size(); ++i) tables[nuscenes_tables()[i]] = data.record_counts[i];
  body["dataset"]["records"] = tables;
  body["split"] = {{"name", split.name},
                   {"list", split.base},
                   {"part", split.part},
                   {"use", split.use},
                   {"list_source", split.list_source},
                   {"list_sha256", split.list_sha256},
                   {"scenes_listed", split.every_scene ? data.scenes.size() : split.scenes.size()},
                   {"scenes_present", st.scenes}};
  body["seeds"] = {{"held_out", nc.held_out_seed}};
  body["counts"] = {{"scenes", st.scenes},
                    {"keyframes", st.keyframes},
                    {"annotations", st.annotations},
                    {"vehicle_annotations", st.vehicle_annotations},
                    {"dropped", {{"not_vehicle", st.not_vehicle},
                                 {"bicycle_or_motorcycle", st.two_wheeler},
                                 {"excluded_attribute", st.excluded_attribute}}},
                    {"vehicle_instances", st.vehicle_instances},
                    {"tracks", st.tracks},
                    {"tracks_cut_at_gaps", st.cut_at_gaps}};
  write_manifest(opt.common, config, body, stats, count_points(tracks.tracks));

  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr,
               "trajfuse import nuscenes: %s split %s (%s): %zu of %zu listed scenes present, %zu key frames, "
               "%zu vehicle tracks -> %zu samples -> %s (%.1f s)\n",
               opt.version.c_str(), split.name.c_str(), split.use.c_str(), st.scenes,
               split.every_scene ? data.scenes.size() : split.scenes.size(), st.keyframes, st.tracks, stats.samples,
               opt.common.out.c_str(), secs);
  return 0;
}

int run_csv(const CsvOptions& opt) {
  check_paths(opt.common, PathGuard().input("--tracks", opt.tracks));
  ImportConfig config = load_config(opt.common);
  if (!opt.columns.empty()) {
    apply_column_mapping(config.csv.columns, opt.columns, "--columns");
  }
  if (opt.has_types) {
    config.csv.types.clear();
    std::size_t b = 0;
    while (b <= opt.types.size()) {
      std::size_t e = opt.types.find(',', b);
      if (e == std::string::npos) e = opt.types.size();
      if (e > b) config.csv.types.push_back(opt.types.substr(b, e - b));
      b = e + 1;
    }
  }
  config.validate("--columns/--types");
  CsvImportRequest req;
  req.path = opt.tracks;
  req.rate_hz = opt.rate;
  req.scene = opt.scene;
  req.source = opt.source;
  const CsvImportResult result = import_csv_tracks(req, config.csv, config.windows.dt);
  if (!opt.common.tracks_out.empty()) write_tracks_csv(opt.common.tracks_out, result.tracks);
  const WindowStats stats = write_samples_file(result.tracks, config, "", opt.common.out);

  const CsvImportStats& st = result.stats;
  Json body;
  body["source"] = opt.source;
  body["input"] = {{"file", std::filesystem::path(opt.tracks).filename().string()},
                   {"sha256", sha256_file(opt.tracks)},
                   {"rate_hz", opt.rate},
                   {"scene", opt.scene}};
  body["seeds"] = Json::object();
  body["counts"] = {{"rows", st.rows},     {"rows_kept", st.rows_kept}, {"scenes", st.scenes},
                    {"agents", st.agents}, {"gaps", st.gaps},           {"tracks", st.tracks},
                    {"points", st.points}};
  write_manifest(opt.common, config, body, stats, st.points);
  std::fprintf(stderr, "trajfuse import csv: %zu rows, %zu agents, %zu gaps -> %zu tracks at %g s -> %zu samples -> %s\n",
               st.rows, st.agents, st.gaps, st.tracks, config.windows.dt, stats.samples, opt.common.out.c_str());
  return 0;
}

void add_common(CLI::App* sub, CommonOptions& c) {
  sub->add_option("--out", c.out, "samples JSONL (trajfuse.samples/1)")->required();
  sub->add_option("--manifest", c.manifest, "manifest JSON (default: <out>.manifest.json)");
  sub->add_option("--tracks-out", c.tracks_out, "also write the 2 Hz tracks CSV here");
  sub->add_option("--config", c.config, "import config YAML (default: built-in, = configs/import.yaml)");
}

}  // namespace

void add_import_command(CLI::App& app, CommandSet& commands) {
  CLI::App* sub = app.add_subcommand("import", "recorded data (nuScenes tables, CSV tracks) -> samples");
  sub->require_subcommand(1);

  auto nu = std::make_shared<NuScenesOptions>();
  CLI::App* n = sub->add_subcommand("nuscenes", "nuScenes devkit tables -> samples of VEHICLE agents");
  n->add_option("--dataroot", nu->dataroot, "folder holding the version folders (v1.0-trainval, v1.0-mini, ...)")
      ->required();
  n->add_option("--version", nu->version, "version folder under --dataroot")->capture_default_str();
  n->add_option("--split", nu->split,
                "all | train | train_fit | train_held_out | val | mini_train | mini_train_fit | "
                "mini_train_held_out | mini_val")
      ->required();
  n->add_option("--split-file", nu->split_file, "scene names replacing the built-in list of the split, one a line");
  add_common(n, nu->common);
  commands.add(n, [nu] { return run_nuscenes(*nu); });

  auto csv = std::make_shared<CsvOptions>();
  CLI::App* c = sub->add_subcommand("csv", "recorded tracks CSV at any rate -> 2 Hz samples");
  c->add_option("--tracks", csv->tracks, "input CSV with a header line")->required();
  c->add_option("--columns", csv->columns,
                "quantity=column,... over the config's mapping (quantities: scene agent time x y heading speed "
                "vx vy length width type)");
  c->add_option("--rate", csv->rate, "the recording's rate in Hz (gap detection)")->required();
  c->add_option("--scene", csv->scene, "scene name when the file has no scene column (default: file name)");
  c->add_option("--source", csv->source, "the samples' source field")->capture_default_str();
  c->add_option_function<std::string>(
      "--types", [csv](const std::string& v) {
        csv->types = v;
        csv->has_types = true;
      },
      "agent types kept, comma-separated (e.g. car); overrides csv.types");
  add_common(c, csv->common);
  commands.add(c, [csv] { return run_csv(*csv); });
}

}  // namespace trajfuse::cli
