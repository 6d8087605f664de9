// trajfuse.candidates: EKF multi-mode candidates for a whole batch of agents
// (method.md sections 2-5), one C++ loop with the GIL released.
#include <algorithm>
#include <string>

#include "predictor/mode_candidates.hpp"
#include "python/bindings.hpp"
#include "python/numpy_args.hpp"

namespace trajfuse::python {

namespace {

py::dict candidates(const py::handle& histories, const py::handle& config_arg) {
  const PredictorConfig config = config_from_object(config_arg);
  const PointRows rows = point_rows(histories, "histories", 3, 0, "");
  const auto n = static_cast<py::ssize_t>(rows.count);
  const int horizon = config.horizon;
  OutArray states = new_array({n, 4});
  OutArray covariances = new_array({n, 4, 4});
  OutArray candidates = new_array({n, kNumModes, horizon, 2});
  OutArray mode_probs = new_array({n, kNumModes});
  OutArray motion_summaries = new_array({n, 5});
  {
    py::gil_scoped_release release;
    const CandidateGenerator generator(config);
    CandidateSet set;  // reused: generate() never allocates
    const std::size_t traj_size = static_cast<std::size_t>(horizon) * 2;
    for (std::size_t i = 0; i < rows.count; ++i) {
      generator.generate(rows.row(i), set);
      std::copy_n(set.state.data(), 4, states.data + 4 * i);
      double* cov = covariances.data + 16 * i;
      for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) cov[4 * r + c] = set.covariance(r, c);  // row-major, as the CLI
      }
      for (int k = 0; k < kNumModes; ++k) {
        // Trajectory is row-major, so data() is x1, y1, x2, y2, ...
        std::copy_n(set.candidates[k].data(), traj_size,
                    candidates.data + (i * kNumModes + static_cast<std::size_t>(k)) * traj_size);
      }
      std::copy_n(set.mode_probs.data(), kNumModes, mode_probs.data + kNumModes * i);
      std::copy_n(set.motion_summary.data(), 5, motion_summaries.data + 5 * i);
    }
  }
  py::dict out;
  out["states"] = states.array;
  out["covariances"] = covariances.array;
  out["candidates"] = candidates.array;
  out["mode_probs"] = mode_probs.array;
  out["motion_summaries"] = motion_summaries.array;
  return out;
}

}  // namespace

void bind_candidates(py::module_& m) {
  py::list modes;
  for (const auto name : kModeNames) modes.append(std::string(name));
  m.attr("MODES") = py::tuple(modes);
  m.def("candidates", &candidates, py::arg("histories"), py::arg("config") = py::none(),
        R"(EKF multi-mode candidates for N agents (docs/method.md sections 2-5).

histories: float64 array (N, H, 2), positions oldest first, the last is now,
  3 <= H <= 32 (H = config.history = 8 is the method's setting).
config: None (defaults), a trajfuse.PredictorConfig or a dict in
  configs/predictor.yaml's nesting.

Returns a dict of float64 arrays: states (N, 4) [px, py, theta, v],
covariances (N, 4, 4), candidates (N, 5, T, 2) in trajfuse.MODES order,
mode_probs (N, 5), motion_summaries (N, 5)
[v, a_rep, omega_rep, position sigma, speed sigma]. Same numbers as
`trajfuse candidates`. Raises ValueError for bad shapes, dtypes or values.)");
}

}  // namespace trajfuse::python
