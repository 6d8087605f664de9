// Checkpoints: exact round trip, and every kind of damage is an InputError.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "predictor/checkpoint.hpp"
#include "predictor/errors.hpp"
#include "tests/predictor/test_fusion_fixture.hpp"
#include "tests/support/test_support.hpp"

namespace trajfuse {
namespace {

const FusionModel& model() {
  static const FusionModel m = test::small_trained_model();
  return m;
}

std::string error_of(const std::string& text) {
  try {
    checkpoint_from_text(text, "ck.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Replaces the first `from` after `anchor` and re-signs the document, to test
// the consistency checks behind the checksum.
std::string edit_and_resign(std::string text, const std::string& anchor, const std::string& from,
                            const std::string& to) {
  const std::size_t at = text.find(from, text.find(anchor));
  EXPECT_NE(at, std::string::npos);
  text.replace(at, from.size(), to);
  const std::size_t sum = text.rfind(",\"checksum\":\"");
  return text.substr(0, sum) + ",\"checksum\":\"fnv1a64:" + fnv1a64_hex(text.substr(0, sum)) + "\"}\n";
}

TEST(Fnv1a64, MatchesPublishedTestVectors) {
  EXPECT_EQ(fnv1a64_hex(""), "cbf29ce484222325");
  EXPECT_EQ(fnv1a64_hex("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(fnv1a64_hex("foobar"), "85944171f73967e8");
}

TEST(Checkpoint, RoundTripIsExact) {
  const std::string text = checkpoint_to_text(model());
  const FusionModel back = checkpoint_from_text(text, "ck.json");
  EXPECT_EQ(checkpoint_to_text(back), text);
  for (int t = 0; t < model().network.num_tensors(); ++t) {
    EXPECT_TRUE((back.network.tensor(t) == model().network.tensor(t)).all()) << t;
  }
  EXPECT_EQ(back.stats.mean, model().stats.mean);
  EXPECT_EQ(back.stats.std, model().stats.std);
  EXPECT_EQ(back.training.best_epoch, model().training.best_epoch);
  EXPECT_EQ(back.training.heldout_ade, model().training.heldout_ade);
}

TEST(Checkpoint, HasFormatConfigStatsLayersAndTrainingSummary) {
  const nlohmann::json j = nlohmann::json::parse(checkpoint_to_text(model()));
  EXPECT_EQ(j["format"], "trajfuse.fusion-checkpoint/1");
  EXPECT_EQ(j["features"]["length"], 99);
  EXPECT_EQ(j["features"]["mean"].size(), 99u);
  EXPECT_EQ(j["network"]["layers"].size(), 3u);
  EXPECT_EQ(j["network"]["layers"][1]["in"], 16);
  EXPECT_EQ(j["network"]["layers"][1]["weight"].size(), 8u);
  EXPECT_EQ(j["network"]["layers"][1]["weight"][0].size(), 16u);
  EXPECT_EQ(j["training"]["history"].size(), 3u);
  EXPECT_EQ(j["config"]["fusion"]["network"]["hidden"], nlohmann::json({16, 8}));
}

TEST(Checkpoint, TruncatedDocumentIsAnError) {
  const std::string text = checkpoint_to_text(model());
  EXPECT_NE(error_of(text.substr(0, text.size() / 2)).find("not a complete JSON document"), std::string::npos);
}

TEST(Checkpoint, EditedWeightFailsTheChecksum) {
  std::string text = checkpoint_to_text(model());
  // A mantissa digit 2..8 of the first weight, moved up by one: still valid JSON.
  const std::size_t at = text.find_first_of("2345678", text.find("\"weight\":[[") + 13);
  text[at] = static_cast<char>(text[at] + 1);
  EXPECT_NE(error_of(text).find("checksum mismatch"), std::string::npos) << error_of(text);
}

TEST(Checkpoint, UnknownFormatVersionIsAnError) {
  // Format 2 is the extended variant (docs/checkpoint.md); 9 is unknown.
  const std::string text = edit_and_resign(checkpoint_to_text(model()), "\"format\"", "/1\"", "/9\"");
  EXPECT_NE(error_of(text).find("this build reads 'trajfuse.fusion-checkpoint/1'"), std::string::npos);
}

// A model that cannot be written (training left a non-finite number in it)
// is an error naming the file and the number's place, and writes nothing.
TEST(Checkpoint, ANonFiniteNumberIsNamedWithTheFileAndItsPlaceAndNothingIsWritten) {
  FusionModel m = test::small_trained_model();
  m.stats.mean[3] = std::nan("");
  m.network.layer(1).bias[2] = std::numeric_limits<double>::infinity();
  test::TempDir dir;
  const std::string path = dir.file("m.json");
  try {
    save_checkpoint(path, m);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ": cannot write a non-finite number to JSON (at 'features.mean[3]')");
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  m.stats.mean[3] = 0.0;
  try {
    save_checkpoint(path, m);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("(at 'network.layers[1].bias[2]')"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(Checkpoint, LayerShapeDisagreeingWithTheConfigIsAnError) {
  const std::string text =
      edit_and_resign(checkpoint_to_text(model()), "\"hidden\":[16,8]", "[16,8]", "[16,9]");
  EXPECT_NE(error_of(text).find("network.layers[1]"), std::string::npos) << error_of(text);
}

TEST(Checkpoint, ShortStatisticsAreAnError) {
  std::string text = checkpoint_to_text(model());
  const std::size_t mean = text.find("\"mean\":[");
  const std::size_t comma = text.find(',', mean);
  text.erase(mean + 8, comma - mean - 7);  // drop the first mean entry
  const std::size_t sum = text.rfind(",\"checksum\":\"");
  text = text.substr(0, sum) + ",\"checksum\":\"fnv1a64:" + fnv1a64_hex(text.substr(0, sum)) + "\"}\n";
  EXPECT_NE(error_of(text).find("features.mean' has 98 numbers, expected 99"), std::string::npos)
      << error_of(text);
}

TEST(Checkpoint, UnknownConfigKeyIsAnError) {
  const std::string text = edit_and_resign(checkpoint_to_text(model()), "\"objective\"", "\"l_ce\"", "\"l_cee\"");
  EXPECT_NE(error_of(text).find("unknown key 'objective.l_cee'"), std::string::npos) << error_of(text);
}

}  // namespace
}  // namespace trajfuse
