// Both checkpoint readers: the fusion checkpoint (load_checkpoint) and the
// context_net baseline (load_context_net). The first byte picks the reader,
// so one corpus holds seeds of both.
#include "predictor/checkpoint.hpp"
#include "predictor/context_net.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace trajfuse;
  if (size == 0) return 0;
  const std::string path = fuzz::write_input("checkpoint.json", fuzz::as_text(data + 1, size - 1));
  if (data[0] % 2 == 0) {
    fuzz::expect_contract("load_checkpoint", [&] { (void)load_checkpoint(path); });
  } else {
    fuzz::expect_contract("load_context_net", [&] { (void)load_context_net(path); });
  }
  return 0;
}
