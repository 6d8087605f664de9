// PathGuard's messages name what a path is; each expected line is written out
// by hand from the path the test creates.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "predictor/errors.hpp"
#include "predictor/path_guard.hpp"

namespace trajfuse {
namespace {

std::string guard_error(const PathGuard& g) {
  try {
    g.check();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PathGuard, RegularFileWhereAFolderIsExpectedIsNamedARegularFile) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "path_guard_regular";
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "out").string();
  std::ofstream(file) << "x";
  PathGuard g;
  g.output_dir("--out", file);
  EXPECT_EQ(guard_error(g), file + ": --out: is a regular file, expected a folder");
  std::filesystem::remove_all(dir);
}

TEST(PathGuard, FolderWhereAFileIsExpectedIsNamedAFolder) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "path_guard_folder";
  std::filesystem::create_directories(dir / "sub");
  const std::string sub = (dir / "sub").string();
  PathGuard g;
  g.output_file("--out", sub);
  EXPECT_EQ(guard_error(g), sub + ": --out: is a folder; an output must be a new or regular file");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace trajfuse
