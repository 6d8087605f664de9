#pragma once
// Checked conversions between numpy arrays and the library's value types.
// Every check runs before any work, so a bad argument is a ValueError naming
// the argument, the shape or the element at fault, never a crash.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <string>
#include <vector>

#include "predictor/types.hpp"

namespace trajfuse::python {

namespace py = pybind11;

// Raises ValueError (pybind11 translates py::value_error).
[[noreturn]] void bad_argument(const std::string& message);

// A float64 array of shape (N, L, 2), copied into N rows of L points. The copy
// gives Eigen aligned Point2 storage whatever the numpy strides or offset are.
struct PointRows {
  std::size_t count = 0;
  int length = 0;
  std::vector<Point2> points;  // row-major: row i is points[i * length .. + length)
  HistoryView row(std::size_t i) const { return HistoryView(points.data() + i * length, length); }
};

// `exact_length` > 0 demands L == exact_length (the message names `length_name`),
// otherwise L must lie in [min_length, kMaxSteps]. Any non-finite element is an error.
PointRows point_rows(const py::handle& array, const std::string& name, int min_length, int exact_length,
                     const std::string& length_name);

// A new C-contiguous float64 array and a pointer to fill it (valid without the GIL).
struct OutArray {
  py::array_t<double> array;
  double* data = nullptr;
};
OutArray new_array(const std::vector<py::ssize_t>& shape);

}  // namespace trajfuse::python
