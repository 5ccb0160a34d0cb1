#include "convert.hpp"

#include "screwkit/lie/se3.hpp"

#include <cmath>
#include <cstdio>

namespace screwkit::bind {

std::string shape_str(const Array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    s += std::to_string(a.shape(i));
    if (a.ndim() == 1 || i + 1 < a.ndim()) s += (a.ndim() == 1) ? "," : ", ";
  }
  return s + ")";
}

Array as_array(const py::handle& obj, const char* name) {
  if (Array::check_(obj)) return py::reinterpret_borrow<Array>(obj);  // float64, C order: no copy
  // Only booleans, integers and floats convert; complex, strings and objects are refused.
  const py::array raw = py::array::ensure(obj);
  const char kind = raw ? raw.dtype().kind() : 'O';
  if (kind != 'b' && kind != 'i' && kind != 'u' && kind != 'f') {
    PyErr_Clear();
    throw py::value_error(std::string(name) + " must be an array of real numbers");
  }
  return Array::ensure(raw);
}

Array checked(const py::handle& obj, const char* name, std::initializer_list<py::ssize_t> shape_list) {
  const py::ssize_t* shape = shape_list.begin();  // no copy: this runs on every call
  Array a = as_array(obj, name);
  const size_t rank = shape_list.size();
  bool ok = a.ndim() == static_cast<py::ssize_t>(rank);
  for (size_t i = 0; ok && i < rank; ++i) ok = shape[i] < 0 || a.shape(i) == shape[i];
  if (!ok) {
    std::string want = "(";
    for (size_t i = 0; i < rank; ++i) {
      want += shape[i] < 0 ? std::string("k") : std::to_string(shape[i]);
      want += (rank == 1) ? "," : (i + 1 < rank ? ", " : "");
    }
    want += ")";
    throw py::value_error(std::string(name) + " must have shape " + want + ", got shape " + shape_str(a));
  }
  const double* d = a.data();
  for (py::ssize_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(d[i])) throw py::value_error(std::string(name) + " contains NaN or infinity");
  }
  return a;
}

namespace {
template <class V>
V fixed_vec(const py::handle& obj, const char* name) {
  const Array a = checked(obj, name, {V::RowsAtCompileTime});
  return Eigen::Map<const V>(a.data());
}
template <class M>
M fixed_mat(const py::handle& obj, const char* name) {
  const Array a = checked(obj, name, {M::RowsAtCompileTime, M::ColsAtCompileTime});
  return Eigen::Map<const Eigen::Matrix<double, M::RowsAtCompileTime, M::ColsAtCompileTime, Eigen::RowMajor>>(a.data());
}
}  // namespace

Vec3 as_vec3(const py::handle& obj, const char* name) { return fixed_vec<Vec3>(obj, name); }
Vec4 as_vec4(const py::handle& obj, const char* name) { return fixed_vec<Vec4>(obj, name); }
Vec6 as_vec6(const py::handle& obj, const char* name) { return fixed_vec<Vec6>(obj, name); }
Mat3 as_mat3(const py::handle& obj, const char* name) { return fixed_mat<Mat3>(obj, name); }
Mat4 as_mat4(const py::handle& obj, const char* name) { return fixed_mat<Mat4>(obj, name); }

Eigen::VectorXd as_vector(const py::handle& obj, const char* name, py::ssize_t n) {
  const Array a = checked(obj, name, {n});
  return Eigen::Map<const Eigen::VectorXd>(a.data(), n);
}

void check_rotation(const Mat3& R, const char* name, double tol) {
  if (!lie::is_rotation(R, tol)) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0e", tol);
    throw py::value_error(std::string(name) + " is not a rotation matrix (expected RᵀR = I to " + buf +
                          " and det R = +1)");
  }
}

Mat3 as_rotation(const py::handle& obj, const char* name) {
  const Mat3 R = as_mat3(obj, name);
  check_rotation(R, name);
  return R;
}

Mat4 as_pose(const py::handle& obj, const char* name, double tol) { return rigid(as_mat4(obj, name), name, tol); }

Mat4 rigid(Mat4 T, const char* name, double tol, py::ssize_t index) {
  // the label "name[index]" is made only for an error message (this runs once per pose of a batch)
  auto label = [&] { return index < 0 ? std::string(name) : std::string(name) + "[" + std::to_string(index) + "]"; };
  if ((T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) {
    throw py::value_error(label() + " is not a rigid transform (expected last row [0, 0, 0, 1] to 1e-9)");
  }
  if (!lie::is_rotation(T.topLeftCorner<3, 3>(), tol)) check_rotation(T.topLeftCorner<3, 3>(), label().c_str(), tol);
  T.row(3) << 0.0, 0.0, 0.0, 1.0;
  return T;
}

Vec4 as_unit_quat(const py::handle& obj, const char* name) {
  const Vec4 q = as_vec4(obj, name);
  if (std::abs(q.norm() - 1.0) > 1e-9) {
    throw py::value_error(std::string(name) + " is not a unit quaternion [s, x, y, z] (norm must be 1 to 1e-9)");
  }
  return q;
}

}  // namespace screwkit::bind
