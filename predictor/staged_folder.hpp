#pragma once
// A command's output folder built beside it and moved in at the end, so that
// a run that fails (or is killed) leaves the folder's earlier complete run as
// it was (README, "Commands"). The files go in one rename each; the manifest,
// which marks a run complete, is removed first and moved in last, so the
// folder never shows a manifest next to files of another run.
#include <string>
#include <vector>

namespace trajfuse {

class StagedFolder {
 public:
  // Creates `<parent>/.<name>.tmp-<pid>` (and the parents of `final_dir`),
  // first removing the `.<name>.tmp-<pid>` folders of processes that no
  // longer exist: a killed run cannot remove its own, and a resumed sweep
  // would otherwise keep them beside the job's finished folder.
  // Throws InputError when `final_dir` exists and is not a folder.
  explicit StagedFolder(std::string final_dir);
  // Removes the staging folder unless commit() ran.
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  // Where the command writes.
  const std::string& path() const { return staging_; }
  // Moves `files` (names inside the staging folder) into the final folder,
  // then `manifest` last; files a run did not write are skipped.
  void commit(const std::vector<std::string>& files, const std::string& manifest);

 private:
  std::string final_;
  std::string staging_;
  bool committed_ = false;
};

}  // namespace trajfuse
