#pragma once
// The path of the running trajfuse binary: commands that start child
// trajfuse processes (run, sweep, closed-loop) start the same build.
#include <filesystem>
#include <string>

#include "predictor/errors.hpp"

namespace trajfuse::cli {

// /proc/self/exe of a binary replaced while it runs (a rebuild during a long
// sweep) reads "PATH (deleted)": its children are forks of it anyway
// (common/process.hpp), and an exec'd one gets the new binary at PATH rather
// than a path that never exists.
inline std::string executable_path_from_link(std::string link) {
  const std::string deleted = " (deleted)";
  if (link.size() > deleted.size() && link.compare(link.size() - deleted.size(), deleted.size(), deleted) == 0) {
    link.resize(link.size() - deleted.size());
  }
  return link;
}

inline std::string self_executable() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw RuntimeFailure("cannot find the trajfuse executable (/proc/self/exe): " + ec.message());
  return executable_path_from_link(p.string());
}

}  // namespace trajfuse::cli
