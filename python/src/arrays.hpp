#pragma once
// Numbers and arrays from Python: converted by Python's own float() and numpy.ascontiguousarray, so
// that a value's own exception reaches the caller as raised, and checked for shape and finiteness
// with an InputError naming the argument.

#include "catchsim/core/errors.hpp"

#include <Eigen/Core>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <string>

namespace py = pybind11;

namespace catchsim::python {
/// A float argument, converted by Python's own float(): an exception the value's __float__ raises
/// reaches the caller as raised (pybind11's double caster replaced it with a TypeError).
struct Real {
  double v = 0.0;
  operator double() const { return v; }
};
/// An array argument, converted by numpy.ascontiguousarray(value, float64), whose errors (a value's
/// own among them) reach the caller as raised, as for Real.
struct InArray : py::array_t<double, py::array::c_style | py::array::forcecast> {
  using array_t::array_t;
};
}  // namespace catchsim::python

namespace pybind11::detail {
template <>
struct type_caster<catchsim::python::Real> {
  PYBIND11_TYPE_CASTER(catchsim::python::Real, const_name("float"));
  bool load(handle src, bool) {
    const double v = PyFloat_AsDouble(src.ptr());
    if (v == -1.0 && PyErr_Occurred()) throw error_already_set();
    value.v = v;
    return true;
  }
  static handle cast(catchsim::python::Real r, return_value_policy, handle) { return PyFloat_FromDouble(r.v); }
};
template <>
struct type_caster<catchsim::python::InArray> {
  PYBIND11_TYPE_CASTER(catchsim::python::InArray, const_name("numpy.ndarray[numpy.float64]"));
  bool load(handle src, bool) {
    // Looked up once (an import per call cost microseconds a step); never released, as the module
    // outlives every call.
    static object* ascontiguous = new object(module_::import("numpy").attr("ascontiguousarray"));
    object a = (*ascontiguous)(src, arg("dtype") = "float64");
    value = catchsim::python::InArray(a);
    return true;
  }
  static handle cast(const catchsim::python::InArray& a, return_value_policy, handle) { return a.inc_ref(); }
};
}  // namespace pybind11::detail

namespace catchsim::python {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// The array's values as a flat view after checking its shape: (n,) for one, (N, n) for a batch.
/// Returns the batch size (1 for a single vector); InputError names the argument and the shape.
inline std::size_t rows_of(const Array& a, py::ssize_t n, const char* what) {
  if (a.ndim() == 1 && a.shape(0) == n) return 1;
  if (a.ndim() == 2 && a.shape(1) == n) return static_cast<std::size_t>(a.shape(0));
  std::string shape = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape(i));
  shape += a.ndim() == 1 ? ",)" : ")";
  throw InputError(std::string(what) + ": expected shape (" + std::to_string(n) + ",) or (N, " + std::to_string(n) +
                   "), got " + shape);
}

template <int N>
Eigen::Matrix<double, N, 1> vector_of(const Array& a, const char* what) {
  if (rows_of(a, N, what) != 1 || a.ndim() != 1)
    throw InputError(std::string(what) + ": expected shape (" + std::to_string(N) + ",)");
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) {
    v[i] = a.data()[i];
    if (!std::isfinite(v[i]))
      throw InputError(std::string(what) + "[" + std::to_string(i) + "] must be finite, got " + format_value(v[i]));
  }
  return v;
}

}  // namespace catchsim::python
