#pragma once
// The outputs of `trajfuse stress` (docs/stress.md): stress.json
// (trajfuse.stress/1), stress.md, a self-contained stress.html and
// figures/stress_<family>.svg (collision rate against difficulty, one line
// per variant with its Wilson band, the 50 % line the critical difficulty
// is read at). Deterministic: no times, no host.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "studies/stress_config.hpp"
#include "studies/stress_runner.hpp"

namespace trajfuse::sim {

nlohmann::ordered_json stress_json(const StressConfig& c, const StressResult& r, const nlohmann::ordered_json& provenance);

// The figure of one family.
std::string stress_figure(const StressFamilyResult& f, const std::vector<std::string>& variants, double confidence);

// A few lines for stdout: each family's critical difficulty per variant.
std::string stress_summary_text(const StressResult& r);

// Writes stress.json, stress.md, stress.html and the figures into `dir`,
// each atomically; returns their paths relative to `dir`.
std::vector<std::string> write_stress_report(const std::string& dir, const StressConfig& c, const StressResult& r,
                                             const nlohmann::ordered_json& provenance);

}  // namespace trajfuse::sim
