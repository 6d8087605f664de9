// Prediction files (JSONL): baseline predictions as read by train-fusion and
// fuse (read_predictions) and evaluate (read_prediction_set), and fused
// records as read by evaluate (read_fused_set).
#include "eval/evaluation_input.hpp"
#include "predictor/sample.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace trajfuse;
  const std::string path = fuzz::write_input("predictions.jsonl", fuzz::as_text(data, size));
  fuzz::expect_contract("read_predictions", [&] { (void)read_predictions(path); });
  fuzz::expect_contract("read_prediction_set", [&] { (void)read_prediction_set("baseline", path); });
  fuzz::expect_contract("read_fused_set", [&] { (void)read_fused_set(path); });
  return 0;
}
