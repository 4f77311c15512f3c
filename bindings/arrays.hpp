// numpy arguments and results on the per-call path of the model functions. py::array_t<double, c_style |
// forcecast> runs numpy's full conversion (PyArray_FromAny) for every argument even when it is already a
// C-contiguous float64 array, about 200 ns each, and a py::array_t result allocates its shape and strides: most
// of a Python call of rnea at small n (bench/python_call_path.py). Here an argument that already fits is borrowed
// as it is, and a result is made by one PyArray_NewFromDescr.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <array>
#include <initializer_list>
#include <string>
#include <utility>

namespace nrplanar::python {

namespace py = pybind11;

/// A float64 array argument: an aligned, C-contiguous float64 ndarray in the native byte order is borrowed (a few
/// ns); real numbers in any other form (lists, integer or float32 arrays, strided views) are converted once, in
/// pybind11's converting pass. Anything else (complex, bool, datetime, strings, objects) is held as refused, not
/// cast (a forced cast would drop an imaginary part or parse "1.5"): the caller's first check raises TypeError
/// naming the argument (require_real), as it has the name and the caster has not.
class ArrayArg {
 public:
  const double* data() const { return data_; }
  py::ssize_t ndim() const { return ndim_; }
  py::ssize_t shape(py::ssize_t d) const { return shape_[d]; }
  py::ssize_t size() const {
    py::ssize_t s = 1;
    for (int d = 0; d < ndim_; ++d) s *= shape_[d];
    return s;
  }
  const py::object& object() const { return owner_; }

  /// TypeError naming `name` if the argument was not made of real numbers.
  void require_real(const std::string& name) const {
    if (!refused_.empty())
      throw py::type_error(name + ": expected real numbers (float64), got " + refused_);
  }

  bool load(py::handle src, bool convert) {
    if (borrow(src)) return true;
    if (!convert) return false;
    py::array given = py::reinterpret_steal<py::array>(py::array::ensure(src).release());
    if (!given) {
      PyErr_Clear();
      return refuse("a " + std::string(py::str(py::type::of(src).attr("__name__"))));
    }
    const char kind = given.dtype().kind();
    if (kind != 'f' && kind != 'i' && kind != 'u')
      return refuse((given.ndim() == 0 ? "a " : "an array of ") + std::string(py::str(given.dtype())));
    using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
    py::object converted = py::reinterpret_steal<py::object>(Array::ensure(given).release());
    if (!converted) {
      PyErr_Clear();
      return false;
    }
    return borrow(converted);
  }

 private:
  /// Takes src if it needs no conversion.
  bool borrow(py::handle src) {
    const auto& api = py::detail::npy_api::get();
    if (!src || !api.PyArray_Check_(src.ptr())) return false;
    const auto* a = py::detail::array_proxy(src.ptr());
    const auto* d = py::detail::array_descriptor_proxy(a->descr);
    constexpr int need = py::detail::npy_api::NPY_ARRAY_C_CONTIGUOUS_ | py::detail::npy_api::NPY_ARRAY_ALIGNED_;
    const bool native = d->byteorder == '=' || d->byteorder == '|' || d->byteorder == (little_endian() ? '<' : '>');
    if (d->type_num != py::detail::npy_api::NPY_DOUBLE_ || !native || (a->flags & need) != need) return false;
    owner_ = py::reinterpret_borrow<py::object>(src);
    data_ = reinterpret_cast<const double*>(a->data);
    ndim_ = a->nd;
    shape_ = a->dimensions;
    return true;
  }
  bool refuse(std::string what) {
    refused_ = std::move(what);
    owner_ = py::none();
    data_ = nullptr;
    ndim_ = 0;
    return true;
  }
  static bool little_endian() {
    const int one = 1;
    return *reinterpret_cast<const char*>(&one) == 1;
  }

  py::object owner_;
  const double* data_ = nullptr;
  int ndim_ = 0;
  const py::ssize_t* shape_ = nullptr;
  std::string refused_;
};

/// A new, uninitialised C-contiguous float64 array of the given shape (at most 4 axes).
inline py::array_t<double> new_array(int ndim, const py::ssize_t* shape) {
  const auto& api = py::detail::npy_api::get();
  std::array<Py_intptr_t, 4> dims{};
  for (int d = 0; d < ndim; ++d) dims[d] = shape[d];
  PyObject* descr = api.PyArray_DescrFromType_(py::detail::npy_api::NPY_DOUBLE_);
  PyObject* a = api.PyArray_NewFromDescr_(api.PyArray_Type_, descr, ndim, dims.data(), nullptr, nullptr, 0, nullptr);
  if (!a) throw py::error_already_set();
  return py::reinterpret_steal<py::array_t<double>>(a);
}

}  // namespace nrplanar::python

namespace pybind11::detail {
/// ArrayArg in signatures and stubs reads like py::array_t<double> (numpy.typing.ArrayLike of float64).
template <>
struct type_caster<nrplanar::python::ArrayArg> {
  using converting_caster = make_caster<array_t<double, array::c_style | array::forcecast>>;
  PYBIND11_TYPE_CASTER(nrplanar::python::ArrayArg, converting_caster::name);
  bool load(handle src, bool convert) { return value.load(src, convert); }
  static handle cast(const nrplanar::python::ArrayArg& a, return_value_policy, handle) {
    return a.object().inc_ref();
  }
};
}  // namespace pybind11::detail
