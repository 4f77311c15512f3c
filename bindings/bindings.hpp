// Shared pieces of the Python module: the bound model type and the argument checks every binding uses.
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <string>

#include <nrplanar/nrplanar.hpp>

namespace nrplanar::python {

namespace py = pybind11;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// nrplanar.Model: the immutable parameters plus one workspace for the calls made with the GIL held.
/// Calls that release the GIL (batches, simulations) build a Data of their own.
struct PyModel {
  explicit PyModel(Modeld m) : model(std::move(m)), data(model) {}
  Modeld model;
  Data<double> data;
};

/// "(2, 3)" for an array of shape (2, 3): for error messages.
inline std::string shape_of(const Array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

/// Throws ValueError unless every entry of `a` is finite, naming `name` and the flat index.
inline void check_finite(const Array& a, const char* name) {
  const double* p = a.data();
  for (py::ssize_t i = 0; i < a.size(); ++i)
    if (!std::isfinite(p[i]))
      throw py::value_error(std::string(name) + "[" + std::to_string(i) + "] must be finite, got " + detail::num(p[i]));
}

/// A numpy argument as a float64 vector of n entries, all finite; otherwise ValueError naming `name`.
inline Eigen::Map<const Eigen::VectorXd> vector_arg(const Array& a, const char* name, long n) {
  if (a.ndim() != 1 || a.shape(0) != n)
    throw py::value_error(std::string(name) + ": expected shape (" + std::to_string(n) + ",), got " + shape_of(a));
  check_finite(a, name);
  return Eigen::Map<const Eigen::VectorXd>(a.data(), n);
}

void bind_model(py::module_& m);

}  // namespace nrplanar::python
