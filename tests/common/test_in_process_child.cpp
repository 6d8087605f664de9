// Children of this very program started as forks that call an entry
// function instead of exec'ing it again (common/process.hpp): when that
// happens, and that the forked child looks as an exec'd one would (default
// signal handlers, no close-on-exec descriptors, no guard state, none of the
// parent's unwritten output) and obeys the same deadline. The "program" is
// this test binary: exec'd, it is GoogleTest running no test; forked, it is
// in_process_entry below, so the log tells which of the two ran.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "common/child_runner.hpp"
#include "common/process.hpp"
#include "tests/support/test_support.hpp"

namespace trajfuse::sim {
namespace {

using test::TempDir;

std::string this_binary() { return std::filesystem::read_symlink("/proc/self/exe").string(); }

// argv[1] says what the forked child reports, on its stdout (the log).
int in_process_entry(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "";
  if (what == "echo") {
    std::printf("entry ran:");
    for (int i = 2; i < argc; ++i) std::printf(" %s", argv[i]);
    std::printf("\n");
    return 7;
  }
  if (what == "state") {
    struct sigaction term {};
    sigaction(SIGTERM, nullptr, &term);
    const int fd = argc > 2 ? std::atoi(argv[2]) : -1;
    std::printf("sigterm default: %d; interrupted: %d; cloexec fd open: %d\n", term.sa_handler == SIG_DFL ? 1 : 0,
                interrupted() ? 1 : 0, ::fcntl(fd, F_GETFD) >= 0 ? 1 : 0);
    return 0;
  }
  if (what == "sleep") {
    std::this_thread::sleep_for(std::chrono::seconds(30));
    return 0;
  }
  return 9;
}

// Registers the entry for this binary for one test, and forgets it after.
class InProcessChild : public ::testing::Test {
 protected:
  void SetUp() override {
    ::unsetenv("TRAJFUSE_CHILD_EXEC");
    set_in_process_entry(this_binary(), &in_process_entry);
  }
  void TearDown() override {
    set_in_process_entry("", nullptr);
    ::unsetenv("TRAJFUSE_CHILD_EXEC");
  }
  // Runs {this binary, args...} to its end; returns the exit code, the log in `log`.
  int run(const std::vector<std::string>& args, std::string& log, bool* in_process = nullptr) {
    std::vector<std::string> argv = {this_binary()};
    argv.insert(argv.end(), args.begin(), args.end());
    const std::string path = dir_.file("child-" + std::to_string(++runs_) + ".log");
    ChildProcess child(argv, path);
    if (in_process) *in_process = child.in_process();
    while (!child.poll()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    log = test::read_file(path);
    return child.exit_code();
  }
  TempDir dir_;
  int runs_ = 0;
};

// An exec'd test binary given this filter runs no test and says so.
const std::string kNoTest = "--gtest_filter=NoSuchSuite.NoSuchTest";

TEST_F(InProcessChild, ASingleThreadedParentForksAndCallsTheEntryWithTheArguments) {
  std::string log;
  bool forked = false;
  EXPECT_EQ(run({"echo", "a", "b c"}, log, &forked), 7);
  EXPECT_TRUE(forked);
  EXPECT_EQ(log, "entry ran: a b c\n");
}

TEST_F(InProcessChild, AnotherProgramIsExecd) {
  std::string log;
  ChildProcess child({"/bin/echo", "echo", "x"}, dir_.file("echo.log"));
  EXPECT_FALSE(child.in_process());
  while (!child.poll()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  EXPECT_EQ(child.exit_code(), 0);
  EXPECT_EQ(test::read_file(dir_.file("echo.log")), "echo x\n");
}

TEST_F(InProcessChild, WithASecondThreadAliveTheChildIsExecd) {
  // A fork copies only the calling thread; locks the other holds would stay held.
  std::mutex mu;
  std::condition_variable cv;
  bool release = false;
  std::thread other([&] {
    std::unique_lock<std::mutex> lock(mu);
    cv.wait(lock, [&] { return release; });
  });
  std::string log;
  bool forked = true;
  const int code = run({"echo", "a", kNoTest}, log, &forked);
  {
    std::lock_guard<std::mutex> lock(mu);
    release = true;
  }
  cv.notify_one();
  other.join();
  EXPECT_FALSE(forked);
  EXPECT_EQ(code, 0);
  EXPECT_EQ(log.find("entry ran"), std::string::npos) << log;
  EXPECT_NE(log.find("0 tests"), std::string::npos) << log;
}

TEST_F(InProcessChild, AForkBlockOrTheEnvironmentVariableMakesItExec) {
  std::string log;
  bool forked = true;
  {
    const InProcessForkBlock block;  // e.g. an open libsumo simulation
    EXPECT_EQ(run({"echo", kNoTest}, log, &forked), 0);
    EXPECT_FALSE(forked);
    EXPECT_EQ(log.find("entry ran"), std::string::npos) << log;
  }
  ::setenv("TRAJFUSE_CHILD_EXEC", "1", 1);
  EXPECT_EQ(run({"echo", kNoTest}, log, &forked), 0);
  EXPECT_FALSE(forked);
  ::setenv("TRAJFUSE_CHILD_EXEC", "0", 1);  // only "1" forces exec
  EXPECT_EQ(run({"echo", "z"}, log, &forked), 7);
  EXPECT_TRUE(forked);
  EXPECT_EQ(log, "entry ran: z\n");
}

TEST_F(InProcessChild, TheForkedChildHasDefaultHandlersNoGuardAndNoCloexecDescriptors) {
  const InterruptGuard guard;  // SIGTERM caught here, in the parent
  struct sigaction term {};
  sigaction(SIGTERM, nullptr, &term);
  ASSERT_NE(term.sa_handler, SIG_DFL);
  const int fd = ::open(dir_.file("held").c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  ASSERT_GE(fd, 0);
  std::string log;
  bool forked = false;
  EXPECT_EQ(run({"state", std::to_string(fd)}, log, &forked), 0);
  ::close(fd);
  EXPECT_TRUE(forked);
  EXPECT_EQ(log, "sigterm default: 1; interrupted: 0; cloexec fd open: 0\n");
}

TEST_F(InProcessChild, TheParentsUnwrittenOutputIsNotWrittenAgainByTheChild) {
  // Fully buffered (ctest's stdout is a pipe; a file here to be sure): the
  // child's copy of the buffer would end up in its log.
  const std::string out = dir_.file("parent-stdout");
  std::fflush(stdout);
  const int saved = ::dup(STDOUT_FILENO);
  std::FILE* redirected = std::freopen(out.c_str(), "w", stdout);
  ASSERT_NE(redirected, nullptr);
  std::setvbuf(stdout, nullptr, _IOFBF, 1 << 16);
  std::printf("parent-only text");
  std::string log;
  const int code = run({"echo", "y"}, log);
  std::fflush(stdout);
  ::dup2(saved, STDOUT_FILENO);
  ::close(saved);
  EXPECT_EQ(code, 7);
  EXPECT_EQ(log, "entry ran: y\n");
  EXPECT_EQ(test::read_file(out), "parent-only text");
}

TEST_F(InProcessChild, AForkedChildPastItsDeadlineIsKilled) {
  const auto start = std::chrono::steady_clock::now();
  TimedChild child({this_binary(), "sleep"}, dir_.file("sleep.log"), ChildLimits(0.3, 0.5));
  while (!child.poll()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_TRUE(child.timed_out());
  EXPECT_EQ(child.exit_code(), 128 + SIGTERM);
  EXPECT_LT(took, 5.0);
}

}  // namespace
}  // namespace trajfuse::sim
