// The `trajfuse` Python module (docs/python.md). Library errors map onto
// Python's: InputError (bad input) -> ValueError, RuntimeFailure -> RuntimeError.
#include "predictor/errors.hpp"
#include "predictor/version.hpp"
#include "python/bindings.hpp"

namespace py = pybind11;

PYBIND11_MODULE(trajfuse, m) {
  m.doc() = "trajfuse: EKF multi-mode candidates and their neural fusion with a baseline predictor";
  m.attr("__version__") = trajfuse::kVersion;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const trajfuse::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const trajfuse::RuntimeFailure& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
  trajfuse::python::bind_config(m);
  trajfuse::python::bind_candidates(m);
  trajfuse::python::bind_fusion(m);
  trajfuse::python::bind_predictor(m);
}
