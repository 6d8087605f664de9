#pragma once
// Runs a tool (netconvert, netgenerate) as a child process, without a shell,
// its output captured in a log file.
#include <string>
#include <vector>

namespace trajfuse::sim {

// Returns the exit code. Throws RuntimeFailure when the program cannot be started.
int run_process(const std::vector<std::string>& argv, const std::string& log_path);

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
// sweep runner). It is killed when the parent dies (PR_SET_PDEATHSIG), so a
// killed sweep leaves no job running; kill_group() also reaches its children.
class ChildProcess {
 public:
  // Runs argv[0] (a path) without a shell. Throws RuntimeFailure when it cannot fork.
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
