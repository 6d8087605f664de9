#include "common/child_runner.hpp"

#include <signal.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <thread>

#include "common/shell_quote.hpp"
#include "predictor/errors.hpp"

namespace trajfuse::sim {

namespace {

using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void on_interrupt(int sig) { g_interrupted = sig; }  // a signal number is never 0

std::mutex g_guard_mutex;
int g_guard_depth = 0;
struct sigaction g_old_int {};
struct sigaction g_old_term {};

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

}  // namespace

InterruptGuard::InterruptGuard() {
  std::lock_guard<std::mutex> lock(g_guard_mutex);
  if (g_guard_depth++ > 0) return;
  g_interrupted = 0;
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &g_old_int);
  sigaction(SIGTERM, &sa, &g_old_term);
}

InterruptGuard::~InterruptGuard() {
  std::lock_guard<std::mutex> lock(g_guard_mutex);
  if (--g_guard_depth > 0) return;
  sigaction(SIGINT, &g_old_int, nullptr);
  sigaction(SIGTERM, &g_old_term, nullptr);
  g_interrupted = 0;  // whoever saw it has thrown by now; the next run starts clean
}

bool interrupted() { return g_interrupted != 0; }

const char* interrupt_signal_name() {
  switch (g_interrupted) {
    case 0: return "";
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    default: return "a signal";
  }
}

void throw_interrupted(const std::string& where) {
  throw Interrupted(std::string("interrupted by ") + interrupt_signal_name() + " " + where);
}

void forget_interrupt_guards() {
  // The parent had one thread when it forked, so the mutex is free here.
  g_guard_depth = 0;
  g_interrupted = 0;
}

TimedChild::TimedChild(const std::vector<std::string>& argv, const std::string& log, const ChildLimits& limits)
    : child_(std::make_unique<ChildProcess>(argv, log)), limits_(limits), start_(Clock::now()) {}

bool TimedChild::poll() {
  const auto now = Clock::now();
  if (!term_ && now - start_ > std::chrono::duration<double>(limits_.timeout)) {
    timed_out_ = true;
    terminate();
  } else if (term_ && now - term_sent_ > std::chrono::duration<double>(limits_.kill_grace)) {
    child_->kill_group(SIGKILL);
  }
  return child_->poll();  // which also SIGKILLs whatever the child left in its group
}

void TimedChild::terminate() {
  if (term_) return;
  term_ = true;
  term_sent_ = Clock::now();
  child_->kill_group(SIGTERM);
}

double TimedChild::seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

ChildOutcome run_child(const ChildRun& run) {
  InterruptGuard guard;
  ChildOutcome out;
  if (!run.append_log) std::ofstream(run.log, std::ios::trunc);  // this run's log only
  for (;;) {
    ++out.attempts;
    TimedChild child(run.argv, run.log, run.limits);
    auto pause = std::chrono::milliseconds(1);
    while (!child.poll()) {
      if (interrupted()) {
        child.terminate();
        while (!child.poll()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
        out.exit_code = child.exit_code();
        out.seconds += child.seconds();
        throw RuntimeFailure(run.name + " interrupted (SIGINT/SIGTERM; its process group was killed); log " +
                             run.log + "; rerun: " + shell_command(run.argv));
      }
      // Short children (netconvert of a small net) end in milliseconds: poll
      // often at first, then every 50 ms.
      std::this_thread::sleep_for(pause);
      pause = std::min(pause * 2, std::chrono::milliseconds(50));
    }
    out.exit_code = child.exit_code();
    out.timed_out = child.timed_out();
    out.seconds += child.seconds();
    if (out.ok()) return out;
    // Exit 2 is bad input: the same input fails again.
    if (!out.timed_out && out.exit_code == 2) return out;
    if (out.attempts > run.retries) return out;
  }
}

std::string child_failure(const ChildRun& run, const ChildOutcome& o) {
  const std::string error = last_error_line(run.log);
  const std::string detail = error.empty() ? "" : ": " + error;
  std::string what;
  if (o.timed_out) {
    what = "timed out after " + seconds_text(run.limits.timeout) + " s (its process group was killed)";
  } else if (o.exit_code > 128) {
    what = "was killed by signal " + std::to_string(o.exit_code - 128) + " (" +
           (error.empty() ? std::string("no error in its log") : error) + ")";
  } else {
    what = "failed (exit " + std::to_string(o.exit_code) + detail + ")";
  }
  if (o.attempts > 1) what += " after " + std::to_string(o.attempts) + " attempts";
  return run.name + " " + what + "; log " + run.log + "; rerun: " + shell_command(run.argv);
}

}  // namespace trajfuse::sim
