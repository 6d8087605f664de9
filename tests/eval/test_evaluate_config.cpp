// configs/eval.yaml and the defaults in eval/eval_config.hpp agree; bad
// configs are errors naming file, line and key.
#include <gtest/gtest.h>

#include "eval/eval_config.hpp"
#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "tests/support/test_support.hpp"

namespace trajfuse {
namespace {

TEST(EvalConfig, ShippedFileEqualsTheBuiltInDefaults) {
  const EvalConfig file = load_eval_config(test::source_dir() + "/configs/eval.yaml");
  EXPECT_EQ(dump_json(eval_config_to_json(file)), dump_json(eval_config_to_json(EvalConfig{})));
}

TEST(EvalConfig, RegimeDefaultsEqualRegimeConfigDefaults) {
  const RegimeConfig file = load_regime_config(test::source_dir() + "/configs/eval.yaml");
  const RegimeConfig def;
  EXPECT_EQ(file.stationary_speed, def.stationary_speed);
  EXPECT_EQ(file.min_heading_step, def.min_heading_step);
  EXPECT_EQ(file.turn_threshold, def.turn_threshold);
  EXPECT_EQ(file.accel_threshold, def.accel_threshold);
}

TEST(EvalConfig, ValuesAreRead) {
  const EvalConfig c = eval_config_from_yaml(
      "regime:\n  turn_threshold: 0.3\nmetrics:\n  top_k: [1, 3, 10]\n  miss_threshold: 1.5\n"
      "bootstrap:\n  seed: 7\n  resamples: 50\n",
      "test.yaml");
  EXPECT_EQ(c.regime.turn_threshold, 0.3);
  EXPECT_EQ(c.top_k, (std::vector<int>{1, 3, 10}));
  EXPECT_EQ(c.miss_threshold, 1.5);
  EXPECT_EQ(c.bootstrap_seed, 7u);
  EXPECT_EQ(c.bootstrap_resamples, 50);
}

TEST(EvalConfig, UnknownKeyNamesFileLineAndPath) {
  try {
    eval_config_from_yaml("metrics:\n  top_k: [1]\n  mis_threshold: 2\n", "eval.yaml");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("eval.yaml:3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("metrics.mis_threshold"), std::string::npos) << e.what();
  }
}

TEST(EvalConfig, OutOfRangeValuesAreRejected) {
  EXPECT_THROW(eval_config_from_yaml("bootstrap:\n  confidence: 1.5\n", "x"), InputError);
  EXPECT_THROW(eval_config_from_yaml("metrics:\n  top_k: [0]\n", "x"), InputError);
  EXPECT_THROW(eval_config_from_yaml("metrics:\n  miss_threshold: -1\n", "x"), InputError);
  EXPECT_THROW(eval_config_from_yaml("bootstrap:\n  seed: -3\n", "x"), InputError);
  EXPECT_THROW(eval_config_from_yaml("report:\n  cdf_max_points: 1\n", "x"), InputError);
}

}  // namespace
}  // namespace trajfuse
