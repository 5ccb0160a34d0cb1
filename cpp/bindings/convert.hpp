// Conversions from Python objects to Eigen values with the checks the Python API promises:
// wrong shapes, NaN/inf and non-rigid matrices raise ValueError saying what was expected.
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <initializer_list>
#include <string>
#include <vector>

#include "screwkit/types.hpp"

namespace screwkit::bind {

namespace py = pybind11;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// Tolerance for "is a rotation": max |RᵀR − I| and det R > 0.
inline constexpr double kRotationTol = 1e-9;

std::string shape_str(const Array& a);
/// A float64 C-contiguous view of obj; ValueError when obj is not numeric.
Array as_array(const py::handle& obj, const char* name);
/// Checks the shape (−1 = any size in that axis) and that every entry is finite.
Array checked(const py::handle& obj, const char* name, std::initializer_list<py::ssize_t> shape);

Vec3 as_vec3(const py::handle& obj, const char* name);
Vec4 as_vec4(const py::handle& obj, const char* name);
Vec6 as_vec6(const py::handle& obj, const char* name);
Mat3 as_mat3(const py::handle& obj, const char* name);
Mat4 as_mat4(const py::handle& obj, const char* name);
Eigen::VectorXd as_vector(const py::handle& obj, const char* name, py::ssize_t n);

/// A checked (n,) float64 array and an Eigen view of it (no copy when the input already is one).
struct VectorView {
  Array array;
  Eigen::Map<const Eigen::VectorXd> map;
  VectorView(const py::handle& obj, const char* name, py::ssize_t n)
      : array(checked(obj, name, {n})), map(array.data(), n) {}
};
/// A 3×3 rotation (orthonormal to kRotationTol, det +1).
Mat3 as_rotation(const py::handle& obj, const char* name);
/// A 4×4 rigid transform [[R, p], [0, 0, 0, 1]] whose R is a rotation to `tol`.
Mat4 as_pose(const py::handle& obj, const char* name, double tol = kRotationTol);
/// T checked as in as_pose (T finite already), returned with its last row exactly [0, 0, 0, 1];
/// errors name it `name`, or `name[index]` for index ≥ 0 (a pose of a batch).
Mat4 rigid(Mat4 T, const char* name, double tol = kRotationTol, py::ssize_t index = -1);
/// Throws ValueError unless R is a rotation to `tol` (max |RᵀR − I|, det R > 0).
void check_rotation(const Mat3& R, const char* name, double tol = kRotationTol);
/// A unit quaternion [s, x, y, z] (norm 1 to 1e-9).
Vec4 as_unit_quat(const py::handle& obj, const char* name);

/// A new uninitialised C-contiguous array of the given shape (≤ 4 dimensions), made by numpy's
/// PyArray_NewFromDescr without the heap-allocated shape and stride vectors of py::array_t's
/// constructors (this runs on every call that returns an array).
template <class T>
py::array_t<T> new_array(std::initializer_list<py::ssize_t> shape) {
  Py_intptr_t dims[4];
  int nd = 0;
  for (const py::ssize_t d : shape) dims[nd++] = d;
  auto& api = py::detail::npy_api::get();
  PyObject* a = api.PyArray_NewFromDescr_(api.PyArray_Type_, py::dtype::of<T>().release().ptr(), nd, dims,
                                          nullptr, nullptr, 0, nullptr);
  if (!a) throw py::error_already_set();
  return py::reinterpret_steal<py::array_t<T>>(a);
}

/// Copies a row-major block of k matrices of size r×c into a new (k, r, c) array.
template <class M>
py::array_t<double> stack(const M* mats, py::ssize_t k) {
  const py::ssize_t r = M::RowsAtCompileTime, c = M::ColsAtCompileTime;
  py::array_t<double> out = new_array<double>({k, r, c});
  auto o = out.mutable_unchecked<3>();
  for (py::ssize_t i = 0; i < k; ++i)
    for (py::ssize_t a = 0; a < r; ++a)
      for (py::ssize_t b = 0; b < c; ++b) o(i, a, b) = mats[i](a, b);
  return out;
}

/// A fixed-size Eigen vector or matrix as a new C-contiguous numpy array.
template <class M>
py::array_t<double> to_numpy(const M& m) {
  constexpr py::ssize_t r = M::RowsAtCompileTime, c = M::ColsAtCompileTime;
  py::array_t<double> out = (c == 1) ? new_array<double>({r}) : new_array<double>({r, c});
  Eigen::Map<Eigen::Matrix<double, r, c, (c == 1) ? Eigen::ColMajor : Eigen::RowMajor>>(out.mutable_data()) = m;
  return out;
}

void bind_lie(py::module_& m);
void bind_kinematics(py::module_& m);
void bind_ik(py::module_& m);
void bind_poly(py::module_& m);
void bind_motion(py::module_& m);
void bind_dynamics(py::module_& m);
void bind_control(py::module_& m);
void bind_variational(py::module_& m);
void bind_dmoc(py::module_& m);

}  // namespace screwkit::bind
