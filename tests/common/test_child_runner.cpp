// The one child runner (common/child_runner.hpp) on real processes: /bin/sh
// scripts that sleep, ignore SIGTERM, start a child of their own, fail once,
// exit 2. No mocks: the deadlines, group kills and retries are the kernel's.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <string>
#include <thread>

#include "common/child_runner.hpp"
#include "common/shell_quote.hpp"
#include "predictor/errors.hpp"
#include "tests/support/test_support.hpp"

namespace trajfuse::sim {
namespace {

using test::TempDir;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// A process is gone once it no longer exists or is a zombie: a killed
// grandchild is reparented to init, which may reap it later.
bool process_gone(int pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  if (!stat) return true;
  std::string line;
  std::getline(stat, line);
  const auto close = line.rfind(')');
  return close == std::string::npos || line.size() < close + 3 || line[close + 2] == 'Z' || line[close + 2] == 'X';
}

bool gone_within(int pid, double seconds) {
  const auto start = Clock::now();
  while (!process_gone(pid)) {
    if (since(start) > seconds) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

// Waits for `path` to hold a pid (a script writes it once running).
int read_pid(const std::string& path, double seconds = 10) {
  const auto start = Clock::now();
  while (since(start) < seconds) {
    std::ifstream in(path);
    int pid = 0;
    if (in >> pid && pid > 0) return pid;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return -1;
}

// sh that starts a grandchild (sleep, in the same process group since a
// non-interactive shell has no job control), writes its pid, and waits forever.
ChildRun sleeper(const TempDir& dir, const std::string& prelude = "") {
  ChildRun run;
  run.name = "test child";
  run.argv = {"/bin/sh", "-c", prelude + "sleep 1000 & echo $! > " + dir.file("grandchild.pid") + "; wait", "sh"};
  run.log = dir.file("child.log");
  return run;
}

TEST(ChildRunner, AChildThatSleepsForeverIsKilledAtItsTimeoutWithItsGrandchild) {
  TempDir dir;
  ChildRun run = sleeper(dir);
  run.limits = ChildLimits(1.0, 1.0);
  const auto start = Clock::now();
  const ChildOutcome o = run_child(run);
  const double took = since(start);
  EXPECT_TRUE(o.timed_out);
  EXPECT_FALSE(o.ok());
  EXPECT_EQ(o.exit_code, 128 + SIGTERM);  // sh ends on the SIGTERM, no SIGKILL needed
  EXPECT_EQ(o.attempts, 1);
  EXPECT_GE(took, 1.0);
  EXPECT_LT(took, 1.0 + 1.0 + 1.0);  // timeout + grace + polling slack
  const int grandchild = read_pid(dir.file("grandchild.pid"), 0.1);
  ASSERT_GT(grandchild, 0);
  EXPECT_TRUE(gone_within(grandchild, 2.0)) << "grandchild " << grandchild << " still runs";

  const std::string line = child_failure(run, o);
  EXPECT_EQ(line.find('\n'), std::string::npos) << line;
  EXPECT_EQ(line.rfind("test child timed out after 1 s (its process group was killed); log " + run.log, 0), 0u)
      << line;
  EXPECT_NE(line.find("; rerun: /bin/sh -c 'sleep 1000 & echo $! > "), std::string::npos) << line;
}

TEST(ChildRunner, AChildThatIgnoresSigtermIsKilledAfterTheGrace) {
  TempDir dir;
  ChildRun run = sleeper(dir, "trap '' TERM; ");  // the grandchild inherits the ignored SIGTERM
  run.limits = ChildLimits(0.5, 1.0);
  const auto start = Clock::now();
  const ChildOutcome o = run_child(run);
  const double took = since(start);
  EXPECT_TRUE(o.timed_out);
  EXPECT_EQ(o.exit_code, 128 + SIGKILL);
  EXPECT_GE(took, 0.5 + 1.0);
  EXPECT_LT(took, 0.5 + 1.0 + 1.0);
  const int grandchild = read_pid(dir.file("grandchild.pid"), 0.1);
  ASSERT_GT(grandchild, 0);
  EXPECT_TRUE(gone_within(grandchild, 2.0)) << "grandchild " << grandchild << " still runs";
}

TEST(ChildRunner, WhatAChildLeavesInItsGroupGoesWithItWhenItExits) {
  // The child exits 0 at once but leaves a sleeping grandchild behind.
  TempDir dir;
  ChildRun run;
  run.name = "quick child";
  run.argv = {"/bin/sh", "-c", "sleep 1000 & echo $! > " + dir.file("grandchild.pid"), "sh"};
  run.log = dir.file("child.log");
  const ChildOutcome o = run_child(run);
  EXPECT_TRUE(o.ok());
  const int grandchild = read_pid(dir.file("grandchild.pid"), 0.1);
  ASSERT_GT(grandchild, 0);
  EXPECT_TRUE(gone_within(grandchild, 2.0));
}

TEST(ChildRunner, AFailureIsOneLineWithTheLogsErrorAndTheRerunCommand) {
  TempDir dir;
  ChildRun run;
  run.name = "step 'x'";
  run.argv = {"/bin/sh", "-c", "echo working; echo 'Error: no such input'; exit 3", "sh"};
  run.log = dir.file("x.log");
  const ChildOutcome o = run_child(run);
  EXPECT_EQ(o.exit_code, 3);
  EXPECT_FALSE(o.timed_out);
  EXPECT_EQ(child_failure(run, o), "step 'x' failed (exit 3: Error: no such input); log " + run.log +
                                       "; rerun: /bin/sh -c 'echo working; echo '\\''Error: no such input'\\''; "
                                       "exit 3' sh");
}

TEST(ChildRunner, RetriesRuntimeFailuresButNotBadInput) {
  TempDir dir;
  const std::string marker = dir.file("tried");
  ChildRun flaky;
  flaky.name = "flaky";
  // Fails (exit 3) the first time, succeeds the second.
  flaky.argv = {"/bin/sh", "-c", "if [ -e " + marker + " ]; then exit 0; fi; touch " + marker + "; exit 3", "sh"};
  flaky.log = dir.file("flaky.log");
  flaky.retries = 1;
  const ChildOutcome o = run_child(flaky);
  EXPECT_TRUE(o.ok());
  EXPECT_EQ(o.attempts, 2);

  ChildRun bad;
  bad.name = "bad input";
  bad.argv = {"/bin/sh", "-c", "echo tried >> " + dir.file("bad.count") + "; exit 2", "sh"};
  bad.log = dir.file("bad.log");
  bad.retries = 3;
  const ChildOutcome b = run_child(bad);
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_EQ(b.attempts, 1);
  EXPECT_EQ(test::read_file(dir.file("bad.count")), "tried\n");

  ChildRun broken = bad;
  broken.argv = {"/bin/sh", "-c", "echo tried >> " + dir.file("broken.count") + "; exit 4", "sh"};
  broken.retries = 2;
  const ChildOutcome c = run_child(broken);
  EXPECT_EQ(c.attempts, 3);
  EXPECT_EQ(test::read_file(dir.file("broken.count")), "tried\ntried\ntried\n");
  EXPECT_NE(child_failure(broken, c).find("failed (exit 4) after 3 attempts"), std::string::npos)
      << child_failure(broken, c);
}

TEST(ChildRunner, AMissingProgramIsARuntimeFailureNamingIt) {
  TempDir dir;
  ChildRun run;
  run.name = "missing";
  run.argv = {"netconvert-that-is-not-installed", "--help"};
  run.log = dir.file("m.log");
  try {
    run_child(run);
    FAIL() << "expected RuntimeFailure";
  } catch (const RuntimeFailure& e) {
    EXPECT_NE(std::string(e.what()).find("cannot run 'netconvert-that-is-not-installed'"), std::string::npos)
        << e.what();
  }
  // A bare name is looked up in PATH.
  run.argv = {"sh", "-c", "exit 0"};
  EXPECT_TRUE(run_child(run).ok());
}

TEST(ChildRunner, AnInterruptedParentKillsTheChildsGroupAndSaysHowToRerun) {
  TempDir dir;
  ChildRun run = sleeper(dir);
  run.limits = ChildLimits(60.0, 1.0);
  // SIGTERM to this process once the child runs (its grandchild's pid is written).
  std::thread sender([&] {
    if (read_pid(dir.file("grandchild.pid")) > 0) ::kill(::getpid(), SIGTERM);
  });
  const auto start = Clock::now();
  std::string message;
  try {
    run_child(run);
  } catch (const RuntimeFailure& e) {
    message = e.what();
  }
  sender.join();
  EXPECT_LT(since(start), 10.0);
  EXPECT_NE(message.find("test child interrupted (SIGINT/SIGTERM; its process group was killed); log " + run.log +
                         "; rerun: /bin/sh -c "),
            std::string::npos)
      << message;
  const int grandchild = read_pid(dir.file("grandchild.pid"), 0.1);
  ASSERT_GT(grandchild, 0);
  EXPECT_TRUE(gone_within(grandchild, 2.0));
  EXPECT_FALSE(interrupted()) << "the flag outlived the guard";  // the next run starts clean
}

TEST(ShellCommand, TheShellReadsTheWordsBack) {
  // The independent check is the shell itself: each word comes back on its own line.
  const std::vector<std::string> words = {"plain", "two words", "it's", "", "$HOME", "a\"b", "x;y", "*"};
  const std::string cmd = "printf '%s\\n' " + shell_command(words);
  TempDir dir;
  const auto r = test::run_command(cmd);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string expected;
  for (const auto& w : words) expected += w + "\n";
  EXPECT_EQ(r.out, expected);
  EXPECT_EQ(shell_command({"trajfuse", "--set", "a=1"}), "trajfuse --set a=1");  // nothing quoted needlessly
}

}  // namespace
}  // namespace trajfuse::sim
