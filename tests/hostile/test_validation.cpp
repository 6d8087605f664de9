// Invalid records that used to be accepted with exit 0: every reader refuses
// them with file, line and field (predictor/validation.hpp).
#include "tests/hostile/hostile_support.hpp"

namespace trajfuse::hostile {
namespace {

using test::TempDir;

// `predict --predictor cv` on samples whose second line is `bad`.
test::CommandResult predict_cv(const TempDir& dir, const std::string& bad) {
  test::write_file(dir.file("s.jsonl"), sample_line("a") + "\n" + bad + "\n");
  return run("predict --predictor cv --samples " + dir.file("s.jsonl") + " --out " + dir.file("p.jsonl"));
}

TEST(HostileValidation, HistoryOfTheWrongLengthIsRefused) {
  for (int n : {3, 9}) {
    TempDir dir;
    const auto r = predict_cv(dir, sample_line("b", n));
    expect_refused(r, {dir.file("s.jsonl") + ":2:", "'history'", "has " + std::to_string(n) + " points, expected 8"},
                   dir.file("p.jsonl"));
  }
}

TEST(HostileValidation, FutureOfTheWrongLengthIsRefused) {
  TempDir dir;
  const auto r = predict_cv(dir, sample_line("b", 8, 3));
  expect_refused(r, {dir.file("s.jsonl") + ":2:", "'future'", "expected 6"}, dir.file("p.jsonl"));
}

TEST(HostileValidation, DtOtherThanTheConfiguredOneIsRefused) {
  for (double dt : {0.0, -0.5, 0.1}) {
    TempDir dir;
    const auto r = predict_cv(dir, sample_line("b", 8, 6, dt));
    expect_refused(r, {dir.file("s.jsonl") + ":2:", "'dt'"}, dir.file("p.jsonl"));
  }
}

TEST(HostileValidation, ZeroNegativeOrHugeSizesAreRefused) {
  for (const char* size : {"[0,1.8]", "[-4.5,1.8]", "[4.5,1e300]"}) {
    TempDir dir;
    std::string bad = sample_line("b");
    bad.replace(bad.find("[4.5,1.8]"), 9, size);
    const auto r = predict_cv(dir, bad);
    expect_refused(r, {dir.file("s.jsonl") + ":2:", "'size'"}, dir.file("p.jsonl"));
  }
}

TEST(HostileValidation, FiniteButHugeCoordinateIsRefusedAtReadTime) {
  TempDir dir;
  std::string bad = sample_line("b");
  bad.replace(bad.find("[5,0]"), 5, "[1e300,0]");
  const auto r = predict_cv(dir, bad);
  expect_refused(r, {dir.file("s.jsonl") + ":2:", "'history' point 1", "bound of 10000000 m"}, dir.file("p.jsonl"));
}

TEST(HostileValidation, DuplicateSampleIdIsRefusedNamingTheFirstLine) {
  TempDir dir;
  const auto r = predict_cv(dir, sample_line("a"));
  expect_refused(r, {dir.file("s.jsonl") + ":2:", "'id'", "first at line 1"}, dir.file("p.jsonl"));
}

TEST(HostileValidation, ALongIdIsCutInTheMessage) {
  TempDir dir;
  const std::string id(2'000'000, 'x');
  test::write_file(dir.file("s.jsonl"), sample_line(id) + "\n" + sample_line(id) + "\n");
  const auto r = run("predict --predictor cv --samples " + dir.file("s.jsonl") + " --out " + dir.file("p.jsonl"));
  expect_refused(r, {dir.file("s.jsonl") + ":2:", "'id'", "...' (2000000 bytes)"}, dir.file("p.jsonl"));
  EXPECT_LT(r.err.size(), 600u);
}

TEST(HostileValidation, BadProbabilitiesAreRefusedByEveryPredictionReader) {
  for (const char* probs : {"[-0.2,1.2]", "[0.5,0.6]", "[1.5,-0.5]"}) {
    TempDir dir;
    test::write_file(dir.file("s.jsonl"), good_samples());
    const std::string two_modes = "[[[40,0],[45,0],[50,0],[55,0],[60,0],[65,0]],[[40,1],[45,1],[50,1],[55,1],[60,1],[65,1]]]";
    test::write_file(dir.file("theirs.jsonl"), prediction_line("a", "[0.5,0.5]", two_modes) + "\n" +
                                                   prediction_line("b", probs, two_modes) + "\n" +
                                                   prediction_line("c", "[0.5,0.5]", two_modes) + "\n");
    // The JSONL reader (predict --predictor file) and the evaluation reader.
    auto r = run("predict --predictor file --predictions " + dir.file("theirs.jsonl") + " --samples " +
                 dir.file("s.jsonl") + " --out " + dir.file("p.jsonl"));
    expect_refused(r, {dir.file("theirs.jsonl") + ":2:", "'probs'"}, dir.file("p.jsonl"));
    r = run("evaluate --samples " + dir.file("s.jsonl") + " --predictions x=" + dir.file("theirs.jsonl") +
            " --out " + dir.file("eval"));
    expect_refused(r, {dir.file("theirs.jsonl") + ":2:", "'probs'"}, dir.file("eval/metrics.json"));
  }
}

TEST(HostileValidation, PredictionForASampleThatIsNotThereIsRefused) {
  TempDir dir;
  test::write_file(dir.file("s.jsonl"), good_samples());
  test::write_file(dir.file("theirs.jsonl"), prediction_line("a") + "\n" + prediction_line("b") + "\n" +
                                                 prediction_line("zz") + "\n" + prediction_line("c") + "\n");
  const auto r = run("predict --predictor file --predictions " + dir.file("theirs.jsonl") + " --samples " +
                     dir.file("s.jsonl") + " --out " + dir.file("p.jsonl"));
  expect_refused(r, {dir.file("theirs.jsonl") + ":3:", "'id'", "'zz'"}, dir.file("p.jsonl"));
}

TEST(HostileValidation, EvaluateRefusesAHugeFutureInsteadOfReportingInfinity) {
  TempDir dir;
  std::string bad = sample_line("b");
  bad.replace(bad.find("[40,0]"), 6, "[1e300,0]");
  test::write_file(dir.file("s.jsonl"), sample_line("a") + "\n" + bad + "\n");
  test::write_file(dir.file("cv.jsonl"), prediction_line("a") + "\n" + prediction_line("b") + "\n");
  const auto r = run("evaluate --samples " + dir.file("s.jsonl") + " --predictions cv=" + dir.file("cv.jsonl") +
                     " --out " + dir.file("eval"));
  expect_refused(r, {dir.file("s.jsonl") + ":2:", "'future' point 0"}, dir.file("eval/metrics.json"));
}

TEST(HostileValidation, EvaluateRefusesAHistoryOfAnotherLength) {
  TempDir dir;
  test::write_file(dir.file("s.jsonl"), sample_line("a") + "\n" + sample_line("b", 3) + "\n");
  test::write_file(dir.file("cv.jsonl"), prediction_line("a") + "\n" + prediction_line("b") + "\n");
  const auto r = run("evaluate --samples " + dir.file("s.jsonl") + " --predictions cv=" + dir.file("cv.jsonl") +
                     " --out " + dir.file("eval"));
  expect_refused(r, {dir.file("s.jsonl") + ":2:", "'history' has 3 points, expected 8"},
                 dir.file("eval/metrics.json"));
}

TEST(HostileValidation, AFolderGivenAsAnInputFileIsRefused) {
  TempDir dir;
  std::filesystem::create_directory(dir.file("samples"));
  auto r = run("predict --predictor cv --samples " + dir.file("samples") + " --out " + dir.file("p.jsonl"));
  expect_refused(r, {dir.file("samples"), "--samples", "folder"}, dir.file("p.jsonl"));
  r = run("candidates --in " + dir.file("samples") + " --out " + dir.file("c.jsonl"));
  expect_refused(r, {dir.file("samples"), "--in", "folder"}, dir.file("c.jsonl"));
}

TEST(HostileValidation, TrainBaselineRefusesZeroOrNegativeEpochs) {
  TempDir dir;
  test::write_file(dir.file("s.jsonl"), good_samples());
  for (const char* epochs : {"0", "-1"}) {
    const auto r = run("train-baseline --train " + dir.file("s.jsonl") + " --heldout " + dir.file("s.jsonl") +
                       " --epochs " + epochs + " --out " + dir.file("net.json"));
    expect_refused(r, {"--epochs"}, dir.file("net.json"));
  }
}

}  // namespace
}  // namespace trajfuse::hostile
