// trajfuse.PredictorConfig: the method's constants (configs/predictor.yaml),
// from a YAML file, YAML text or a dict, and back to a dict.
#include <string>

#include "predictor/json_io.hpp"
#include "python/bindings.hpp"
#include "python/numpy_args.hpp"

namespace trajfuse::python {

namespace {

// JSON is valid YAML, so a dict goes through predictor_config_from_yaml and an
// unknown key or wrong type fails exactly as it would in the file.
PredictorConfig config_from_dict(const py::dict& d) {
  std::string text;
  try {
    text = py::str(py::module_::import("json").attr("dumps")(d, py::arg("allow_nan") = false));
  } catch (py::error_already_set& e) {
    bad_argument(std::string("config dict is not plain JSON data (numbers, strings, lists, dicts): ") +
                 e.what());
  }
  return predictor_config_from_yaml(text, "config dict");
}

py::dict config_to_dict(const PredictorConfig& c) {
  return py::module_::import("json").attr("loads")(dump_json(predictor_config_to_json(c)));
}

}  // namespace

PredictorConfig config_from_object(const py::handle& config) {
  if (config.is_none()) return PredictorConfig{};
  if (py::isinstance<PredictorConfig>(config)) return config.cast<PredictorConfig>();
  if (py::isinstance<py::dict>(config)) return config_from_dict(config.cast<py::dict>());
  bad_argument("config must be None, a trajfuse.PredictorConfig or a dict, got " +
               std::string(py::str(py::type::handle_of(config).attr("__name__"))));
}

void bind_config(py::module_& m) {
  py::class_<PredictorConfig>(m, "PredictorConfig",
                              "The method's constants (docs/method.md sections 1-5, configs/predictor.yaml).")
      .def(py::init<>(), "The built-in defaults (equal to configs/predictor.yaml).")
      .def_static("load", &load_predictor_config, py::arg("path"),
                  "Reads a predictor YAML file; unknown keys and wrong types raise ValueError.")
      .def_static(
          "from_yaml", [](const std::string& text) { return predictor_config_from_yaml(text, "yaml text"); },
          py::arg("text"), "Parses YAML text in configs/predictor.yaml's layout.")
      .def_static("from_dict", &config_from_dict, py::arg("config"),
                  "A dict in configs/predictor.yaml's nesting, e.g. {'sample': {'horizon': 8}}.")
      .def("to_dict", &config_to_dict, "The resolved config in the YAML file's nesting.")
      .def_property_readonly("dt", [](const PredictorConfig& c) { return c.dt; })
      .def_property_readonly("history", [](const PredictorConfig& c) { return c.history; })
      .def_property_readonly("horizon", [](const PredictorConfig& c) { return c.horizon; })
      .def("__repr__", [](const PredictorConfig& c) { return "trajfuse.PredictorConfig(" + dump_json(predictor_config_to_json(c)) + ")"; });
}

}  // namespace trajfuse::python
