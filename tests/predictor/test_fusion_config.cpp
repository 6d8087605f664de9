// configs/fusion.yaml states the defaults defined in FusionConfig; bad keys and values are errors.
#include <gtest/gtest.h>

#include "predictor/errors.hpp"
#include "predictor/fusion_config.hpp"
#include "predictor/json_io.hpp"
#include "tests/support/test_support.hpp"

namespace trajfuse {
namespace {

// The shipped file is the extended variant with every value at its built-in
// default, except those that older files must keep reading as off (the
// follow candidate, the sharp turns, the baseline's modes, the extended
// objective terms and the held-out share: absent in them); the
// built-in `variant` stays paper (a config without the key, such as the numpy
// reference test's, is method.md), and `variant: paper` in the file is
// exactly the built-in paper config.
TEST(FusionConfig, ShippedFileIsTheExtendedVariantWithTheDefaultsInCode) {
  const FusionConfig file = load_fusion_config(test::source_dir() + "/configs/fusion.yaml");
  FusionConfig expected;
  expected.variant = FusionVariant::kExtended;
  expected.extended.follow.enabled = true;
  expected.extended.sharp_turns.enabled = true;
  expected.extended.baseline_modes.enabled = true;
  expected.extended.l_guard = 0.25;
  expected.extended.smooth_l1_beta = 0.1;
  expected.extended.heldout_fit = 0.75;
  EXPECT_EQ(dump_json(fusion_config_to_json(file)), dump_json(fusion_config_to_json(expected)));
  const std::string text = read_text_file(test::source_dir() + "/configs/fusion.yaml");
  const std::size_t at = text.find("variant: extended\n");
  ASSERT_NE(at, std::string::npos);
  std::string paper = text;
  paper.replace(at, 17, "variant: paper");
  EXPECT_EQ(dump_json(fusion_config_to_json(fusion_config_from_yaml(paper, "paper.yaml"))),
            dump_json(fusion_config_to_json(FusionConfig{})));
}

// extended.objective.l_guard replaces objective.l_guard in the extended
// variant's training only; the paper keeps objective.l_guard.
TEST(FusionConfig, ExtendedGuardWeightOverridesOnlyTheExtendedObjective) {
  const std::string text = "variant: extended\nextended:\n  objective:\n    l_guard: 0.25\nobjective:\n  l_guard: 0.5\n";
  const FusionConfig ext = fusion_config_from_yaml(text, "f.yaml");
  EXPECT_EQ(ext.training_objective().l_guard, 0.25);
  EXPECT_EQ(ext.objective.l_guard, 0.5);
  std::string paper_text = text;
  paper_text.replace(paper_text.find("extended\n"), 9, "paper\n");
  const FusionConfig paper = fusion_config_from_yaml(paper_text, "f.yaml");
  EXPECT_EQ(paper.training_objective().l_guard, 0.5);
  // Round trip, and absent when unset (format-2 checkpoints unchanged).
  const std::string json = dump_json(fusion_config_to_json(ext));
  EXPECT_NE(json.find("\"objective\":{\"l_guard\":0.25}"), std::string::npos);
  EXPECT_EQ(dump_json(fusion_config_to_json(fusion_config_from_yaml(json, "x"))), json);
  FusionConfig plain;
  plain.variant = FusionVariant::kExtended;
  EXPECT_EQ(dump_json(fusion_config_to_json(plain)).find("\"objective\":{\"l_guard\""), std::string::npos);
  EXPECT_EQ(plain.training_objective().l_guard, 1.0);
  try {
    fusion_config_from_yaml("variant: extended\nextended:\n  objective:\n    l_guard: -1\n", "g.yaml");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("g.yaml:4"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("extended.objective.l_guard"), std::string::npos) << e.what();
  }
  EXPECT_THROW(fusion_config_from_yaml("variant: extended\nextended:\n  objective:\n    l_ce: 1\n", "g.yaml"),
               InputError);
}

TEST(FusionConfig, DefaultsAreThoseOfMethodSections7And8) {
  const FusionConfig c;
  EXPECT_EQ(c.hidden, (std::vector<int>{128, 128}));
  EXPECT_EQ(c.objective.l_ce, 0.1);
  EXPECT_EQ(c.objective.l_base, 0.05);
  EXPECT_EQ(c.objective.l_guard, 1.0);
  EXPECT_EQ(c.objective.guard_margin, 0.05);
  EXPECT_EQ(c.objective.smooth_l1_beta, 1.0);
  EXPECT_EQ(c.adam.learning_rate, 1e-3);
  EXPECT_EQ(c.adam.beta1, 0.9);
  EXPECT_EQ(c.adam.beta2, 0.999);
  EXPECT_EQ(c.adam.eps, 1e-8);
  EXPECT_EQ(c.batch_size, 512);
  EXPECT_EQ(c.epochs, 40);
  EXPECT_EQ(c.seed, 0);
  EXPECT_EQ(c.std_floor, 1e-6);
  EXPECT_EQ(c.frame, FeatureFrame::kHeading);
}

TEST(FusionConfig, ResolvedJsonReadsBackAsTheSameConfig) {
  FusionConfig c;
  c.frame = FeatureFrame::kTranslate;
  c.hidden = {7, 3, 5};
  c.objective.guard_margin = 0.125;
  c.threads = 1;
  const std::string text = dump_json(fusion_config_to_json(c));
  EXPECT_EQ(dump_json(fusion_config_to_json(fusion_config_from_yaml(text, "x"))), text);
}

TEST(FusionConfig, UnknownKeyNamesFileLineAndPath) {
  try {
    fusion_config_from_yaml("objective:\n  l_ce: 0.1\n  l_cee: 0.2\n", "f.yaml");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "f.yaml:3: unknown key 'objective.l_cee'");
  }
}

TEST(FusionConfig, InvalidValuesAreRejected) {
  EXPECT_THROW(fusion_config_from_yaml("features:\n  frame: ego\n", "f"), InputError);
  EXPECT_THROW(fusion_config_from_yaml("network:\n  hidden: []\n", "f"), InputError);
  EXPECT_THROW(fusion_config_from_yaml("training:\n  batch_size: 0\n", "f"), InputError);
  EXPECT_THROW(fusion_config_from_yaml("training:\n  adam:\n    beta1: 1.0\n", "f"), InputError);
  EXPECT_THROW(fusion_config_from_yaml("objective:\n  l_ce: -1\n", "f"), InputError);
}

}  // namespace
}  // namespace trajfuse
