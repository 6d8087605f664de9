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

 private:
  int pid_ = -1;
  int exit_code_ = -1;
  bool ended_ = false;
};

// The last `count` non-empty lines of a file, joined by newlines ("" when unreadable).
std::string tail_lines(const std::string& path, int count);

}  // namespace trajfuse::sim
