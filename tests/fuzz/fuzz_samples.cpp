// Samples files (JSONL), as read by predict, train-* and fuse (read_samples)
// and by evaluate (read_eval_samples): every byte string must be either read
// or refused with an InputError.
#include "eval/evaluation_input.hpp"
#include "predictor/sample.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace trajfuse;
  const std::string path = fuzz::write_input("samples.jsonl", fuzz::as_text(data, size));
  fuzz::expect_contract("read_samples", [&] { (void)read_samples(path); });
  fuzz::expect_contract("read_eval_samples", [&] { (void)read_eval_samples(path); });
  return 0;
}
