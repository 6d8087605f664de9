#pragma once
// Picks a baseline predictor by name (style.md: a new baseline is one file
// and one line in baseline_registry.cpp).
#include <memory>
#include <string>
#include <vector>

#include "predictor/baseline_external.hpp"
#include "predictor/predictor.hpp"

namespace trajfuse {

// What the baselines need besides their name; read from configs/baselines.yaml.
struct BaselineOptions {
  std::string file;        // `file`: predictions JSONL
  std::string checkpoint;  // `context_net`: trained checkpoint JSON
  ExternalPredictorOptions external;  // `external`: command and timeouts
};

BaselineOptions load_baseline_options(const std::string& path);
nlohmann::ordered_json baseline_options_to_json(const BaselineOptions& o);

// InputError naming the known predictors for an unknown name.
std::unique_ptr<Predictor> make_predictor(const std::string& name, const BaselineOptions& options);
std::vector<std::string> predictor_names();

}  // namespace trajfuse
