#pragma once
// The one wrapper around libsumo (style.md, "Thin wrappers at the edges").
// libsumo is a process-global API: one simulation per process. A SumoSession
// starts it in its constructor and always closes it in its destructor; a
// second session while one is open is refused. Every libsumo error becomes a
// RuntimeFailure naming the scenario, the vehicle and the simulation time.
#include <cstdint>
#include <exception>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/process.hpp"
#include "predictor/errors.hpp"

namespace trajfuse::sim {

class SumoSession {
 public:
  // `args` are sumo's options (without the program name). `log_path` is the
  // file sumo writes its messages to (--error-log), read to explain failures.
  // A scenario SUMO cannot load is an InputError.
  SumoSession(std::string scenario, std::uint64_t seed, const std::vector<std::string>& args,
              std::string log_path);
  ~SumoSession();
  SumoSession(const SumoSession&) = delete;
  SumoSession& operator=(const SumoSession&) = delete;

  // Advances one step.
  void step();
  // Simulation time in integer milliseconds (updated by step()).
  std::int64_t time_ms() const { return time_ms_; }
  double step_length() const { return step_length_; }
  // libsumo saveState / loadState (the closed loop's look-ahead oracle);
  // loading puts time_ms() back to the saved time.
  void save_state(const std::string& path) const;
  void load_state(const std::string& path);
  // Decimals a saved state is to be written with (sumo's
  // --save-state.precision): SUMO's default of 2 rounds every position and
  // speed at each load, and writes a flow's small insertion probability
  // (the grid's 0.000126) as 0.00, which SUMO 1.15 then refuses to load
  // ("Invalid repetition probability in the definition of flowState").
  static constexpr int kStatePrecision = 17;
  // Traffic lights break a loadState: SUMO 1.15's postpones
  // a switch the simulation had stepped past since the save (measured on
  // the grid: a switch due at 25.0 s read 47.5 s after saving at 23.0 s,
  // stepping 3 s and loading), so a look-ahead every tick keeps every light
  // from ever switching. Throws InputError "scenario 'S': <what> cannot run
  // with traffic lights (N here: ...); <instead>" when there are any.
  void refuse_reloads_with_signals(const std::string& what, const std::string& instead) const;
  // Closes libsumo; idempotent. The destructor calls it too.
  void close();
  bool is_open() const { return open_; }

  // Runs one libsumo call `f`; any exception it throws becomes a
  // RuntimeFailure "scenario 'S' (seed N), vehicle 'V', t=12.300 s: <what>: <message>".
  template <class F>
  decltype(auto) call(const std::string& vehicle, const char* what, F&& f) const {
    try {
      return std::forward<F>(f)();
    } catch (const std::exception& e) {
      throw RuntimeFailure(context(vehicle) + ": " + what + ": " + e.what());
    }
  }

  // "scenario 'S' (seed N), vehicle 'V', t=12.300 s"; with an empty vehicle,
  // the vehicle SUMO's own message names, if any.
  std::string context(const std::string& vehicle, const std::string& message = "") const;
  const std::string& scenario() const { return scenario_; }

  // "SUMO 1.15.0" and the TraCI API level, without starting a simulation.
  static std::pair<int, std::string> version();

 private:
  std::string scenario_;
  std::uint64_t seed_;
  std::string log_path_;
  std::int64_t time_ms_ = 0;
  double step_length_ = 0.0;
  bool open_ = false;
  // While the simulation is open, children are exec'd: a fork would copy it.
  std::optional<InProcessForkBlock> fork_block_;
};

}  // namespace trajfuse::sim
