// StagedFolder (predictor/staged_folder.hpp): the output folder is built
// beside it and moved in at the end; a killed run's staging folder is
// removed by the next run of the same folder, a live run's is not.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "predictor/staged_folder.hpp"
#include "tests/support/test_support.hpp"

namespace trajfuse {
namespace {

namespace fs = std::filesystem;

void touch(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// The pid of a process that has exited and been reaped.
pid_t dead_pid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return pid;
}

TEST(StagedFolder, CommitMovesTheFilesInAndTheManifestLast) {
  test::TempDir dir;
  const fs::path out = fs::path(dir.path()) / "out";
  touch(out / "old.txt", "old run");
  touch(out / "manifest.json", "old manifest");
  {
    StagedFolder staged(out.string());
    EXPECT_EQ(fs::path(staged.path()).parent_path(), out.parent_path());
    touch(fs::path(staged.path()) / "a.txt", "new");
    touch(fs::path(staged.path()) / "manifest.json", "new manifest");
    staged.commit({"a.txt", "old.txt"}, "manifest.json");
  }
  EXPECT_EQ(test::read_file((out / "a.txt").string()), "new");
  EXPECT_EQ(test::read_file((out / "manifest.json").string()), "new manifest");
  EXPECT_FALSE(fs::exists(out / "old.txt"));  // named but not written: not a leftover either
  for (const auto& e : fs::directory_iterator(dir.path())) EXPECT_EQ(e.path().filename(), "out");
}

TEST(StagedFolder, AKilledRunsStagingFolderGoesAndALiveRunsStays) {
  test::TempDir dir;
  const fs::path parent = dir.path();
  const fs::path dead = parent / (".out.tmp-" + std::to_string(dead_pid()));
  const fs::path live = parent / (".out.tmp-" + std::to_string(::getppid()));
  const fs::path other = parent / (".other.tmp-" + std::to_string(dead_pid()));
  const fs::path odd = parent / ".out.tmp-12ab";
  for (const fs::path& p : {dead, live, other, odd}) touch(p / "samples.jsonl", "partial");
  {
    StagedFolder staged((parent / "out").string());
    EXPECT_FALSE(fs::exists(dead));
    EXPECT_TRUE(fs::exists(live / "samples.jsonl"));
    EXPECT_TRUE(fs::exists(other / "samples.jsonl"));  // another output folder's
    EXPECT_TRUE(fs::exists(odd / "samples.jsonl"));    // not a staging name
    EXPECT_TRUE(fs::is_directory(staged.path()));
  }
  EXPECT_FALSE(fs::exists(parent / (".out.tmp-" + std::to_string(::getpid()))));
}

// A killed job whose new parent has not reaped it yet is a zombie: kill(pid,
// 0) still succeeds, but it writes nothing any more (the case of a sweep
// killed with SIGKILL in a container whose init reaps late).
TEST(StagedFolder, AZombiesStagingFolderGoesToo) {
  test::TempDir dir;
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  // Wait until the child has exited (state Z), without reaping it.
  for (int i = 0; i < 500; ++i) {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    std::getline(stat, line);
    if (line.find(") Z ") != std::string::npos) break;
    ::usleep(2000);
  }
  const fs::path zombie = fs::path(dir.path()) / (".out.tmp-" + std::to_string(pid));
  touch(zombie / "samples.jsonl", "partial");
  { StagedFolder staged((fs::path(dir.path()) / "out").string()); }
  EXPECT_FALSE(fs::exists(zombie));
  int status = 0;
  ::waitpid(pid, &status, 0);
}

}  // namespace
}  // namespace trajfuse
