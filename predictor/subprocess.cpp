#include "predictor/subprocess.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>

#include "predictor/errors.hpp"

namespace trajfuse {

LineProcess::LineProcess(const std::string& command) : command_(command) {
  // A child that dies would otherwise kill us with SIGPIPE on the next write;
  // write() then fails with EPIPE, which write_line reports.
  ::signal(SIGPIPE, SIG_IGN);
  int in_pipe[2], out_pipe[2];
  if (::pipe2(in_pipe, O_CLOEXEC) != 0 || ::pipe2(out_pipe, O_CLOEXEC) != 0) {
    throw RuntimeFailure("cannot create pipes for '" + command + "': " + std::strerror(errno));
  }
  pid_ = ::fork();
  if (pid_ < 0) throw RuntimeFailure("cannot fork for '" + command + "': " + std::strerror(errno));
  if (pid_ == 0) {
    ::setpgid(0, 0);  // its own group, so kill() also reaches what sh started
    ::dup2(in_pipe[0], STDIN_FILENO);
    ::dup2(out_pipe[1], STDOUT_FILENO);
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(in_pipe[0]);
  ::close(out_pipe[1]);
  to_child_ = in_pipe[1];
  from_child_ = out_pipe[0];
}

LineProcess::~LineProcess() {
  if (to_child_ >= 0) ::close(to_child_);
  to_child_ = -1;
  // Give a well-behaved child a moment to exit on end of input, then kill it.
  for (int i = 0; i < 50 && status() == "running"; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill();
  if (from_child_ >= 0) ::close(from_child_);
}

bool LineProcess::write_line(const std::string& line) {
  if (to_child_ < 0) return false;
  std::string data = line + "\n";
  const char* p = data.data();
  std::size_t left = data.size();
  while (left > 0) {
    const ssize_t n = ::write(to_child_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return true;
}

std::optional<std::string> LineProcess::read_line(double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (true) {
    const auto nl = buffer_.find('\n');
    if (nl != std::string::npos) {
      std::string line = buffer_.substr(0, nl);
      buffer_.erase(0, nl + 1);
      return line;
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return std::nullopt;
    pollfd pfd{from_child_, POLLIN, 0};
    const int r = ::poll(&pfd, 1, static_cast<int>(left.count()));
    if (r < 0 && errno == EINTR) continue;
    if (r == 0) return std::nullopt;
    char chunk[65536];
    const ssize_t n = ::read(from_child_, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      for (int i = 0; i < 50 && status() == "running"; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
      throw RuntimeFailure("closed its output (" + status() + ")");
    }
    buffer_.append(chunk, static_cast<std::size_t>(n));
  }
}

std::string LineProcess::status() {
  if (!reaped_ && pid_ > 0) {
    const pid_t r = ::waitpid(pid_, &wait_status_, WNOHANG);
    if (r == pid_) reaped_ = true;
  }
  if (!reaped_) return "running";
  if (WIFEXITED(wait_status_)) return "exit status " + std::to_string(WEXITSTATUS(wait_status_));
  if (WIFSIGNALED(wait_status_)) return "killed by signal " + std::to_string(WTERMSIG(wait_status_));
  return "ended";
}

void LineProcess::kill() {
  if (pid_ > 0 && status() == "running") {
    ::kill(-pid_, SIGKILL);
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, &wait_status_, 0);
    reaped_ = true;
  }
}

}  // namespace trajfuse
