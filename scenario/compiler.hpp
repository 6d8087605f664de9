#pragma once
// Scenario -> SUMO inputs. A built-in family is compiled into a cache folder
// keyed by a hash of everything that shapes its files (network and routes),
// so reruns and other seeds reuse it. Each compile builds in a private
// temporary folder and renames it into place, so concurrent processes never
// see half-written files. An existing SUMO scenario is used where it is.
#include <string>
#include <vector>

#include "scenario/scenario.hpp"

namespace trajfuse::sim {

struct SumoInputs {
  std::string config;                   // .sumocfg (external scenarios only)
  std::string net;
  std::vector<std::string> routes;
  std::vector<std::string> additional;
  std::vector<std::string> main_route;  // built-in: the route an inserted ego follows
  std::string car_type;                 // built-in: vehicle type for an inserted ego
  std::string cache_key;                // built-in: "<family>-<hash>"
  bool reused = false;                  // built-in: found in the cache
};

// Bumped whenever the generated files change for the same parameters.
inline constexpr int kGeneratorVersion = 1;

// $TRAJFUSE_CACHE_DIR, else $XDG_CACHE_HOME/trajfuse, else ~/.cache/trajfuse,
// else a folder under the system temp dir.
std::string default_cache_dir();

// The hash input of a built-in scenario's compiled files (also in the manifest).
std::string compile_key(const Scenario& s);

SumoInputs compile_scenario(const Scenario& s, const std::string& cache_dir);

}  // namespace trajfuse::sim
