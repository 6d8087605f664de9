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

}  // namespace trajfuse::sim
