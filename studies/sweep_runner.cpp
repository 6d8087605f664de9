#include "studies/sweep_runner.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include "common/hash.hpp"
#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/version.hpp"
#include "common/child_runner.hpp"
#include "common/shell_quote.hpp"
#include "studies/sweep_summary.hpp"

namespace trajfuse::sim {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

namespace {

// One sweep per folder at a time; the lock goes with the process, however it ends.
class FolderLock {
 public:
  explicit FolderLock(const std::string& dir) {
    const std::string path = (fs::path(dir) / ".lock").string();
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw InputError(dir + ": cannot create " + path);
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw InputError(dir + ": another sweep is running in this folder");
    }
  }
  ~FolderLock() { ::close(fd_); }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

std::string hostname() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

std::string duration_text(double s) {
  const long t = static_cast<long>(s + 0.5);
  char buf[32];
  if (t >= 3600) {
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  }
  return buf;
}

// Checks that `out` holds this sweep and shard (or nothing yet) and claims it.
void claim_out_dir(const std::string& out, const SweepConfig& c, const std::string& hash, const Shard& shard,
                   const std::vector<SweepJob>& jobs) {
  const fs::path plan = fs::path(out) / "plan.json";
  if (fs::exists(plan)) {
    nlohmann::json p;
    try {
      p = read_json_file(plan.string());
    } catch (const InputError&) {
      p = nlohmann::json();
    }
    const bool same = p.is_object() && p.value("config_hash", "") == hash && p.value("shard", "") == shard.text();
    if (!same) {
      throw InputError(out + ": holds another sweep or shard (plan.json: sweep '" +
                       (p.is_object() ? p.value("sweep", std::string("?")) : std::string("?")) + "', shard " +
                       (p.is_object() ? p.value("shard", std::string("?")) : std::string("?")) +
                       "); give a fresh --out");
    }
  }
  Json ids = Json::array();
  for (const auto& j : jobs) ids.push_back(j.id);
  const Json p{{"format", kSweepPlanFormat}, {"sweep", c.name}, {"config_file", fs::absolute(c.file).string()},
               {"config_hash", hash}, {"shard", shard.text()}, {"jobs", ids}};
  write_text_file_atomic(plan.string(), p.dump(2) + "\n");
  std::error_code ec;
  for (const char* f : {"sweep.json", "summary.json", "summary.md", "summary.csv", "timing.json"}) {
    fs::remove(fs::path(out) / f, ec);
  }
}

// Empties a job's folder for a new attempt. A retry keeps the log of the
// earlier attempts; the first attempt of a run starts it afresh, so that a
// resumed job's folder equals that of an uninterrupted sweep.
void clear_job_dir(const std::string& dir, bool keep_log) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw RuntimeFailure(dir + ": cannot create the job folder: " + ec.message());
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!keep_log || e.path().filename() != "job.log") fs::remove_all(e.path(), ec);
  }
}

struct JobState {
  const SweepJob* job = nullptr;
  std::string dir;
  std::vector<std::string> argv;
  int attempts = 0;
  bool done = false;
  bool resumed = false;
  std::string status;  // ok | failed | timeout
  int exit_code = 0;
  std::string message;
  double seconds = 0.0;
};

struct Running {
  JobState* state = nullptr;
  std::unique_ptr<TimedChild> child;  // the deadline and group kill are the runner's (common/child_runner.hpp)
};

class Progress {
 public:
  Progress(bool bar, std::size_t total, std::size_t already) : bar_(bar), total_(total), finished_(already) {
    start_ = Clock::now();
  }
  void job_ended(const JobState& s, std::size_t running) {
    ++finished_;
    ++ran_;
    if (s.status != "ok") ++failed_;
    if (!bar_) {
      std::fprintf(stderr, "trajfuse sweep: [%zu/%zu] %s %s (%.1f s, attempt %d)%s\n", finished_, total_,
                   s.status.c_str(), s.job->id.c_str(), s.seconds, s.attempts,
                   s.status == "ok" ? "" : (": " + s.message).c_str());
    }
    draw(running, true);
  }
  void draw(std::size_t running, bool force = false) {
    if (!bar_) return;
    const auto now = Clock::now();
    if (!force && now - last_draw_ < std::chrono::milliseconds(250)) return;
    last_draw_ = now;
    constexpr int kWidth = 28;
    const int filled = total_ == 0 ? kWidth : static_cast<int>(kWidth * finished_ / total_);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kWidth, '.');
    std::string eta = "--";
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    if (ran_ > 0) eta = duration_text(elapsed / static_cast<double>(ran_) * static_cast<double>(total_ - finished_));
    std::fprintf(stderr, "\rtrajfuse sweep: [%s] %zu/%zu  failed %zu  running %zu  ETA %s   ", bar.c_str(), finished_,
                 total_, failed_, running, eta.c_str());
    std::fflush(stderr);
  }
  void close() {
    if (!bar_) return;
    draw(0, true);
    std::fprintf(stderr, "\n");
  }

 private:
  bool bar_;
  std::size_t total_, finished_, ran_ = 0, failed_ = 0;
  Clock::time_point start_;
  Clock::time_point last_draw_{};
};

// Settles a finished attempt; returns true when the job should be tried again.
bool settle(Running& r, int retries) {
  JobState& s = *r.state;
  s.seconds += r.child->seconds();
  const int code = r.child->exit_code();
  const std::string log = (fs::path(s.dir) / "job.log").string();
  if (!r.child->timed_out() && code == 0 && job_complete(s.dir)) {
    s.status = "ok";
    s.exit_code = 0;
    s.message.clear();
    return false;
  }
  if (r.child->timed_out()) {
    s.status = "timeout";
    s.exit_code = 124;  // as GNU timeout
    s.message = "timed out (attempt " + std::to_string(s.attempts) + ")";
  } else {
    s.status = "failed";
    s.exit_code = code;
    s.message = code == 0 ? "exited 0 without a complete manifest.json"
                          : (code > 128 ? "killed by signal " + std::to_string(code - 128) : "exit " + std::to_string(code));
    const std::string tail = tail_lines(log, 1);
    if (!tail.empty()) s.message += ": " + tail;
  }
  // Exit 2 is bad input: the same input fails again.
  return s.exit_code != 2 && s.attempts <= retries;
}

}  // namespace

bool job_complete(const std::string& dir) {
  const fs::path m = fs::path(dir) / "manifest.json";
  if (!fs::is_regular_file(m)) return false;
  try {
    const nlohmann::json j = read_json_file(m.string());
    return j.is_object() && j.contains("format");
  } catch (const std::exception&) {
    return false;
  }
}

std::string sweep_config_hash(const SweepConfig& c) {
  std::string bytes = "config\n" + c.text;
  for (const auto& [name, file] : c.scenarios) bytes += "\nscenario " + name + "\n" + read_text_file(file);
  return sha256_hex(bytes);
}

namespace {

// One state per job of the shard; a job whose folder is complete is resumed,
// the others are queued in id order (`queue` points into `states`).
void prepare_jobs(const SweepConfig& c, const SweepRunOptions& opt, const std::vector<SweepJob>& jobs,
                  std::vector<JobState>& states, std::deque<JobState*>& queue, SweepRunResult& result) {
  states.assign(jobs.size(), JobState{});
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    JobState& s = states[i];
    s.job = &jobs[i];
    s.dir = job_dir(opt.out_dir, jobs[i]);
    s.argv = job_arguments(c, jobs[i], s.dir);
    s.argv.insert(s.argv.begin(), opt.executable);
    if (job_complete(s.dir)) {
      s.done = s.resumed = true;
      s.status = "ok";
      ++result.resumed;
    }
  }
  for (auto& s : states) {
    if (!s.done) queue.push_back(&s);
  }
}

// Starts a queued job's next attempt, its command line first in its log.
Running start_attempt(JobState* s, const ChildLimits& limits) {
  clear_job_dir(s->dir, s->attempts > 0);
  ++s->attempts;
  if (std::FILE* log = std::fopen((fs::path(s->dir) / "job.log").c_str(), "a")) {
    std::fprintf(log, "== attempt %d: %s\n", s->attempts, shell_command(s->argv).c_str());
    std::fclose(log);
  }
  Running r;
  r.state = s;
  r.child = std::make_unique<TimedChild>(s->argv, (fs::path(s->dir) / "job.log").string(), limits);
  return r;
}

// Runs the queue, at most opt.jobs children at a time; a retried job goes to
// the front. SIGINT/SIGTERM end every child's group and throw.
void run_queue(const SweepConfig& c, const SweepRunOptions& opt, std::deque<JobState*>& queue, Progress& progress,
               SweepRunResult& result) {
  InterruptGuard signals;
  std::vector<Running> running;
  const ChildLimits limits(c.job.timeout, opt.kill_grace);
  while (!queue.empty() || !running.empty()) {
    if (interrupted()) {
      for (auto& r : running) r.child->terminate();
      for (auto& r : running) {  // each poll() SIGKILLs its group once the grace has passed
        while (!r.child->poll()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      running.clear();
      progress.close();
      throw RuntimeFailure("interrupted: " + std::to_string(result.ran) + " jobs finished in this run; "
                           "rerun the same command to resume");
    }
    while (running.size() < static_cast<std::size_t>(opt.jobs) && !queue.empty()) {
      JobState* s = queue.front();
      queue.pop_front();
      running.push_back(start_attempt(s, limits));
    }
    for (std::size_t i = 0; i < running.size();) {
      Running& r = running[i];
      if (!r.child->poll()) {
        ++i;
        continue;
      }
      if (settle(r, c.job.retries)) {
        queue.push_front(r.state);
      } else {
        r.state->done = true;
        ++result.ran;
        progress.job_ended(*r.state, running.size() - 1);
      }
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
    }
    progress.draw(running.size());
    if (!running.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  progress.close();
}

// sweep.json and the summary: in the order of the ids, from the job folders.
void write_sweep_records(const SweepConfig& c, const SweepRunOptions& opt, const std::string& hash,
                         std::size_t jobs_in_sweep, const std::vector<JobState>& states, SweepRunResult& result) {
  std::vector<SweepRow> rows;
  Json records = Json::array();
  bool all_ok = true;
  for (const auto& s : states) {
    SweepRow row = s.status == "ok" ? read_job_row(*s.job, s.dir, c.summary)
                                    : failed_job_row(*s.job, s.status, s.exit_code, c.summary.size());
    Json rec = row_to_json(row, c.summary);
    rec["dir"] = fs::relative(s.dir, opt.out_dir).string();
    rec["rerun"] = shell_command(s.argv);
    rec["message"] = s.message;
    records.push_back(std::move(rec));
    rows.push_back(std::move(row));
    if (s.status != "ok") {
      all_ok = false;
      result.failures.push_back(s.job->id + ": " + s.message + "\n  rerun: " + shell_command(s.argv) +
                                "\n  log: " + (fs::path(s.dir) / "job.log").string());
    }
  }
  Json rec;
  rec["format"] = kSweepRecordFormat;
  rec["sweep"] = c.name;
  rec["command"] = c.command;
  rec["config_file"] = fs::absolute(c.file).string();
  rec["config_hash"] = hash;
  rec["shard"] = {{"index", opt.shard.index}, {"count", opt.shard.count}};
  rec["jobs_in_sweep"] = jobs_in_sweep;
  rec["provenance"] = {{"trajfuse_version", kVersion}, {"git_commit", kGitCommit}, {"build_type", kBuildType}};
  rec["fields"] = fields_to_json(c.summary);
  rec["all_ok"] = all_ok;
  rec["jobs"] = std::move(records);
  write_text_file_atomic((fs::path(opt.out_dir) / "sweep.json").string(), rec.dump(2) + "\n");
  write_sweep_summary(opt.out_dir, SweepSummaryHeader{c.name, c.command, hash, c.summary}, rows);
}

void write_sweep_timing(const SweepRunOptions& opt, double wall_seconds, const std::vector<JobState>& states,
                        const SweepRunResult& result) {
  Json timing;
  timing["format"] = "trajfuse.timing/1";
  timing["wall_seconds"] = wall_seconds;
  timing["parallel_jobs"] = opt.jobs;
  timing["jobs_run"] = result.ran;
  timing["jobs_resumed"] = result.resumed;
  Json per_job = Json::array();
  for (const auto& s : states) {
    if (!s.resumed) per_job.push_back({{"id", s.job->id}, {"seconds", s.seconds}, {"attempts", s.attempts}});
  }
  timing["jobs"] = std::move(per_job);
  timing["host"] = hostname();
  write_text_file_atomic((fs::path(opt.out_dir) / "timing.json").string(), timing.dump(2) + "\n");
}

}  // namespace

SweepRunResult run_sweep(const SweepConfig& c, const SweepRunOptions& opt) {
  const auto t0 = Clock::now();
  if (opt.jobs < 1) throw InputError("--jobs must be at least 1");
  const std::vector<SweepJob> all = expand_grid(c);
  const std::vector<SweepJob> jobs = select_shard(all, opt.shard);
  const std::string hash = sweep_config_hash(c);

  std::error_code ec;
  fs::create_directories(opt.out_dir, ec);
  if (!fs::is_directory(opt.out_dir)) throw InputError(opt.out_dir + ": cannot create the output folder: " + ec.message());
  FolderLock lock(opt.out_dir);
  claim_out_dir(opt.out_dir, c, hash, opt.shard, jobs);

  SweepRunResult result;
  result.jobs = jobs.size();
  std::vector<JobState> states;
  std::deque<JobState*> queue;
  prepare_jobs(c, opt, jobs, states, queue, result);
  Progress progress(opt.progress_bar, jobs.size(), result.resumed);
  run_queue(c, opt, queue, progress, result);
  write_sweep_records(c, opt, hash, all.size(), states, result);
  write_sweep_timing(opt, std::chrono::duration<double>(Clock::now() - t0).count(), states, result);
  return result;
}

}  // namespace trajfuse::sim
