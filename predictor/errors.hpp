#pragma once
// Error kinds that carry their exit code (docs/architecture.md, "Command line").
// Libraries throw these with full context; only the CLI prints and exits.
#include <stdexcept>
#include <string>

namespace trajfuse {

enum class ExitCode : int { kOk = 0, kGateFailed = 1, kBadInput = 2, kRuntime = 3 };

// Bad usage or bad input: malformed files, NaN, unknown config keys. Exit 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Something failed while running on valid input: SUMO, a predictor process. Exit 3.
class RuntimeFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace trajfuse
