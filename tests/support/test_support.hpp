#pragma once
// Shared helpers for tests: repository paths, temporary folders, running the
// built trajfuse executable as a real subprocess.
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace trajfuse::test {

std::string source_dir();
std::string cli_path();

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// Runs `command` through /bin/sh, capturing stdout and stderr.
CommandResult run_command(const std::string& command);
// Runs the trajfuse CLI with `args` (already shell-quoted where needed).
CommandResult run_cli(const std::string& args);

// A fresh folder under the system temp dir, removed when the object dies.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

std::string read_file(const std::string& path);
void write_file(const std::string& path, const std::string& text);

// Lines of `text` (its newlines): an error is to be one line on stderr.
inline int newline_count(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

// The staging folders and files (".tmp-" in the name: the outputs' temp +
// rename) left in `folder`; a failed run is to leave none.
inline std::vector<std::string> staging_left(const std::string& folder) {
  std::vector<std::string> left;
  for (const auto& e : std::filesystem::directory_iterator(folder)) {
    if (e.path().filename().string().find(".tmp-") != std::string::npos) left.push_back(e.path().string());
  }
  return left;
}

}  // namespace trajfuse::test
