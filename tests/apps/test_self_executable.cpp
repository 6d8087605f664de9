// The running binary's path as child runs name it (apps/self_executable.hpp).
#include <gtest/gtest.h>

#include <filesystem>

#include "apps/self_executable.hpp"

namespace trajfuse::cli {
namespace {

TEST(SelfExecutable, AReplacedBinaryIsNamedByItsPathNotByTheKernelsDeletedMark) {
  EXPECT_EQ(executable_path_from_link("/opt/b/trajfuse (deleted)"), "/opt/b/trajfuse");
  EXPECT_EQ(executable_path_from_link("/opt/b/trajfuse"), "/opt/b/trajfuse");
  EXPECT_EQ(executable_path_from_link("/opt/my (deleted) dir/trajfuse"), "/opt/my (deleted) dir/trajfuse");
  EXPECT_EQ(executable_path_from_link(" (deleted)"), " (deleted)");  // nothing but the mark: not a path to cut
}

TEST(SelfExecutable, IsThisProcesssExistingBinary) {
  const std::string self = self_executable();
  EXPECT_TRUE(std::filesystem::is_regular_file(self)) << self;
  EXPECT_TRUE(std::filesystem::equivalent(self, "/proc/self/exe")) << self;
}

}  // namespace
}  // namespace trajfuse::cli
