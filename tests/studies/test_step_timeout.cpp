// `trajfuse run` and `trajfuse regress` steps under the one child runner:
// a step that hangs ends at the run config's step_timeout (its process group
// killed, a grandchild included) with one line naming it, its log and the
// command that reruns it; the closed-loop step hands job_timeout to every run.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "predictor/errors.hpp"
#include "studies/study_config.hpp"
#include "studies/study_pipeline.hpp"
#include "tests/support/test_support.hpp"

namespace trajfuse::sim {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

bool alive(int pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const auto close = line.rfind(')');
  return close != std::string::npos && line.size() > close + 2 && line[close + 2] != 'Z' && line[close + 2] != 'X';
}

TEST(StepTimeout, AHangingStepEndsAtItsTimeoutWithItsGrandchildAndNamesItsRerunCommand) {
  TempDir dir;
  // Stands in for the trajfuse binary: the step's arguments follow it, as they follow trajfuse.
  const std::string exe = dir.file("hang.sh");
  test::write_file(exe, "#!/bin/sh\nsleep 1000 &\necho $! > " + dir.file("grandchild.pid") + "\nwait\n");
  fs::permissions(exe, fs::perms::owner_all);
  fs::create_directories(dir.file("logs"));
  StudyStep step{"train-fusion", {"train-fusion", "--out", dir.file("fusion.json")}, {dir.file("fusion.json")}};
  step.timeout = 1.0;
  const auto start = std::chrono::steady_clock::now();
  std::string message;
  try {
    run_step(step, exe, dir.file("logs"));
    ADD_FAILURE() << "expected RuntimeFailure";
  } catch (const RuntimeFailure& e) {
    message = e.what();
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GE(secs, 1.0);
  EXPECT_LT(secs, 5.0);
  EXPECT_EQ(message, "step 'train-fusion' timed out after 1 s (its process group was killed); log " +
                         dir.file("logs/train-fusion.log") + "; rerun: " + exe + " train-fusion --out " +
                         dir.file("fusion.json"));
  std::ifstream pid_file(dir.file("grandchild.pid"));
  int grandchild = 0;
  ASSERT_TRUE(pid_file >> grandchild);
  for (int i = 0; i < 100 && alive(grandchild); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_FALSE(alive(grandchild)) << "grandchild " << grandchild << " outlived its step";
  EXPECT_FALSE(fs::exists(dir.file("fusion.json")));
}

TEST(StepTimeout, TheRunConfigSetsEveryStepsTimeoutAndTheClosedLoopRunsOnes) {
  const StudyConfig c = study_config_from_yaml(
      "families: [highway]\nstep_timeout: 900\njob_timeout: 240\nclosed_loop: {enabled: true}\n", "t.yaml");
  const auto steps = study_steps(c, "/tmp/out");
  ASSERT_FALSE(steps.empty());
  for (const auto& s : steps) EXPECT_EQ(s.timeout, 900.0) << s.name;
  const auto& cl = steps.back();
  ASSERT_EQ(cl.name, "closed-loop");
  const auto at = std::find(cl.args.begin(), cl.args.end(), "--run-timeout");
  ASSERT_NE(at, cl.args.end());
  EXPECT_EQ(*(at + 1), "240");
  EXPECT_NE(study_config_json(c).find("\"step_timeout\":900"), std::string::npos);

  // The default is not written, so a study on it keeps the identity it had before the key existed.
  const StudyConfig d = study_config_from_yaml("families: [highway]\n", "d.yaml");
  EXPECT_EQ(d.step_timeout, kDefaultStepTimeout);
  EXPECT_EQ(study_config_json(d).find("step_timeout"), std::string::npos);
  try {
    study_config_from_yaml("families: [highway]\nstep_timeout: 0\n", "z.yaml").validate("z.yaml");
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("step_timeout"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace trajfuse::sim
