#include "python/numpy_args.hpp"

#include <cmath>

#include "predictor/validation.hpp"

namespace trajfuse::python {

void bad_argument(const std::string& message) { throw py::value_error(message); }

namespace {

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

std::string type_name(const py::handle& h) { return py::str(py::type::handle_of(h).attr("__name__")); }

}  // namespace

PointRows point_rows(const py::handle& obj, const std::string& name, int min_length, int exact_length,
                     const std::string& length_name) {
  const std::string expected = "a float64 numpy array of shape (N, L, 2)";
  if (!py::isinstance<py::array>(obj)) {
    bad_argument(name + " must be " + expected + ", got " + type_name(obj) +
                 " (use numpy.asarray(x, dtype=numpy.float64))");
  }
  // array_t<double>::check_ accepts exactly the native float64 dtype: no silent casts.
  if (!py::isinstance<py::array_t<double>>(obj)) {
    bad_argument(name + " must be " + expected + ", got dtype " +
                 std::string(py::str(obj.attr("dtype"))) + " (use .astype(numpy.float64))");
  }
  const auto a = py::array_t<double, py::array::c_style>::ensure(obj);
  if (a.ndim() != 3 || a.shape(2) != 2) {
    bad_argument(name + " must have shape (N, L, 2), got " + shape_text(a));
  }
  const auto length = a.shape(1);
  if (exact_length > 0 && length != exact_length) {
    bad_argument(name + " has " + std::to_string(length) + " points per agent, expected " +
                 std::to_string(exact_length) + " (" + length_name + ")");
  }
  if (exact_length <= 0 && (length < min_length || length > kMaxSteps)) {
    bad_argument(name + " has " + std::to_string(length) + " points per agent, need " +
                 std::to_string(min_length) + " to " + std::to_string(kMaxSteps));
  }
  PointRows rows;
  rows.count = static_cast<std::size_t>(a.shape(0));
  rows.length = static_cast<int>(length);
  rows.points.resize(rows.count * static_cast<std::size_t>(rows.length));
  const double* src = a.data();
  for (std::size_t p = 0; p < rows.points.size(); ++p) {
    const double x = src[2 * p], y = src[2 * p + 1];
    if (!std::isfinite(x) || !std::isfinite(y)) {
      const std::size_t agent = p / static_cast<std::size_t>(rows.length);
      const std::size_t point = p % static_cast<std::size_t>(rows.length);
      bad_argument(name + "[" + std::to_string(agent) + ", " + std::to_string(point) +
                   "] is not finite: every coordinate must be a finite number");
    }
    // The readers' bound (predictor/validation.hpp), so a value refused in a
    // file is refused here too.
    if (std::abs(x) > kMaxCoordinate || std::abs(y) > kMaxCoordinate) {
      const std::size_t agent = p / static_cast<std::size_t>(rows.length);
      const std::size_t point = p % static_cast<std::size_t>(rows.length);
      bad_argument(name + "[" + std::to_string(agent) + ", " + std::to_string(point) +
                   "] is beyond the coordinate bound of 1e7 m");
    }
    rows.points[p] = Point2(x, y);
  }
  return rows;
}

OutArray new_array(const std::vector<py::ssize_t>& shape) {
  OutArray out;
  out.array = py::array_t<double>(shape);
  out.data = out.array.mutable_data();
  return out;
}

}  // namespace trajfuse::python
