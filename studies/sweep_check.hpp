#pragma once
// Checks of a sweep that need the scenario files, made before any job runs
// (docs/sweeps.md, "Limits"): a parameter key the scenario reader does not
// know, or a value it refuses, would otherwise fail in every job and end the
// sweep with exit 3 after all of them ran.
#include "studies/sweep_grid.hpp"

namespace trajfuse::sim {

// Reads every scenario of the grid with each parameter value applied (as the
// job's `simulate --set` would). Throws InputError naming the sweep file, the
// line of the parameter and the scenario.
void check_sweep_parameters(const SweepConfig& config);

}  // namespace trajfuse::sim
