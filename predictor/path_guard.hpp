#pragma once
// Paths checked before a command does any work (README, "Commands"): an
// input must be a readable regular file, an output must be replaceable
// without harm. A failure is InputError (exit 2) naming the option and path,
// so a long training never ends in "cannot write" and no special file (FIFO,
// device, symlink) or input is ever replaced by an output.
#include <string>
#include <utility>
#include <vector>

namespace trajfuse {

// `path` ("-" = stdin allowed) exists and is not a folder (pipes and
// symlinks are fine for reading). `option` names it, e.g. "--samples".
void check_input_file(const std::string& path, const std::string& option);

// Every path a command reads and writes, checked together by check().
class PathGuard {
 public:
  // A file read; "-" and "" are ignored.
  PathGuard& input(const std::string& option, const std::string& path);
  // A file written by AtomicFileWriter: its folder must exist, and if the
  // path exists it must be a regular file (not a symlink). "-" and "" ignored.
  PathGuard& output_file(const std::string& option, const std::string& path);
  // A folder written into (created if missing): if it exists it must be a
  // folder; its parent must exist unless `create_parents`.
  PathGuard& output_dir(const std::string& option, const std::string& path, bool create_parents = true);
  // Throws InputError on the first problem, including an output equal to an
  // input or to another output.
  void check() const;

 private:
  struct Entry {
    std::string option, path;
    enum class Kind { kInput, kFile, kDir } kind;
    bool create_parents = true;
  };
  std::vector<Entry> entries_;
};

// True when the two paths name the same file or would (lexically, after
// making them absolute), whether or not they exist yet.
bool same_path(const std::string& a, const std::string& b);

}  // namespace trajfuse
