// Shared pieces of the Python module: the bound model type and the argument checks every binding uses.
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <nrplanar/nrplanar.hpp>
#include <nrplanar/world/obstacles.hpp>

#include "convert.hpp"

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

/// Throws ValueError unless every entry of `a` is finite, naming `name` and the index ("q[1]", "Q[4, 2]").
inline void check_finite(const Array& a, const char* name) {
  const double* p = a.data();
  for (py::ssize_t i = 0; i < a.size(); ++i)
    if (!std::isfinite(p[i])) {
      std::string index;
      for (py::ssize_t d = a.ndim() - 1, rest = i; d >= 0; rest /= a.shape(d), --d)
        index = std::to_string(rest % a.shape(d)) + (index.empty() ? "" : ", ") + index;
      throw py::value_error(std::string(name) + "[" + index + "] must be finite, got " + detail::num(p[i]));
    }
}

/// A numpy argument as a float64 vector of n entries, all finite; otherwise ValueError naming `name`.
inline Eigen::Map<const Eigen::VectorXd> vector_arg(const Array& a, const char* name, long n) {
  if (a.ndim() != 1 || a.shape(0) != n)
    throw py::value_error(std::string(name) + ": expected shape (" + std::to_string(n) + ",), got " + shape_of(a));
  check_finite(a, name);
  return Eigen::Map<const Eigen::VectorXd>(a.data(), n);
}

/// State arguments of one call, each of shape (n,) or (k, n): the model functions evaluate a batch of k states
/// when any argument has two dimensions (1-D arguments then apply to every row). Fixed storage, no allocation:
/// this is on the path of every single call.
class States {
 public:
  static constexpr std::size_t max_args = 4;
  /// Checks shapes and finiteness; ValueError names the argument. `batch` is -1 when all arguments are 1-D.
  States(std::initializer_list<std::pair<const Array*, const char*>> args, long n) : n_(n) {
    for (const auto& [a, name] : args) {
      if (a->ndim() == 2) {
        if (batch_ >= 0 && a->shape(0) != batch_)
          throw py::value_error(std::string(name) + ": expected " + std::to_string(batch_) + " rows like the other "
                                "arguments, got " + shape_of(*a));
        batch_ = a->shape(0);
      }
    }
    for (const auto& [a, name] : args) {
      const bool ok = (a->ndim() == 1 && a->shape(0) == n) || (a->ndim() == 2 && a->shape(1) == n);
      if (!ok)
        throw py::value_error(std::string(name) + ": expected shape (" + std::to_string(n) + ",) or (k, " +
                              std::to_string(n) + "), got " + shape_of(*a));
      check_finite(*a, name);
      args_[count_++] = {a->data(), a->ndim() == 2};
    }
  }
  long batch() const { return batch_; }
  /// Argument `j` of row `i` (row 0 of a single call).
  Eigen::Map<const Eigen::VectorXd> operator()(std::size_t j, long i) const {
    return Eigen::Map<const Eigen::VectorXd>(args_[j].first + (args_[j].second ? i * n_ : 0), n_);
  }

 private:
  long n_;
  long batch_ = -1;
  std::size_t count_ = 0;
  std::array<std::pair<const double*, bool>, max_args> args_{};
};

/// A float64 output: shape `shape` for a single call, (k, *shape) for a batch of k (batch < 0: single).
class Output {
 public:
  Output(long batch, std::vector<py::ssize_t> shape) : size_(1) {
    for (auto s : shape) size_ *= s;
    if (batch >= 0) shape.insert(shape.begin(), batch);
    array_ = py::array_t<double>(std::move(shape));
    data_ = array_.mutable_data();
  }
  /// Writes an Eigen matrix as row `i` (row-major, numpy's layout); safe without the GIL.
  template <typename D>
  void set(long i, const Eigen::MatrixBase<D>& value) {
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(data_ + i * size_, value.rows(),
                                                                                      value.cols()) = value;
  }
  void set(long i, double value) { data_[i * size_] = value; }
  py::array_t<double> array() const { return array_; }

 private:
  py::ssize_t size_;
  py::array_t<double> array_;
  double* data_;
};

/// Runs `row(data, i)` for every state of the call, with the GIL released for a batch (which then uses a Data of
/// its own, so other Python threads may use the model meanwhile).
template <typename F>
void for_each_state(PyModel& p, const States& states, F&& row) {
  if (states.batch() < 0) return row(p.data, 0L);  // a single call reuses the model's workspace
  py::gil_scoped_release release;
  Data<double> data(p.model);
  for (long i = 0; i < states.batch(); ++i) row(data, i);
}

/// The World of a Python list of obstacles (bindings/world.cpp); errors name the obstacle and its field.
World<double> world_from(const py::sequence& obstacles);

void bind_model(py::module_& m);
void bind_catalog(py::module_& m);
void bind_algorithms(py::module_& m);
void bind_sim(py::module_& m);
void bind_world(py::module_& m);
void bind_identification(py::module_& m);
void bind_timing(py::module_& m);

}  // namespace nrplanar::python
