#pragma once
// The path of the running trajfuse binary: commands that start child
// trajfuse processes (run, sweep, closed-loop) start the same build.
#include <filesystem>
#include <string>

#include "predictor/errors.hpp"

namespace trajfuse::cli {

inline std::string self_executable() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw RuntimeFailure("cannot find the trajfuse executable (/proc/self/exe): " + ec.message());
  return p.string();
}

}  // namespace trajfuse::cli
