#pragma once
// A child process spoken to over JSON lines on its stdin/stdout, with
// timeouts: the transport of the `external` predictor. Its stderr is the
// parent's, so the child's own messages reach the user.
#include <sys/types.h>

#include <optional>
#include <string>

namespace trajfuse {

class LineProcess {
 public:
  // Runs `command` through /bin/sh -c. Throws RuntimeFailure if it cannot start.
  explicit LineProcess(const std::string& command);
  ~LineProcess();  // closes stdin, waits briefly, then kills
  LineProcess(const LineProcess&) = delete;
  LineProcess& operator=(const LineProcess&) = delete;

  // Writes one line (a newline is appended). False if the child has gone.
  bool write_line(const std::string& line);
  // Reads one line within `timeout_s`. Empty optional on timeout; throws
  // RuntimeFailure when the child closed its stdout (exited or crashed).
  std::optional<std::string> read_line(double timeout_s);
  // Exit status description once the child has ended ("exit status 3",
  // "killed by signal 11"), or "running".
  std::string status();
  void kill();
  const std::string& command() const { return command_; }

 private:
  std::string command_;
  pid_t pid_ = -1;
  int to_child_ = -1;
  int from_child_ = -1;
  std::string buffer_;
  int wait_status_ = 0;
  bool reaped_ = false;
};

}  // namespace trajfuse
