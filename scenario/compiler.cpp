#include "scenario/compiler.hpp"

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>

#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "scenario/family_layout.hpp"
#include "common/hash.hpp"
#include "common/child_runner.hpp"
#include "scenario/routes_writer.hpp"

namespace trajfuse::sim {

namespace fs = std::filesystem;

namespace {

constexpr const char* kNetFile = "network.net.xml";
constexpr const char* kRoutesFile = "routes.rou.xml";
constexpr const char* kDoneFile = "inputs.json";  // written last: its presence marks a complete folder

nlohmann::ordered_json key_json(const Scenario& s) {
  const nlohmann::ordered_json full = scenario_to_json(s);
  nlohmann::ordered_json j;
  j["generator"] = kGeneratorVersion;
  j["family"] = full["family"];
  j["road"] = full["road"];
  j["traffic"] = full["traffic"];
  // Driver parameters and assertive lane changers are vehicle types in the routes file.
  j["drivers"] = full["stressors"]["drivers"];
  j["assertive_lane_changes"] = full["stressors"]["assertive_lane_changes"];
  return j;
}

void build_into(const Scenario& s, const FamilyLayout& layout, const fs::path& dir) {
  const std::string d = dir.string();
  write_plain_network(layout.network, d);
  write_text_file_atomic(d + "/" + kRoutesFile, routes_xml(s, layout));
  // netconvert has no config of ours: the runner's default timeout bounds it.
  const ChildRun netconvert{.name = "scenario '" + s.name + "': netconvert",
                            .argv = netconvert_command(layout.network, d, d + "/" + kNetFile),
                            .log = d + "/netconvert.log"};
  const ChildOutcome outcome = run_child(netconvert);
  if (!outcome.ok()) throw RuntimeFailure(child_failure(netconvert, outcome));
  if (!fs::is_regular_file(d + "/" + kNetFile)) {
    throw RuntimeFailure(netconvert.name + " exited 0 without writing " + kNetFile + "; log " + netconvert.log);
  }
  write_text_file_atomic(d + "/" + kDoneFile, key_json(s).dump(2) + "\n");
}

}  // namespace

std::string default_cache_dir() {
  if (const char* env = std::getenv("TRAJFUSE_CACHE_DIR"); env && *env) return env;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return std::string(xdg) + "/trajfuse";
  if (const char* home = std::getenv("HOME"); home && *home) return std::string(home) + "/.cache/trajfuse";
  return (fs::temp_directory_path() / "trajfuse-cache").string();
}

std::string compile_key(const Scenario& s) { return dump_json(key_json(s)); }

SumoInputs compile_scenario(const Scenario& s, const std::string& cache_dir) {
  SumoInputs in;
  if (const auto* ext = std::get_if<ExternalScenario>(&s.road)) {
    in.config = resolve_path(s.base_dir, ext->config);
    in.net = resolve_path(s.base_dir, ext->net);
    for (const auto& r : ext->routes) in.routes.push_back(resolve_path(s.base_dir, r));
    for (const auto& a : ext->additional) in.additional.push_back(resolve_path(s.base_dir, a));
    for (const auto* f : {&in.config, &in.net}) {
      if (!f->empty() && !fs::is_regular_file(*f)) throw InputError("scenario '" + s.name + "': file not found: " + *f);
    }
    for (const auto& list : {in.routes, in.additional}) {
      for (const auto& f : list) {
        if (!fs::is_regular_file(f)) throw InputError("scenario '" + s.name + "': file not found: " + f);
      }
    }
    return in;
  }

  const FamilyLayout layout = layout_family(s);
  in.main_route = layout.main_route;
  in.car_type = kCarType;
  in.cache_key = family_name(s.family) + "-" + sha256_hex(compile_key(s)).substr(0, 16);
  const fs::path final_dir = fs::path(cache_dir) / in.cache_key;
  in.net = (final_dir / kNetFile).string();
  in.routes = {(final_dir / kRoutesFile).string()};
  if (fs::is_regular_file(final_dir / kDoneFile)) {
    in.reused = true;
    return in;
  }

  std::error_code ec;
  fs::create_directories(cache_dir, ec);
  if (!fs::is_directory(cache_dir)) {
    throw RuntimeFailure("cannot create the scenario cache folder " + cache_dir + ": " + ec.message());
  }
  static std::atomic<int> counter{0};
  const fs::path tmp = fs::path(cache_dir) / (in.cache_key + ".tmp-" + std::to_string(::getpid()) + "-" +
                                              std::to_string(counter++));
  fs::remove_all(tmp, ec);
  fs::create_directory(tmp);
  try {
    build_into(s, layout, tmp);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  fs::rename(tmp, final_dir, ec);
  if (ec) {
    // Another process finished the same folder first: use theirs.
    fs::remove_all(tmp, ec);
    if (!fs::is_regular_file(final_dir / kDoneFile)) {
      throw RuntimeFailure("cannot move the compiled scenario into " + final_dir.string());
    }
    in.reused = true;
  }
  return in;
}

}  // namespace trajfuse::sim
