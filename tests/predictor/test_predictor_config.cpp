#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <functional>
#include <string>

#include "predictor/errors.hpp"
#include "predictor/predictor_config.hpp"
#include "tests/support/test_support.hpp"

namespace trajfuse {
namespace {

const std::string kFile = test::source_dir() + "/configs/predictor.yaml";

// Every key path of a JSON object tree, for comparing structures.
void collect_json_keys(const nlohmann::ordered_json& j, const std::string& prefix, std::set<std::string>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string path = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it.value().is_object()) {
      collect_json_keys(it.value(), path, out);
    } else {
      out.insert(path);
    }
  }
}
void collect_yaml_keys(const YAML::Node& n, const std::string& prefix, std::set<std::string>& out) {
  for (const auto& kv : n) {
    const std::string path = prefix.empty() ? kv.first.as<std::string>() : prefix + "." + kv.first.as<std::string>();
    if (kv.second.IsMap()) {
      collect_yaml_keys(kv.second, path, out);
    } else {
      out.insert(path);
    }
  }
}

TEST(PredictorConfig, ShippedFileEqualsTheDefaultsInCode) {
  const PredictorConfig from_file = load_predictor_config(kFile);
  EXPECT_EQ(predictor_config_to_json(from_file), predictor_config_to_json(PredictorConfig{}));
}

TEST(PredictorConfig, ShippedFileStatesEveryKey) {
  std::set<std::string> in_code, in_file;
  collect_json_keys(predictor_config_to_json(PredictorConfig{}), "", in_code);
  collect_yaml_keys(YAML::LoadFile(kFile), "", in_file);
  EXPECT_EQ(in_code, in_file);
}

TEST(PredictorConfig, DefaultsAreMethodMdValues) {
  const PredictorConfig c;
  EXPECT_EQ(c.dt, 0.5);
  EXPECT_EQ(c.history, 8);
  EXPECT_EQ(c.horizon, 6);
  EXPECT_EQ(c.min_heading_step, 0.10);
  EXPECT_EQ(c.v_max, 40.0);
  EXPECT_EQ(c.a_min, -8.0);
  EXPECT_EQ(c.a_max, 4.0);
  EXPECT_EQ(c.omega_max, 1.0);
  EXPECT_EQ(c.p0[2], 3.141592653589793);
  EXPECT_EQ(c.q[2], 0.0225);
  EXPECT_EQ(c.r[3], 2.25);
  EXPECT_EQ(c.control_window, 3);
  EXPECT_EQ(c.accel_min, 1.5);
  EXPECT_EQ(c.decel_max, -2.0);
  EXPECT_EQ(c.left_min, 0.18);
  EXPECT_EQ(c.right_max, -0.18);
  EXPECT_EQ(c.turn_omega_scale, 0.08);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PredictorConfig, UnknownKeyIsAnErrorNamingTheKeyPathAndLine) {
  const std::string msg = error_of([] {
    predictor_config_from_yaml("ekf:\n  q: [1, 1, 1, 1]\n  qq: 3\n", "my.yaml");
  });
  EXPECT_NE(msg.find("my.yaml:3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("ekf.qq"), std::string::npos) << msg;
  const std::string top = error_of([] { predictor_config_from_yaml("sampel:\n  dt: 0.5\n", "x.yaml"); });
  EXPECT_NE(top.find("'sampel'"), std::string::npos) << top;
}

TEST(PredictorConfig, MistypedValuesAreErrorsNamingTheKey) {
  EXPECT_NE(error_of([] { predictor_config_from_yaml("sample:\n  dt: fast\n", "a.yaml"); }).find("sample.dt"),
            std::string::npos);
  EXPECT_NE(error_of([] { predictor_config_from_yaml("ekf:\n  r: [1, 2, 3]\n", "a.yaml"); }).find("ekf.r"),
            std::string::npos);
  EXPECT_NE(error_of([] { predictor_config_from_yaml("sample:\n  history: 8.5\n", "a.yaml"); }).find("sample.history"),
            std::string::npos);
  EXPECT_NE(error_of([] { predictor_config_from_yaml("modes: 3\n", "a.yaml"); }).find("modes"), std::string::npos);
}

TEST(PredictorConfig, OutOfRangeValuesAreRejected) {
  EXPECT_NE(error_of([] { predictor_config_from_yaml("sample:\n  history: 2\n", "a.yaml"); }).find("sample.history"),
            std::string::npos);
  EXPECT_NE(error_of([] { predictor_config_from_yaml("modes:\n  control_window: 8\n", "a.yaml"); })
                .find("modes.control_window"),
            std::string::npos);
  EXPECT_NE(error_of([] { predictor_config_from_yaml("sample:\n  dt: -1\n", "a.yaml"); }).find("sample.dt"),
            std::string::npos);
}

TEST(PredictorConfig, MissingKeysKeepDefaultsAndGivenOnesOverride) {
  const PredictorConfig c = predictor_config_from_yaml("sample:\n  horizon: 12\n", "a.yaml");
  EXPECT_EQ(c.horizon, 12);
  EXPECT_EQ(c.history, 8);
}

TEST(PredictorConfig, MissingFileAndMalformedYamlAreInputErrors) {
  EXPECT_THROW(load_predictor_config("/nonexistent/predictor.yaml"), InputError);
  EXPECT_NE(error_of([] { predictor_config_from_yaml("sample: [1, 2\n", "bad.yaml"); }).find("bad.yaml"),
            std::string::npos);
}

}  // namespace
}  // namespace trajfuse
