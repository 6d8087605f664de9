#pragma once
// A tiny study for the `trajfuse run` and `trajfuse regress` tests: one or two
// families, three seeds, a few seconds each, one training epoch, so that the
// whole pipeline runs for real in seconds.
#include <string>

#include "tests/support/sim_test_support.hpp"

namespace trajfuse::sim::test {

// The `study` mapping (run config keys), indented by `indent` spaces.
inline std::string tiny_study_yaml(const std::string& families, int indent = 0,
                                   const std::string& baseline_config = "") {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  const std::string cfg = source_dir() + "/configs/";
  return pad + "families: [" + families + "]\n" + pad + "scenarios_dir: " + source_dir() + "/scenarios\n" + pad +
         "seeds: {train: [1], heldout: [2], eval: [3]}\n" + pad + "duration: 10\n" + pad + "jobs: 2\n" + pad +
         "baseline: {config: " + (baseline_config.empty() ? cfg + "context_net.yaml" : baseline_config) +
         ", epochs: 1}\n" + pad + "fusion: {config: " + cfg + "fusion.yaml, epochs: 2}\n" + pad +
         "evaluation: {config: " + cfg + "eval.yaml}\n" + pad + "closed_loop: {enabled: false}\n";
}

// `trajfuse <args>` with the tests' shared scenario cache.
inline CommandResult run_with_cache(const std::string& args) {
  return run_command("TRAJFUSE_CACHE_DIR=" + test_cache_dir() + " " + cli_path() + " " + args);
}

}  // namespace trajfuse::sim::test
