// Outputs that used to be clobbered or destroyed: special files, inputs,
// missing folders, and an earlier complete output when a later run fails.
#include <sys/stat.h>

#include "tests/hostile/hostile_support.hpp"

namespace trajfuse::hostile {
namespace {

using test::TempDir;
namespace fs = std::filesystem;

std::string predict_cv_into(const TempDir& dir, const std::string& out) {
  return "predict --predictor cv --samples " + dir.file("s.jsonl") + " --out " + out;
}

TEST(HostileOutputs, AFifoIsNeverReplaced) {
  TempDir dir;
  test::write_file(dir.file("s.jsonl"), good_samples());
  ASSERT_EQ(::mkfifo(dir.file("fifo").c_str(), 0600), 0);
  const auto r = run(predict_cv_into(dir, dir.file("fifo")));
  expect_refused(r, {dir.file("fifo"), "--out", "FIFO"});
  EXPECT_TRUE(fs::is_fifo(dir.file("fifo")));
}

TEST(HostileOutputs, ADeviceIsNeverWritten) {
  TempDir dir;
  test::write_file(dir.file("s.jsonl"), good_samples());
  const auto r = run(predict_cv_into(dir, "/dev/full"));
  expect_refused(r, {"/dev/full", "--out", "character device"});
  EXPECT_TRUE(fs::is_character_file("/dev/full"));
}

TEST(HostileOutputs, ASymlinkAndItsTargetAreLeftAlone) {
  TempDir dir;
  test::write_file(dir.file("s.jsonl"), good_samples());
  test::write_file(dir.file("target"), "precious\n");
  fs::create_symlink(dir.file("target"), dir.file("link"));
  const auto r = run(predict_cv_into(dir, dir.file("link")));
  expect_refused(r, {dir.file("link"), "--out", "symbolic link"});
  EXPECT_TRUE(fs::is_symlink(dir.file("link")));
  EXPECT_EQ(test::read_file(dir.file("target")), "precious\n");
}

TEST(HostileOutputs, AnOutputEqualToAnInputIsRefused) {
  TempDir dir;
  const std::string samples = good_samples();
  test::write_file(dir.file("s.jsonl"), samples);
  auto r = run(predict_cv_into(dir, dir.file("s.jsonl")));
  expect_refused(r, {"--out", "same file as --samples"});
  EXPECT_EQ(test::read_file(dir.file("s.jsonl")), samples);
  // The same file by another spelling.
  r = run(predict_cv_into(dir, dir.file("./s.jsonl")));
  expect_refused(r, {"--out", "same file as --samples"});
  EXPECT_EQ(test::read_file(dir.file("s.jsonl")), samples);
}

TEST(HostileOutputs, ExportIntoItsOwnInputOrAFifoIsRefused) {
  TempDir dir;
  const std::string samples = good_samples();
  test::write_file(dir.file("s.jsonl"), samples);
  auto r = run("export samples --in " + dir.file("s.jsonl") + " --out " + dir.file("./s.jsonl"));
  expect_refused(r, {"--out", "same file as --in"});
  EXPECT_EQ(test::read_file(dir.file("s.jsonl")), samples);
  ASSERT_EQ(::mkfifo(dir.file("fifo").c_str(), 0600), 0);
  r = run("export samples --in " + dir.file("s.jsonl") + " --out " + dir.file("fifo"));
  expect_refused(r, {dir.file("fifo"), "--out", "FIFO"});
  EXPECT_TRUE(fs::is_fifo(dir.file("fifo")));
}

TEST(HostileOutputs, TrainFusionTimingIntoAMissingFolderFailsBeforeTraining) {
  TempDir dir;
  test::write_file(dir.file("s.jsonl"), good_samples());
  test::write_file(dir.file("b.jsonl"), prediction_line("a") + "\n");
  const auto r = run("train-fusion --train " + dir.file("s.jsonl") + " --heldout " + dir.file("s.jsonl") +
                     " --baseline " + dir.file("b.jsonl") + " --out " + dir.file("m.json") + " --timing " +
                     dir.file("nowhere/timing.json"));
  expect_refused(r, {"--timing", "does not exist"}, dir.file("m.json"));
}

TEST(HostileOutputs, ImportManifestIntoAMissingFolderWritesNoSamples) {
  TempDir dir;
  test::write_file(dir.file("t.csv"),
                   "track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy,psi_rad,length,width\n"
                   "1,1,0,car,0,0,10,0,0,4.5,1.8\n");
  const auto r = run("import csv --tracks " + dir.file("t.csv") + " --rate 10 --out " + dir.file("s.jsonl") +
                     " --manifest " + dir.file("nowhere/m.json"));
  expect_refused(r, {"--manifest", "does not exist"}, dir.file("s.jsonl"));
}

TEST(HostileOutputs, AFailedRunKeepsTheEarlierCompleteOutput) {
  TempDir dir;
  test::write_file(dir.file("s.jsonl"), good_samples());
  ASSERT_EQ(run(predict_cv_into(dir, dir.file("p.jsonl"))).exit_code, 0);
  const std::string before = test::read_file(dir.file("p.jsonl"));
  test::write_file(dir.file("s.jsonl"), good_samples() + sample_line("d", 3) + "\n");
  const auto r = run(predict_cv_into(dir, dir.file("p.jsonl")));
  expect_refused(r, {dir.file("s.jsonl") + ":4:", "'history'"});
  EXPECT_EQ(test::read_file(dir.file("p.jsonl")), before);
  EXPECT_EQ(test::staging_left(dir.path().string()), std::vector<std::string>{});
}

TEST(HostileOutputs, AFailedSimulateKeepsTheEarlierRunInItsFolder) {
  TempDir dir;
  // An earlier complete run (the files simulate writes, manifest last).
  const std::string run_dir = dir.file("run");
  fs::create_directory(run_dir);
  for (const char* f : {"tracks.csv", "samples.jsonl", "timing.json", "sumo.log", "manifest.json"}) {
    test::write_file(run_dir + "/" + f, std::string("earlier ") + f + "\n");
  }
  // A SUMO configuration that exists but that SUMO cannot load: a runtime failure.
  test::write_file(dir.file("broken.sumocfg"), "<configuration><input><net-file value=\"missing.net.xml\"/></input></configuration>\n");
  const auto r = run("simulate --sumocfg " + dir.file("broken.sumocfg") + " --seed 1 --duration 5 --out " + run_dir +
                     " --cache-dir " + dir.file("cache"));
  if (r.err.find("without SUMO") != std::string::npos) GTEST_SKIP() << "built without SUMO";
  EXPECT_NE(r.exit_code, 0) << r.err;
  for (const char* f : {"tracks.csv", "samples.jsonl", "timing.json", "sumo.log", "manifest.json"}) {
    EXPECT_EQ(test::read_file(run_dir + "/" + f), std::string("earlier ") + f + "\n") << f;
  }
  EXPECT_EQ(test::staging_left(dir.path().string()), std::vector<std::string>{});
}

}  // namespace
}  // namespace trajfuse::hostile
