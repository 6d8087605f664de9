#pragma once
// A predictor in another process, spoken to over JSON lines (docs/external_predictor.md):
// one request per tick with all agents, one response with every agent's modes.
#include <memory>
#include <string>

#include "predictor/predictor.hpp"
#include "predictor/subprocess.hpp"

namespace trajfuse {

struct ExternalPredictorOptions {
  std::string command;           // run through /bin/sh -c
  double timeout_s = 5.0;        // per response
  double startup_timeout_s = 20.0;  // for the handshake
  double dt = 0.5;
  int history = 8;
};

class ExternalPredictor final : public Predictor {
 public:
  // Starts the process and performs the handshake; RuntimeFailure naming the
  // command when it does not answer as the protocol says.
  explicit ExternalPredictor(ExternalPredictorOptions options);
  std::string name() const override { return "external"; }
  void predict(std::span<const Sample> agents, int horizon, std::vector<Prediction>& out) override;

 private:
  [[noreturn]] void fail(const std::string& what);
  ExternalPredictorOptions options_;
  std::unique_ptr<LineProcess> process_;
  long tick_ = 0;
};

inline constexpr const char* kExternalProtocol = "trajfuse.external/1";

}  // namespace trajfuse
