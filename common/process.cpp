#include "common/process.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <deque>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "common/child_runner.hpp"
#include "predictor/errors.hpp"

namespace trajfuse::sim {

namespace {

// argv[0] as execv needs it: a path as given, a bare name looked up in PATH,
// here in the parent, so that a missing program is a clear error of ours
// rather than exit 127 of a child.
std::string resolve_program(const std::string& name) {
  auto usable = [](const std::string& p) { return ::access(p.c_str(), X_OK) == 0; };
  int error = ENOENT;
  if (name.find('/') != std::string::npos) {
    if (usable(name)) return name;
    error = errno;
  } else {
    const char* env = std::getenv("PATH");
    const std::string path = env && *env ? env : "/usr/local/bin:/usr/bin:/bin";
    for (std::size_t at = 0; at <= path.size();) {
      const std::size_t colon = std::min(path.find(':', at), path.size());
      const std::string dir = colon == at ? "." : path.substr(at, colon - at);
      const std::string candidate = dir + "/" + name;
      if (usable(candidate)) return candidate;
      at = colon + 1;
    }
  }
  // SUMO's tools are the programs users most often lack; say where they come from.
  const std::string base = name.substr(name.find_last_of('/') + 1);
  const bool sumo_tool = base == "netconvert" || base == "netgenerate" || base == "sumo" || base == "duarouter";
  throw RuntimeFailure("cannot run '" + name + "': " + std::strerror(error) +
                       (sumo_tool ? " (it comes with the Debian package sumo)" : ""));
}

struct InProcessTarget {
  std::string self;
  InProcessEntry entry = nullptr;
};
InProcessTarget& in_process_target() {
  static InProcessTarget target;
  return target;
}
std::atomic<int> g_fork_blocks{0};
bool g_forked_child = false;

// The threads of this process (-1 when /proc cannot tell).
int thread_count() {
  DIR* dir = ::opendir("/proc/self/task");
  if (!dir) return -1;
  int n = 0;
  while (const dirent* e = ::readdir(dir)) n += e->d_name[0] != '.';
  ::closedir(dir);
  return n;
}

bool fork_and_call(const std::string& program) {
  const InProcessTarget& t = in_process_target();
  if (!t.entry || program != t.self || g_fork_blocks.load() > 0) return false;
  const char* force_exec = std::getenv("TRAJFUSE_CHILD_EXEC");
  if (force_exec && std::string(force_exec) == "1") return false;
  return thread_count() == 1;
}

// In the forked child, what exec would have done: caught signals back to
// their default action (the parent's InterruptGuard handlers included, and its
// nesting forgotten), close-on-exec descriptors (other children's logs, the
// parent's files) closed. The parent had one thread, so this child is a whole
// process: allocating here is safe.
void become_fresh_child() {
  for (int sig = 1; sig < NSIG; ++sig) {
    struct sigaction sa {};
    if (::sigaction(sig, nullptr, &sa) != 0) continue;
    const bool caught = (sa.sa_flags & SA_SIGINFO) != 0 || (sa.sa_handler != SIG_DFL && sa.sa_handler != SIG_IGN);
    if (caught) ::signal(sig, SIG_DFL);
  }
  forget_interrupt_guards();
  g_forked_child = true;
  std::vector<int> cloexec;
  if (DIR* dir = ::opendir("/proc/self/fd")) {
    while (const dirent* e = ::readdir(dir)) {
      const int fd = std::atoi(e->d_name);
      if (fd <= STDERR_FILENO || fd == ::dirfd(dir)) continue;
      const int flags = ::fcntl(fd, F_GETFD);
      if (flags >= 0 && (flags & FD_CLOEXEC)) cloexec.push_back(fd);
    }
    ::closedir(dir);
  }
  for (const int fd : cloexec) ::close(fd);
}

[[noreturn]] void call_entry(std::vector<char*>& args) {
  int code = static_cast<int>(ExitCode::kRuntime);
  try {
    code = in_process_target().entry(static_cast<int>(args.size()) - 1, args.data());
  } catch (...) {
    // main's own handlers catch every std::exception; anything else is ours.
    const char msg[] = "trajfuse: internal error: an exception escaped the command\n";
    [[maybe_unused]] const auto w = ::write(STDERR_FILENO, msg, sizeof msg - 1);
  }
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  // _exit, not exit: the parent's atexit handlers and static objects were
  // copied into this child and are not its to run (a parent's staging folder).
  ::_exit(code & 0xff);
}

}  // namespace

void set_in_process_entry(const std::string& self_path, InProcessEntry entry) {
  in_process_target() = InProcessTarget{self_path, entry};
}

bool is_forked_child() { return g_forked_child; }

InProcessForkBlock::InProcessForkBlock() { ++g_fork_blocks; }
InProcessForkBlock::~InProcessForkBlock() { --g_fork_blocks; }

std::string last_error_line(const std::string& path) {
  std::ifstream in(path);
  std::string line, last, error;
  bool in_error = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos) continue;
    last = line;
    if (line.rfind("Error", 0) == 0) {
      error = line;
      in_error = true;
    } else if (in_error && first > 0) {
      error += "; " + line.substr(first);
    } else {
      in_error = false;
    }
  }
  return error.empty() ? last : error;
}

ScopedOutputCapture::ScopedOutputCapture(const std::string& path) {
  if (path.empty()) return;
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd < 0) return;
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  saved_out_ = ::dup(STDOUT_FILENO);
  saved_err_ = ::dup(STDERR_FILENO);
  ::dup2(fd, STDOUT_FILENO);
  ::dup2(fd, STDERR_FILENO);
  ::close(fd);
}

ScopedOutputCapture::~ScopedOutputCapture() {
  if (saved_out_ < 0) return;
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  ::dup2(saved_out_, STDOUT_FILENO);
  ::dup2(saved_err_, STDERR_FILENO);
  ::close(saved_out_);
  ::close(saved_err_);
}

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const std::string& log_path) {
  // Everything the child touches is prepared before fork(): after it only
  // async-signal-safe calls are allowed.
  if (argv.empty()) throw RuntimeFailure("no program to run");
  const std::string program = resolve_program(argv[0]);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  // Opened here (close-on-exec; dup2 in the child clears that for 1 and 2):
  // a log that cannot be written is the parent's error, not a silent child.
  const int log = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (log < 0) throw RuntimeFailure(log_path + ": cannot open the log of '" + argv[0] + "': " + std::strerror(errno));
  const bool in_process = fork_and_call(program);
  if (in_process) {
    // Buffered output not yet written would be written again by the child.
    std::cout.flush();
    std::cerr.flush();
    std::fflush(nullptr);
  }
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int e = errno;
    ::close(log);
    throw RuntimeFailure("cannot start '" + argv[0] + "': " + std::strerror(e));
  }
  if (pid == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the parent died before prctl took effect
    const int null_in = ::open("/dev/null", O_RDONLY);
    ::dup2(log, STDOUT_FILENO);
    ::dup2(log, STDERR_FILENO);
    if (null_in >= 0) {
      ::dup2(null_in, STDIN_FILENO);
      ::close(null_in);
    }
    if (in_process) {
      become_fresh_child();
      call_entry(args);
    }
    ::execv(program.c_str(), args.data());
    const char msg[] = "cannot execute the program\n";
    [[maybe_unused]] const auto w = ::write(STDERR_FILENO, msg, sizeof msg - 1);
    ::_exit(127);
  }
  ::close(log);
  ::setpgid(pid, pid);  // also here, so kill_group() works before the child ran
  pid_ = pid;
  in_process_ = in_process;
}

ChildProcess::~ChildProcess() {
  if (pid_ < 0 || ended_) return;
  kill_group(SIGKILL);
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
}

bool ChildProcess::poll() {
  if (ended_) return true;
  int status = 0;
  const pid_t r = ::waitpid(pid_, &status, WNOHANG);
  if (r == 0 || (r < 0 && errno == EINTR)) return false;
  ended_ = true;
  if (r < 0) {
    exit_code_ = 128;
  } else if (WIFEXITED(status)) {
    exit_code_ = WEXITSTATUS(status);
  } else {
    exit_code_ = 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  }
  // Whatever the job left running in its group (a tool it started) goes with it.
  ::kill(-pid_, SIGKILL);
  return true;
}

void ChildProcess::kill_group(int signal) {
  if (pid_ > 0 && !ended_) ::kill(-pid_, signal);
}

std::string tail_lines(const std::string& path, int count) {
  std::ifstream in(path);
  std::deque<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    lines.push_back(line);
    if (static_cast<int>(lines.size()) > count) lines.pop_front();
  }
  std::string out;
  for (const auto& l : lines) out += (out.empty() ? "" : "\n") + l;
  return out;
}

}  // namespace trajfuse::sim
