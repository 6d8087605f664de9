#pragma once
// The one way trajfuse runs a child process (sweep jobs, closed-loop study
// runs, `trajfuse run` / `regress` steps, oracle iterations, netconvert):
// a ChildProcess (own process group, log file, killed with its parent) with a
// deadline, the whole group killed on timeout or when this process gets
// SIGINT/SIGTERM, bounded retries, and a failure told in one line naming the
// child, its log and the exact command that reruns it (docs/validation.md,
// "Child processes").
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "common/process.hpp"
#include "predictor/errors.hpp"

namespace trajfuse::sim {

// Where the caller has no config of its own (netconvert, a closed-loop study
// without --run-timeout): as long as the longest child we know of (a city
// closed-loop run, minutes) with a wide margin, short enough that a hung
// SUMO child ends a CI job well inside its 90 minutes.
inline constexpr double kDefaultChildTimeout = 1800.0;  // s per attempt
// Between SIGTERM and SIGKILL of a group: time for a child to finish writing a log line.
inline constexpr double kDefaultKillGrace = 3.0;  // s

struct ChildLimits {
  ChildLimits(double timeout_s = kDefaultChildTimeout, double kill_grace_s = kDefaultKillGrace)
      : timeout(timeout_s), kill_grace(kill_grace_s) {}
  double timeout;     // s per attempt
  double kill_grace;  // s
};

// While one lives, SIGINT and SIGTERM set a flag (interrupted()) instead of
// ending this process, so that whoever waits for a child kills the child's
// whole group before giving up. Nests (threads included); the outermost one
// installs the handlers, and restores the previous ones and clears the flag
// when it goes.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
};
bool interrupted();
// The signal that set the flag: "SIGINT", "SIGTERM" ("" when none).
const char* interrupt_signal_name();
// In a child forked from this process (common/process.hpp): no guard is
// active there and no interrupt has been seen, whatever the parent's state.
void forget_interrupt_guards();

// A command that does its work in this process (`trajfuse simulate`, `live`)
// holds an InterruptGuard around it and checks between two steps (a SUMO
// step, a sample): `if (interrupted()) throw_interrupted(where)`. The
// interrupt then unwinds the run as any failure does, so SUMO is closed and
// the staging folder removed by their destructors (predictor/staged_folder.hpp)
// where the signal's default action would have left both. Exit 3; main()
// adds the command that reruns it.
class Interrupted : public RuntimeFailure {
 public:
  using RuntimeFailure::RuntimeFailure;
};
// Throws Interrupted("interrupted by SIGTERM " + where).
[[noreturn]] void throw_interrupted(const std::string& where);

// Runs `work` (which stages its output beside out_dir and renames it last)
// under an InterruptGuard held before the staging folder exists; an
// interrupt's message gains what was not written.
template <class Work>
auto run_interruptible(const std::string& out_dir, Work&& work) {
  const InterruptGuard signals;
  try {
    return work();
  } catch (const Interrupted& e) {
    throw Interrupted(std::string(e.what()) + "; nothing written to " + out_dir +
                      " (an earlier complete run there is kept)");
  }
}

// A ChildProcess with a deadline: `timeout` s after the start its group gets
// SIGTERM, `kill_grace` s later SIGKILL. Never blocks; the caller polls (the
// sweep runner polls many at once, run_child one).
class TimedChild {
 public:
  // Throws RuntimeFailure when the program cannot be found or started.
  TimedChild(const std::vector<std::string>& argv, const std::string& log, const ChildLimits& limits);
  // Enforces the deadline; true once the child has ended (and its group been killed).
  bool poll();
  // SIGTERM to the group now; poll() sends SIGKILL `kill_grace` s later.
  void terminate();
  bool timed_out() const { return timed_out_; }
  int exit_code() const { return child_->exit_code(); }
  double seconds() const;  // since the start
  int pid() const { return child_->pid(); }

 private:
  std::unique_ptr<ChildProcess> child_;
  ChildLimits limits_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point term_sent_;
  bool term_ = false;
  bool timed_out_ = false;
};

// One blocking child run.
struct ChildRun {
  std::string name;  // how messages name it: "run highway/cv/seed-1", "step 'fuse'"
  std::vector<std::string> argv;  // argv[0]: a path, or a name looked up in PATH
  std::string log;                // stdout and stderr; emptied first unless append_log
  ChildLimits limits = ChildLimits();
  int retries = 0;  // further attempts after a timeout, crash or runtime failure (never after exit 0 or 2)
  bool append_log = false;
};

struct ChildOutcome {
  int exit_code = 0;       // of the last attempt (128 + signal when killed)
  bool timed_out = false;  // the last attempt hit the deadline
  int attempts = 0;
  double seconds = 0.0;    // all attempts
  bool ok() const { return exit_code == 0 && !timed_out; }
};

// Runs the child to its end, retrying as asked. On SIGINT/SIGTERM it kills
// the child's group and throws RuntimeFailure (exit 3) with the
// child_failure() line; also RuntimeFailure when the program cannot start.
ChildOutcome run_child(const ChildRun& run);

// "<name> failed (exit 3: <the log's error line>); log <log>; rerun: <command>",
// "<name> timed out after 600 s (its process group was killed); log ...; rerun: ...",
// "<name> was killed by signal 9 ...": one line.
std::string child_failure(const ChildRun& run, const ChildOutcome& outcome);

}  // namespace trajfuse::sim
