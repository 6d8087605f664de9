#include <gtest/gtest.h>

#include <chrono>
#include <functional>

#include "predictor/baseline_cv.hpp"
#include "predictor/baseline_external.hpp"
#include "predictor/baseline_file.hpp"
#include "predictor/baseline_registry.hpp"
#include "predictor/errors.hpp"
#include "tests/support/test_support.hpp"

namespace trajfuse {
namespace {

Sample make_sample(const std::string& id, std::vector<Point2> history) {
  Sample s;
  s.id = id;
  s.scene = "scene";
  s.history = std::move(history);
  return s;
}

template <class E>
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ConstantVelocityPredictor, ExtrapolatesTheLastStep) {
  ConstantVelocityPredictor cv;
  const std::vector<Sample> agents = {make_sample("a", {{0, 0}, {1, 1}, {3, 2}})};
  std::vector<Prediction> out;
  cv.predict(agents, 4, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].id, "a");
  ASSERT_EQ(out[0].modes.size(), 1u);
  EXPECT_EQ(out[0].probs, std::vector<double>{1.0});
  for (int t = 0; t < 4; ++t) {
    EXPECT_DOUBLE_EQ(out[0].modes[0](t, 0), 3.0 + 2.0 * (t + 1));
    EXPECT_DOUBLE_EQ(out[0].modes[0](t, 1), 2.0 + 1.0 * (t + 1));
  }
}

TEST(ConstantVelocityPredictor, SinglePointStandsStill) {
  ConstantVelocityPredictor cv;
  const std::vector<Sample> agents = {make_sample("a", {{4, 5}})};
  std::vector<Prediction> out;
  cv.predict(agents, 3, out);
  for (int t = 0; t < 3; ++t) {
    EXPECT_EQ(out[0].modes[0](t, 0), 4.0);
    EXPECT_EQ(out[0].modes[0](t, 1), 5.0);
  }
}

TEST(FilePredictor, ServesPredictionsByIdAndListsMissingOnes) {
  test::TempDir dir;
  test::write_file(dir.file("p.jsonl"),
                   R"({"id": "a", "modes": [[[1,0],[2,0]], [[0,1],[0,2]]], "probs": [0.3, 0.7]})" "\n"
                   R"({"id": "b", "modes": [[[5,5],[6,6]]]})" "\n");
  FilePredictor fp(dir.file("p.jsonl"));
  std::vector<Prediction> out;
  const std::vector<Sample> ab = {make_sample("b", {{0, 0}}), make_sample("a", {{0, 0}})};
  fp.predict(ab, 2, out);
  EXPECT_EQ(out[0].id, "b");
  EXPECT_EQ(out[1].id, "a");
  EXPECT_EQ(out[1].most_probable()(1, 1), 2.0);  // the 0.7 mode
  const std::vector<Sample> missing = {make_sample("a", {{0, 0}}), make_sample("x", {{0, 0}}),
                                       make_sample("y", {{0, 0}})};
  const std::string msg = error_of<InputError>([&] { fp.predict(missing, 2, out); });
  EXPECT_NE(msg.find("2 sample id(s): 'x', 'y'"), std::string::npos) << msg;
}

TEST(FilePredictor, DuplicateIdsAreAnErrorListingThem) {
  test::TempDir dir;
  std::string text;
  for (int i = 0; i < 8; ++i) text += R"({"id": "d", "modes": [[[1,0]]]})" "\n";
  test::write_file(dir.file("p.jsonl"), text);
  // The shared reader refuses the first repeat, naming both lines.
  const std::string msg = error_of<InputError>([&] { FilePredictor fp(dir.file("p.jsonl")); });
  EXPECT_NE(msg.find(dir.file("p.jsonl") + ":2: field 'id': 'd' appears again (first at line 1)"), std::string::npos)
      << msg;
}

TEST(FilePredictor, MalformedRecordNamesFileAndLine) {
  test::TempDir dir;
  test::write_file(dir.file("p.jsonl"), R"({"id": "a", "modes": [[[1,0]]]})" "\n" R"({"id": "b"})" "\n");
  const std::string msg = error_of<InputError>([&] { FilePredictor fp(dir.file("p.jsonl")); });
  EXPECT_NE(msg.find("p.jsonl:2: missing field 'modes'"), std::string::npos) << msg;
}

TEST(BaselineRegistry, UnknownNameListsTheKnownOnes) {
  const std::string msg = error_of<InputError>([] { make_predictor("magic", BaselineOptions{}); });
  EXPECT_NE(msg.find("unknown predictor 'magic'"), std::string::npos);
  EXPECT_NE(msg.find("cv"), std::string::npos);
  EXPECT_EQ(make_predictor("cv", BaselineOptions{})->name(), "cv");
}

TEST(BaselineRegistry, ShippedConfigParsesAndRejectsUnknownKeys) {
  const BaselineOptions o = load_baseline_options(test::source_dir() + "/configs/baselines.yaml");
  const BaselineOptions defaults;
  EXPECT_EQ(baseline_options_to_json(o), baseline_options_to_json(defaults));
  test::TempDir dir;
  test::write_file(dir.file("b.yaml"), "external:\n  timeout: 3\n");
  const std::string msg = error_of<InputError>([&] { load_baseline_options(dir.file("b.yaml")); });
  EXPECT_NE(msg.find("external.timeout"), std::string::npos) << msg;
}

ExternalPredictorOptions external(const std::string& command, double timeout_s = 5.0) {
  ExternalPredictorOptions o;
  o.command = command;
  o.timeout_s = timeout_s;
  o.startup_timeout_s = timeout_s;
  return o;
}

TEST(ExternalPredictor, TalksToTheStandardLibraryExample) {
  ExternalPredictor p(external("/usr/bin/python3 " + test::source_dir() + "/examples/external_predictor.py"));
  const std::vector<Sample> agents = {make_sample("a", {{0, 0}, {2, 0}}), make_sample("b", {{5, 5}, {5, 6}})};
  std::vector<Prediction> out;
  for (int tick = 0; tick < 3; ++tick) {
    p.predict(agents, 6, out);
    ASSERT_EQ(out.size(), 2u);
    EXPECT_EQ(out[0].id, "a");
    EXPECT_EQ(out[1].id, "b");
    ASSERT_EQ(out[0].modes.size(), 2u);
    // The example's first mode is constant velocity, probability 0.8.
    EXPECT_DOUBLE_EQ(out[0].most_probable()(5, 0), 2.0 + 2.0 * 6);
    EXPECT_DOUBLE_EQ(out[1].most_probable()(5, 1), 6.0 + 1.0 * 6);
    EXPECT_DOUBLE_EQ(out[0].modes[1](0, 0), 2.0 + 0.7 * 2.0);
  }
}

// A shell predictor that answers the handshake and then misbehaves.
const char* kHello = R"(read l; echo '{"protocol": "trajfuse.external/1"}'; )";

TEST(ExternalPredictor, CrashIsARuntimeFailureNamingTheCommand) {
  const std::string cmd = std::string(kHello) + "read l; exit 3";
  ExternalPredictor p(external(cmd));
  std::vector<Prediction> out;
  const std::vector<Sample> agents = {make_sample("a", {{0, 0}, {1, 0}})};
  const std::string msg = error_of<RuntimeFailure>([&] { p.predict(agents, 6, out); });
  EXPECT_NE(msg.find("exit status 3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("exit 3'"), std::string::npos) << msg;  // the command is named
  EXPECT_NE(msg.find("tick 1"), std::string::npos) << msg;
}

TEST(ExternalPredictor, HangIsKilledAfterTheTimeout) {
  const std::string cmd = std::string(kHello) + "sleep 30";
  ExternalPredictor p(external(cmd, 0.3));
  std::vector<Prediction> out;
  const std::vector<Sample> agents = {make_sample("a", {{0, 0}, {1, 0}})};
  const auto start = std::chrono::steady_clock::now();
  const std::string msg = error_of<RuntimeFailure>([&] { p.predict(agents, 6, out); });
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_NE(msg.find("did not answer within"), std::string::npos) << msg;
  EXPECT_LT(elapsed, 3.0);
}

TEST(ExternalPredictor, GarbageAndMissingAgentsAreRuntimeFailures) {
  {
    ExternalPredictor p(external(std::string(kHello) + "read l; echo 'not json at all'; sleep 1"));
    std::vector<Prediction> out;
    const std::vector<Sample> agents = {make_sample("a", {{0, 0}, {1, 0}})};
    const std::string msg = error_of<RuntimeFailure>([&] { p.predict(agents, 6, out); });
    EXPECT_NE(msg.find("answered garbage"), std::string::npos) << msg;
  }
  {
    ExternalPredictor p(external(std::string(kHello) + R"(read l; echo '{"predictions": []}'; sleep 1)"));
    std::vector<Prediction> out;
    const std::vector<Sample> agents = {make_sample("a", {{0, 0}, {1, 0}})};
    const std::string msg = error_of<RuntimeFailure>([&] { p.predict(agents, 6, out); });
    EXPECT_NE(msg.find("no prediction for agent 'a'"), std::string::npos) << msg;
  }
}

TEST(ExternalPredictor, WrongHandshakeIsARuntimeFailure) {
  const std::string msg = error_of<RuntimeFailure>([] { ExternalPredictor p(external("read l; echo '{}'; sleep 1")); });
  EXPECT_NE(msg.find("does not speak trajfuse.external/1"), std::string::npos) << msg;
  const std::string gone = error_of<RuntimeFailure>([] { ExternalPredictor p(external("exit 0")); });
  EXPECT_NE(gone.find("handshake"), std::string::npos) << gone;
}

}  // namespace
}  // namespace trajfuse
