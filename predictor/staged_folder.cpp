#include "predictor/staged_folder.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "predictor/errors.hpp"

namespace trajfuse {

namespace fs = std::filesystem;

namespace {

// True while `pid` runs. A zombie (killed, not yet reaped by whoever
// inherited it: a killed sweep's job is reparented) has stopped writing and
// counts as gone; so does a pid that no longer exists.
bool process_exists(pid_t pid) {
  if (::kill(pid, 0) != 0 && errno == ESRCH) return false;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return true;  // no /proc: trust kill()
  // "pid (comm) S ...": the state follows the last ')' (comm may hold spaces and parentheses).
  const std::size_t close = line.rfind(')');
  return !(close != std::string::npos && close + 2 < line.size() && line[close + 2] == 'Z');
}

// Staging folders `<prefix><pid>` in `parent` whose process is gone: what a
// killed run (SIGKILL, power loss) of the same output folder left behind.
// A live process's folder is another run at work and is left alone.
void remove_dead_staging(const fs::path& parent, const std::string& prefix) {
  std::error_code ec;
  for (fs::directory_iterator it(parent.empty() ? fs::path(".") : parent, ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) continue;
    const pid_t pid = static_cast<pid_t>(std::strtol(digits.c_str(), nullptr, 10));
    if (pid <= 0 || pid == ::getpid()) continue;
    if (process_exists(pid)) continue;  // another run at work
    std::error_code rm;
    fs::remove_all(it->path(), rm);
  }
}

}  // namespace

StagedFolder::StagedFolder(std::string final_dir) : final_(std::move(final_dir)) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(final_, ec);
  if (fs::exists(st) && !fs::is_directory(st)) {
    throw InputError(final_ + ": exists and is not a folder; an output folder must be new or a folder");
  }
  fs::path final_path = fs::path(final_).lexically_normal();
  if (final_path.filename().empty()) final_path = final_path.parent_path();  // "out/"
  const fs::path parent = final_path.parent_path();
  if (!parent.empty()) fs::create_directories(parent, ec);
  if (!parent.empty() && !fs::is_directory(parent)) {
    throw InputError(final_ + ": cannot create the output folder's parent: " + ec.message());
  }
  // A sibling, so the final renames stay on one file system.
  const std::string prefix = "." + final_path.filename().string() + ".tmp-";
  remove_dead_staging(parent, prefix);
  staging_ = (parent / (prefix + std::to_string(::getpid()))).string();
  fs::remove_all(staging_, ec);
  if (!fs::create_directory(staging_, ec)) {
    throw InputError(final_ + ": cannot create the staging folder " + staging_ + ": " + ec.message());
  }
}

StagedFolder::~StagedFolder() {
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagedFolder::commit(const std::vector<std::string>& files, const std::string& manifest) {
  std::error_code ec;
  fs::create_directories(final_, ec);
  if (!fs::is_directory(final_)) throw RuntimeFailure(final_ + ": cannot create the output folder: " + ec.message());
  // The old manifest goes first: from here on the folder does not claim a
  // complete run until the new manifest arrives.
  fs::remove(fs::path(final_) / manifest, ec);
  auto move_in = [&](const std::string& name) {
    const fs::path from = fs::path(staging_) / name;
    if (!fs::exists(from)) {
      fs::remove(fs::path(final_) / name, ec);  // not a leftover of the earlier run either
      return;
    }
    fs::rename(from, fs::path(final_) / name, ec);
    if (ec) throw RuntimeFailure(final_ + ": cannot move " + name + " into place: " + ec.message());
  };
  for (const auto& f : files) move_in(f);
  move_in(manifest);
  committed_ = true;
}

}  // namespace trajfuse
