#pragma once
// The `windows` section of a YAML config (configs/sim.yaml, configs/import.yaml),
// read in one place for every command that builds samples.
#include "formats/windows.hpp"
#include "predictor/config_reader.hpp"

namespace trajfuse {

// Reads dt, history, horizon, stride, neighbors.{radius, history} and
// regime.{...} into `w` (absent keys keep their values) and finishes `m`, so
// unknown keys are errors naming their path.
void read_window_config(YamlMap& m, WindowConfig& w);

}  // namespace trajfuse
