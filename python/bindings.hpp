#pragma once
// One function a part of the module (module.cpp calls them in order), plus the
// config conversion every part shares.
#include <pybind11/pybind11.h>

#include "predictor/predictor_config.hpp"

namespace trajfuse::python {

namespace py = pybind11;

// None -> defaults; a trajfuse.PredictorConfig; or a dict in configs/predictor.yaml's
// nesting, parsed by the same reader as the YAML files (same key checks, same errors).
PredictorConfig config_from_object(const py::handle& config);

void bind_config(py::module_& m);
void bind_candidates(py::module_& m);
void bind_fusion(py::module_& m);
void bind_predictor(py::module_& m);

}  // namespace trajfuse::python
