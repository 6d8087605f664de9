#pragma once
// Helpers for the sweep integration tests: real `trajfuse sweep` processes on
// short SUMO runs, sharing the build's compiled-scenario cache.
#include <algorithm>
#include <filesystem>
#include <map>
#include <string>

#include "tests/support/sim_test_support.hpp"

namespace trajfuse::sim::test {

// `trajfuse <args>` with the jobs' compiled scenarios in the shared test cache.
inline CommandResult sweep_cli(const std::string& args) {
  return run_command("TRAJFUSE_CACHE_DIR=" + test_cache_dir() + " " + cli_path() + " " + args);
}

// A sweep config in `dir`: highway and the given body (parameters, seeds, ...).
inline std::string write_sweep_config(const TempDir& dir, const std::string& name, const std::string& body) {
  const std::string path = dir.file(name + ".yaml");
  write_file(path, "name: " + name + "\nscenarios: {highway: " + scenario_file("highway") + "}\n" + body);
  return path;
}

// Every file under `root` (relative path -> bytes), except the wall-clock
// timing.json files and the folder lock.
inline std::map<std::string, std::string> tree_files(const std::filesystem::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    const std::string name = e.path().filename().string();
    if (name == "timing.json" || name == ".lock") continue;
    files[std::filesystem::relative(e.path(), root).string()] = read_file(e.path().string());
  }
  return files;
}

inline std::size_t count_manifests(const std::filesystem::path& root) {
  std::size_t n = 0;
  std::error_code ec;
  if (!std::filesystem::exists(root / "jobs")) return 0;
  for (auto it = std::filesystem::recursive_directory_iterator(root / "jobs", ec);
       it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    if (ec) break;
    if (it->path().filename() == "manifest.json") ++n;
  }
  return n;
}

inline std::size_t count_lines(const std::string& path) {
  const std::string text = read_file(path);
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

}  // namespace trajfuse::sim::test
