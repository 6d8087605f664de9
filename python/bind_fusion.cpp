// trajfuse.FusionModel: a fusion checkpoint and its forward pass (method.md
// sections 6-7) over a batch, through the same fuse_batch as `trajfuse fuse`.
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "predictor/checkpoint.hpp"
#include "predictor/fusion_pipeline.hpp"
#include "python/bindings.hpp"
#include "python/numpy_args.hpp"

namespace trajfuse::python {

namespace {

class PyFusionModel {
 public:
  explicit PyFusionModel(FusionModel model) : pipeline_(std::make_unique<FusionPipeline>(std::move(model))) {}

  // unique_ptr: the mutex makes the object immovable.
  static std::unique_ptr<PyFusionModel> load(const std::string& path) {
    return std::make_unique<PyFusionModel>(load_checkpoint(path));
  }

  const PredictorConfig& predictor_config() const { return pipeline_->model().predictor; }

  py::tuple fuse(const py::handle& histories, const py::handle& baseline) {
    const PredictorConfig& config = predictor_config();
    // Without them the model would see a single-mode baseline it was not
    // trained on and answer something else than `trajfuse fuse`.
    if (pipeline_->model().fusion.baseline_modes()) {
      bad_argument("this model fuses the baseline's other modes too (extended.baseline_modes, checkpoint format 5), "
                   "which fuse(histories, baseline) does not take; use `trajfuse fuse`");
    }
    const PointRows h = point_rows(histories, "histories", 0, config.history, "the model's history length");
    const PointRows b = point_rows(baseline, "baseline", 0, config.horizon, "the model's horizon");
    if (h.count != b.count) {
      bad_argument("histories has " + std::to_string(h.count) + " agents but baseline has " +
                   std::to_string(b.count));
    }
    const auto n = static_cast<py::ssize_t>(h.count);
    const int count = pipeline_->feature_builder().layout().candidates();
    OutArray weights = new_array({n, count});
    OutArray fused = new_array({n, config.horizon, 2});
    {
      py::gil_scoped_release release;
      std::vector<HistoryView> views(h.count);
      std::vector<Trajectory> base(h.count);
      std::vector<const Trajectory*> base_ptrs(h.count);
      for (std::size_t i = 0; i < h.count; ++i) {
        views[i] = h.row(i);
        base[i].resize(config.horizon, 2);
        for (int t = 0; t < config.horizon; ++t) base[i].row(t) = b.row(i)[static_cast<std::size_t>(t)].transpose();
        base_ptrs[i] = &base[i];
      }
      std::vector<FusionResult> results(h.count);
      {
        // The pipeline owns scratch buffers: one caller at a time, even across Python threads.
        const std::lock_guard<std::mutex> lock(mutex_);
        pipeline_->fuse_batch(views, base_ptrs, results);
      }
      const std::size_t traj_size = static_cast<std::size_t>(config.horizon) * 2;
      for (std::size_t i = 0; i < h.count; ++i) {
        std::copy_n(results[i].weights.data(), count, weights.data + static_cast<std::size_t>(count) * i);
        std::copy_n(results[i].fused.data(), traj_size, fused.data + traj_size * i);
      }
    }
    return py::make_tuple(weights.array, fused.array);
  }

 private:
  std::unique_ptr<FusionPipeline> pipeline_;
  std::mutex mutex_;
};

}  // namespace

void bind_fusion(py::module_& m) {
  py::class_<PyFusionModel>(m, "FusionModel", "A trained fusion checkpoint (trajfuse train-fusion).")
      .def_static("load", &PyFusionModel::load, py::arg("path"),
                  "Reads and fully validates a fusion checkpoint; a bad file raises ValueError.")
      .def("fuse", &PyFusionModel::fuse, py::arg("histories"), py::arg("baseline"),
           R"(Fuses the baseline with the EKF candidates for N agents.

histories: float64 (N, H, 2) with H = history; baseline: float64 (N, T, 2),
the baseline's most probable mode C_0, T = horizon; world frame.
Returns (weights (N, 6): w_0 baseline then the five modes, fused (N, T, 2)).
Same numbers as `trajfuse fuse`.)")
      .def_property_readonly("history", [](const PyFusionModel& f) { return f.predictor_config().history; })
      .def_property_readonly("horizon", [](const PyFusionModel& f) { return f.predictor_config().horizon; })
      .def_property_readonly("predictor_config", &PyFusionModel::predictor_config,
                             "The candidate generator's config the model was trained with.");
}

}  // namespace trajfuse::python
