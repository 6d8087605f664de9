#include "sim/session.hpp"

#include <libsumo/libsumo.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <regex>

#include "common/process.hpp"

namespace trajfuse::sim {

namespace {

// libsumo holds one simulation per process: this flag makes a second
// concurrent session a clear error instead of undefined behaviour.
std::atomic<bool> g_session_open{false};

std::int64_t current_ms() { return static_cast<std::int64_t>(std::llround(libsumo::Simulation::getTime() * 1000.0)); }

// The vehicle a SUMO message is about, e.g. "Vehicle 'v3' has no valid route."
std::string vehicle_in_message(const std::string& message) {
  static const std::regex re("[Vv]ehicle '([^']+)'");
  std::smatch m;
  return std::regex_search(message, m, re) ? m[1].str() : std::string();
}

}  // namespace

SumoSession::SumoSession(std::string scenario, std::uint64_t seed, const std::vector<std::string>& args,
                         std::string log_path)
    : scenario_(std::move(scenario)), seed_(seed), log_path_(std::move(log_path)) {
  bool expected = false;
  if (!g_session_open.compare_exchange_strong(expected, true)) {
    throw RuntimeFailure("scenario '" + scenario_ +
                         "': libsumo runs one simulation per process and another one is open");
  }
  std::vector<std::string> cmd = {"sumo"};
  cmd.insert(cmd.end(), args.begin(), args.end());
  try {
    const ScopedOutputCapture capture(log_path_);
    libsumo::Simulation::start(cmd);
  } catch (const std::exception& e) {
    g_session_open = false;
    std::string why = e.what();
    const std::string logged = log_path_.empty() ? "" : last_error_line(log_path_);
    if (!logged.empty()) why = logged;
    try {
      libsumo::Simulation::close();
    } catch (...) {
    }
    throw InputError("scenario '" + scenario_ + "': SUMO could not load it: " + why);
  }
  open_ = true;
  fork_block_.emplace();
  time_ms_ = current_ms();
  step_length_ = libsumo::Simulation::getDeltaT();
}

SumoSession::~SumoSession() {
  try {
    close();
  } catch (...) {
    // A destructor must not throw; the simulation is gone either way.
  }
}

void SumoSession::close() {
  if (!open_) return;
  open_ = false;
  g_session_open = false;
  fork_block_.reset();
  // Closing prints SUMO's end-of-run report and router statistics straight
  // to stdout ("DijkstraRouter answered ..."), which `--quiet` and callers
  // reading our stdout must not see. (They do not show up in the log
  // afterwards; SUMO writes its --error-log file through its own handle.)
  const ScopedOutputCapture capture(log_path_);
  libsumo::Simulation::close();
}

void SumoSession::step() {
  try {
    libsumo::Simulation::step();
  } catch (const std::exception& e) {
    // time_ms_ still holds the time the failed step started at.
    const std::string message = e.what();
    throw RuntimeFailure(context("", message) + ": SUMO step failed: " + message);
  }
  time_ms_ = current_ms();
}

void SumoSession::save_state(const std::string& path) const {
  call("", "saving the simulation state", [&] { libsumo::Simulation::saveState(path); });
}

void SumoSession::refuse_reloads_with_signals(const std::string& what, const std::string& instead) const {
  const int n = call("", "counting traffic lights", [] { return libsumo::TrafficLight::getIDCount(); });
  if (n == 0) return;
  throw InputError("scenario '" + scenario_ + "': " + what + " cannot run with traffic lights (" + std::to_string(n) +
                   " here: SUMO 1.15's loadState postpones their switches, docs/closed_loop.md); " + instead);
}

void SumoSession::load_state(const std::string& path) {
  call("", "loading the simulation state", [&] { libsumo::Simulation::loadState(path); });
  time_ms_ = current_ms();
}

std::string SumoSession::context(const std::string& vehicle, const std::string& message) const {
  const std::string v = vehicle.empty() ? vehicle_in_message(message) : vehicle;
  char t[64];
  std::snprintf(t, sizeof t, "t=%.3f s", static_cast<double>(time_ms_) / 1000.0);
  return "scenario '" + scenario_ + "' (seed " + std::to_string(seed_) + "), vehicle '" +
         (v.empty() ? std::string("(none)") : v) + "', " + t;
}

std::pair<int, std::string> SumoSession::version() {
  // libsumo answers this without a running simulation.
  return libsumo::Simulation::getVersion();
}

}  // namespace trajfuse::sim
