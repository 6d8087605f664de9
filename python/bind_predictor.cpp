// trajfuse.Predictor: the built-in baselines by registry name (cv,
// context_net, file, external), numpy histories plus optional per-agent
// context dicts in, (modes, probs) arrays out.
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "predictor/baseline_registry.hpp"
#include "predictor/errors.hpp"
#include "python/bindings.hpp"
#include "python/numpy_args.hpp"

namespace trajfuse::python {

namespace {

// Sample JSON for agent i: the context dict (neighbors, map, ego_future, id, ...)
// with the history taken from the array, parsed by the same reader as samples files.
Sample make_sample(const py::handle& context, std::size_t i, HistoryView history, const py::handle& dumps) {
  nlohmann::json j = nlohmann::json::object();
  const std::string where = "context[" + std::to_string(i) + "]";
  if (!context.is_none()) {
    if (!py::isinstance<py::dict>(context)) bad_argument(where + " must be a dict shaped like a sample JSON");
    if (context.cast<py::dict>().contains("history")) {
      bad_argument(where + " has a 'history': the histories array supplies it");
    }
    std::string text;
    try {
      text = py::str(dumps(context, py::arg("allow_nan") = false));
    } catch (py::error_already_set& e) {
      bad_argument(where + " is not plain JSON data: " + e.what());
    }
    j = nlohmann::json::parse(text);
  }
  if (!j.contains("id")) j["id"] = std::to_string(i);
  nlohmann::json points = nlohmann::json::array();
  for (const Point2& p : history) points.push_back({p.x(), p.y()});
  j["history"] = std::move(points);
  try {
    return sample_from_json(j);
  } catch (const InputError& e) {
    bad_argument(where + ": " + e.what());
  }
}

class PyPredictor {
 public:
  PyPredictor(const std::string& name, const std::string& checkpoint, const std::string& file,
              const std::string& command, const py::handle& config)
      : config_(config_from_object(config)) {
    BaselineOptions options;
    options.checkpoint = checkpoint;
    options.file = file;
    options.external.command = command;
    options.external.dt = config_.dt;
    options.external.history = config_.history;
    predictor_ = make_predictor(name, options);
  }

  py::tuple predict(const py::handle& histories, const py::handle& horizon_arg, const py::handle& context) {
    const int horizon = horizon_arg.is_none() ? config_.horizon : horizon_arg.cast<int>();
    if (horizon < 1 || horizon > kMaxSteps) {
      bad_argument("horizon must be between 1 and " + std::to_string(kMaxSteps) + ", got " + std::to_string(horizon));
    }
    const PointRows rows = point_rows(histories, "histories", 1, 0, "");
    if (!context.is_none() && (!py::isinstance<py::list>(context) || py::len(context) != rows.count)) {
      bad_argument("context must be None or a list of " + std::to_string(rows.count) +
                   " dicts (one per agent)");
    }
    const py::object dumps = py::module_::import("json").attr("dumps");
    std::vector<Sample> samples;
    samples.reserve(rows.count);
    for (std::size_t i = 0; i < rows.count; ++i) {
      const py::object item = context.is_none() ? py::object(py::none()) : py::object(context.cast<py::list>()[i]);
      samples.push_back(make_sample(item, i, rows.row(i), dumps));
    }
    std::vector<Prediction> out;
    {
      py::gil_scoped_release release;
      const std::lock_guard<std::mutex> lock(mutex_);  // predictors keep state (processes, scratch)
      predictor_->predict(samples, horizon, out);
    }
    return to_arrays(out, horizon);
  }

  std::string name() const { return predictor_->name(); }

 private:
  // One (N, K, T, 2) array needs one K: a predictor that varies it per agent is an error.
  py::tuple to_arrays(const std::vector<Prediction>& out, int horizon) const {
    const auto n = static_cast<py::ssize_t>(out.size());
    const std::size_t k = out.empty() ? 0 : out[0].modes.size();
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (out[i].modes.size() != k || out[i].probs.size() != k) {
        throw RuntimeFailure("predictor '" + name() + "' returned " + std::to_string(out[i].modes.size()) +
                             " modes for agent " + std::to_string(i) + " but " + std::to_string(k) +
                             " for agent 0; the arrays need the same K for every agent");
      }
      for (const auto& mode : out[i].modes) {
        if (mode.rows() != horizon) {
          throw RuntimeFailure("predictor '" + name() + "' returned " + std::to_string(mode.rows()) +
                               " points for agent " + std::to_string(i) + ", expected " + std::to_string(horizon));
        }
      }
    }
    const auto kk = static_cast<py::ssize_t>(k);
    OutArray modes = new_array({n, kk, horizon, 2});
    OutArray probs = new_array({n, kk});
    const std::size_t traj_size = static_cast<std::size_t>(horizon) * 2;
    for (std::size_t i = 0; i < out.size(); ++i) {
      for (std::size_t m = 0; m < k; ++m) {
        std::copy_n(out[i].modes[m].data(), traj_size, modes.data + (i * k + m) * traj_size);
        probs.data[i * k + m] = out[i].probs[m];
      }
    }
    return py::make_tuple(modes.array, probs.array);
  }

  PredictorConfig config_;
  std::unique_ptr<Predictor> predictor_;
  std::mutex mutex_;
};

}  // namespace

void bind_predictor(py::module_& m) {
  py::class_<PyPredictor>(m, "Predictor", "A built-in baseline predictor picked by name (docs/baselines.md).")
      .def(py::init<const std::string&, const std::string&, const std::string&, const std::string&,
                    const py::handle&>(),
           py::arg("name"), py::arg("checkpoint") = "", py::kw_only(), py::arg("file") = "",
           py::arg("command") = "", py::arg("config") = py::none(),
           R"(name: cv, context_net (checkpoint: a train-baseline checkpoint), file
(file: predictions JSONL keyed by sample id) or external (command).
config: the predictor config (dt, history, horizon), as for candidates().)")
      .def("predict", &PyPredictor::predict, py::arg("histories"), py::arg("horizon") = py::none(),
           py::arg("context") = py::none(),
           R"(histories: float64 (N, H, 2), world frame, oldest first.
horizon: points per mode (default config.horizon).
context: None or a list of N dicts shaped like a sample JSON without 'history'
  (id, heading, size, neighbors, map, ego_future, ...).
Returns (modes (N, K, T, 2), probs (N, K)).)")
      .def_property_readonly("name", &PyPredictor::name)
      .def_static(
          "names",
          [] {
            py::list names;
            for (const auto& n : predictor_names()) names.append(n);
            return names;
          },
          "The registered predictor names.");
}

}  // namespace trajfuse::python
