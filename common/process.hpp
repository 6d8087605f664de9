#pragma once
// Child processes without a shell, their output in a log file; the runner
// with timeouts and retries built on them is common/child_runner.hpp.
#include <string>
#include <vector>

namespace trajfuse::sim {

// The last line of `path` that starts with "Error", with the indented lines
// that continue it joined by "; " (or the last non-empty line).
std::string last_error_line(const std::string& path);

// Sends everything written to stdout and stderr to the end of `path` until
// destroyed (SUMO prints some loading errors straight to the console). Does
// nothing for an empty path.
class ScopedOutputCapture {
 public:
  explicit ScopedOutputCapture(const std::string& path);
  ~ScopedOutputCapture();
  ScopedOutputCapture(const ScopedOutputCapture&) = delete;
  ScopedOutputCapture& operator=(const ScopedOutputCapture&) = delete;

 private:
  int saved_out_ = -1;
  int saved_err_ = -1;
};

// Children that run this very program (sweep jobs, closed-loop study runs,
// `trajfuse run` steps, oracle iterations) need not exec it again: the child
// can be a fork of this process that calls `entry` with its argv, the shared
// libraries already loaded. libsumo pulls in 223 of them, and loading them is
// 0.15 s of a 0.22 s closed-loop run (docs/validation.md, "Child processes").
// main() registers the entry; ChildProcess then forks-and-calls when argv[0]
// is `self_path`, this process has a single thread (a fork copies only the
// calling thread, so another one's locks would stay held in the child), no
// InProcessForkBlock lives, and TRAJFUSE_CHILD_EXEC is not "1". Otherwise,
// and for every other program, it execs as before. Outputs are the same
// either way (tests/common/test_child_runner.cpp, test_sweep_cli.cpp).
using InProcessEntry = int (*)(int argc, char** argv);
void set_in_process_entry(const std::string& self_path, InProcessEntry entry);

// True in a child that ChildProcess forked and called (run timings say how
// their process started: timing.json "process").
bool is_forked_child();

// While one lives, children are exec'd, never forked-and-called: held by
// state that must not be copied into a child, an open libsumo simulation
// (sim/session.cpp: libsumo keeps one simulation per process).
class InProcessForkBlock {
 public:
  InProcessForkBlock();
  ~InProcessForkBlock();
  InProcessForkBlock(const InProcessForkBlock&) = delete;
  InProcessForkBlock& operator=(const InProcessForkBlock&) = delete;
};

// A child in a process group of its own, stdout and stderr sent to a log file,
// stdin from /dev/null, for callers that run several at once and poll them (the
// runner of common/child_runner.hpp). It is killed when the parent dies (PR_SET_PDEATHSIG), so a
// killed sweep leaves no job running; kill_group() also reaches its children.
class ChildProcess {
 public:
  // Runs argv[0] (a path, or a bare name looked up in PATH) without a shell,
  // its output appended to `log_path`. Throws RuntimeFailure when the program
  // is missing (naming the Debian package of SUMO's tools), the log cannot be
  // opened or fork fails.
  ChildProcess(const std::vector<std::string>& argv, const std::string& log_path);
  ~ChildProcess();  // SIGKILLs the group and reaps the child if it still runs
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // True once the child has ended (then exit_code() is valid). Never blocks.
  bool poll();
  // Sends `signal` to the child's whole process group.
  void kill_group(int signal);
  // The exit status, or 128 + the signal that ended it.
  int exit_code() const { return exit_code_; }
  int pid() const { return pid_; }
  // True when the child is a fork of this process calling the registered entry (see above).
  bool in_process() const { return in_process_; }

 private:
  int pid_ = -1;
  int exit_code_ = -1;
  bool ended_ = false;
  bool in_process_ = false;
};

// The last `count` non-empty lines of a file, joined by newlines ("" when unreadable).
std::string tail_lines(const std::string& path, int count);

}  // namespace trajfuse::sim
