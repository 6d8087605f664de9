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

// A SUMO error in the middle of a run: two roads that do not meet, a flow
// on one of them every `flow_period` s from 0 to 100 s, and a trip
// 'lost' from one to the other departing at 20 s, which has no route.
struct UnroutableTrip {
  std::string net, routes;
};
inline UnroutableTrip write_unroutable_trip(const TempDir& dir, int flow_period) {
  UnroutableTrip t;
  t.net = make_network(dir, "broken",
                       "<node id=\"a\" x=\"0\" y=\"0\"/><node id=\"b\" x=\"500\" y=\"0\"/>"
                       "<node id=\"c\" x=\"0\" y=\"100\"/><node id=\"d\" x=\"500\" y=\"100\"/>\n",
                       "<edge id=\"south\" from=\"a\" to=\"b\" speed=\"15\"/>"
                       "<edge id=\"north\" from=\"c\" to=\"d\" speed=\"15\"/>\n");
  t.routes = dir.file("broken.rou.xml");
  write_file(t.routes, "<routes>\n  <flow id=\"ok\" from=\"south\" to=\"south\" begin=\"0\" end=\"100\" period=\"" +
                           std::to_string(flow_period) +
                           "\"/>\n"
                           "  <trip id=\"lost\" depart=\"20\" from=\"south\" to=\"north\"/>\n"
                           "</routes>\n");
  return t;
}

}  // namespace trajfuse::sim::test
