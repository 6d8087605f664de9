#pragma once
// Helpers for the integration tests that run `trajfuse simulate` as a real
// subprocess (libsumo holds one simulation per process).
#include <nlohmann/json.hpp>
#include <string>

#include "predictor/json_io.hpp"
#include "tests/support/test_support.hpp"

namespace trajfuse::sim::test {

using namespace trajfuse::test;

// Compiled scenarios shared by all tests of this build (the cache is safe
// against concurrent processes, which ctest -j exercises).
inline std::string test_cache_dir() { return std::string(TRAJFUSE_BINARY_DIR) + "/sim-test-cache"; }

inline std::string scenario_file(const std::string& name) { return source_dir() + "/scenarios/" + name + ".yaml"; }

// `trajfuse simulate <args> --cache-dir <shared> --quiet`.
inline CommandResult simulate(const std::string& args) {
  return run_cli("simulate " + args + " --cache-dir " + test_cache_dir() + " --quiet");
}

inline nlohmann::json manifest(const TempDir& dir) { return read_json_file(dir.file("manifest.json")); }

inline double regime_share(const nlohmann::json& m, const std::string& regime) {
  return m["counts"]["regimes"]["shares"][regime].get<double>();
}

// Writes plain node/edge files and builds <dir>/<stem>.net.xml with netconvert,
// keeping the given coordinates.
inline std::string make_network(const TempDir& dir, const std::string& stem, const std::string& nodes,
                                const std::string& edges) {
  write_file(dir.file(stem + ".nod.xml"), "<nodes>\n" + nodes + "</nodes>\n");
  write_file(dir.file(stem + ".edg.xml"), "<edges>\n" + edges + "</edges>\n");
  const std::string net = dir.file(stem + ".net.xml");
  const auto r = run_command("SUMO_HOME=/usr/share/sumo netconvert --node-files " + dir.file(stem + ".nod.xml") +
                             " --edge-files " + dir.file(stem + ".edg.xml") + " --output-file " + net +
                             " --offset.disable-normalization true --no-turnarounds true --no-warnings true");
  if (r.exit_code != 0) throw std::runtime_error("netconvert failed: " + r.err + r.out);
  return net;
}

}  // namespace trajfuse::sim::test
