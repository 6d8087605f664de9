#include "predictor/staged_folder.hpp"

#include <unistd.h>

#include <filesystem>
#include <system_error>

#include "predictor/errors.hpp"

namespace trajfuse {

namespace fs = std::filesystem;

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
  staging_ = (parent / ("." + final_path.filename().string() + ".tmp-" + std::to_string(::getpid()))).string();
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
