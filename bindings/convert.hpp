// Strict conversions from Python values to numbers and float64 arrays: real numbers only (no bool, str, complex,
// datetime or object arrays), finite where asked, with a TypeError or ValueError that names the argument.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>

#include <Eigen/Dense>

#include <nrplanar/scalar.hpp>

namespace nrplanar::python {

namespace py = pybind11;

/// "(2, 3)" for an array of shape (2, 3): for error messages.
inline std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

/// A short description of a Python value's type for messages: "str '1.0'", "complex", "bool".
inline std::string describe(py::handle v) {
  std::string type = py::str(py::type::handle_of(v).attr("__name__"));
  if (py::isinstance<py::str>(v)) return "str " + std::string(py::repr(v));
  return type;
}

/// True for a real number: Python int or float, numpy integer or floating scalar; not bool, not complex.
inline bool is_real_number(py::handle v) {
  if (PyBool_Check(v.ptr())) return false;
  if (PyFloat_Check(v.ptr()) || PyLong_Check(v.ptr())) return true;
  // leaked on purpose: a static py::object would be released after the interpreter has gone
  static const py::handle integer = py::object(py::module_::import("numpy").attr("integer")).release();
  static const py::handle floating = py::object(py::module_::import("numpy").attr("floating")).release();
  return PyObject_IsInstance(v.ptr(), integer.ptr()) == 1 || PyObject_IsInstance(v.ptr(), floating.ptr()) == 1;
}

/// A real number; TypeError naming `name` for anything else (bool, str, complex, None, ...).
inline double real_number(py::handle v, const std::string& name) {
  if (!is_real_number(v)) throw py::type_error(name + ": expected a real number, got " + describe(v));
  return py::cast<double>(v);
}

/// A whole number (int or numpy integer, not bool); TypeError naming `name` otherwise.
inline long whole_number(py::handle v, const std::string& name) {
  static const py::handle integer = py::object(py::module_::import("numpy").attr("integer")).release();
  if (PyBool_Check(v.ptr()) || !(PyLong_Check(v.ptr()) || PyObject_IsInstance(v.ptr(), integer.ptr()) == 1))
    throw py::type_error(name + ": expected a whole number, got " + describe(v));
  return py::cast<long>(v);
}

/// Any array-like of real numbers as a C-contiguous float64 array: numpy arrays of integer or floating dtype,
/// nested lists and tuples of real numbers, real scalars. Refuses, naming `name`, what would lose information
/// or make no sense as a number: complex, bool, str/bytes, datetime, object arrays.
inline py::array_t<double> real_array(py::handle v, const std::string& name) {
  static const py::handle asarray = py::object(py::module_::import("numpy").attr("asarray")).release();
  py::array a;
  if (py::isinstance<py::array>(v)) {
    a = py::reinterpret_borrow<py::array>(v);
  } else {
    if (v.is_none()) throw py::type_error(name + ": expected an array of real numbers, got None");
    if (py::isinstance<py::str>(v) || py::isinstance<py::bytes>(v))
      throw py::type_error(name + ": expected an array of real numbers, got " + describe(v));
    try {
      a = asarray(v);
    } catch (py::error_already_set&) {
      throw py::type_error(name + ": expected an array of real numbers, got " + describe(v));
    }
  }
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    const std::string what = kind == 'c' ? "complex numbers" : kind == 'b' ? "booleans" : kind == 'M' || kind == 'm'
                                 ? "dates or times" : kind == 'U' || kind == 'S' ? "strings" : "objects";
    throw py::type_error(name + ": expected real numbers, got an array of " + what + " (dtype " +
                         std::string(py::str(a.dtype())) + ")");
  }
  return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
}

/// ValueError unless every entry of `a` is finite, naming `name` and the index ("q[1]", "Q[4, 2]").
inline void check_finite(const py::array_t<double>& a, const std::string& name) {
  const double* p = a.data();
  for (py::ssize_t i = 0; i < a.size(); ++i)
    if (!std::isfinite(p[i])) {
      std::string index;
      for (py::ssize_t d = a.ndim() - 1, rest = i; d >= 0; rest /= a.shape(d), --d)
        index = std::to_string(rest % a.shape(d)) + (index.empty() ? "" : ", ") + index;
      throw py::value_error(name + "[" + index + "] must be finite, got " + detail::num(p[i]));
    }
}

/// A vector of n real numbers (n < 0: any length), finite unless `finite` is false, naming `name` in the error.
inline Eigen::VectorXd vector_of(py::handle v, const std::string& name, long n, bool finite = true) {
  const py::array_t<double> a = real_array(v, name);
  if (a.ndim() != 1 || (n >= 0 && a.shape(0) != n))
    throw py::value_error(name + ": expected shape (" + (n >= 0 ? std::to_string(n) : "n") + ",), got " +
                          shape_text(a));
  if (finite) check_finite(a, name);
  return Eigen::Map<const Eigen::VectorXd>(a.data(), a.shape(0));
}

}  // namespace nrplanar::python
