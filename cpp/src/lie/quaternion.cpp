#include "screwkit/lie/quaternion.hpp"

#include <cmath>

#include "atan2.hpp"
#include "screwkit/lie/so3.hpp"

namespace screwkit::lie {

Vec3 quat_rotate(const Vec4& q, const Vec3& p) noexcept {
  const Vec3 v = q.tail<3>();
  const Vec3 vxp = v.cross(p);
  return p + 2.0 * (q[0] * vxp + v.cross(vxp));
}

Mat3 quat_to_matrix(const Vec4& q) noexcept {
  const double s = q[0], x = q[1], y = q[2], z = q[3];
  Mat3 R;
  R << 1 - 2 * (y * y + z * z), 2 * (x * y - s * z), 2 * (x * z + s * y),  //
      2 * (x * y + s * z), 1 - 2 * (x * x + z * z), 2 * (y * z - s * x),   //
      2 * (x * z - s * y), 2 * (y * z + s * x), 1 - 2 * (x * x + y * y);
  return R;
}

Vec4 quat_from_matrix(const Mat3& R) noexcept {
  // Shepperd: 4 s² = 1 + tr, 4 x² = 1 + 2 R00 − tr, ...; divide by the largest for accuracy.
  const double tr = R.trace();
  const double d0 = R(0, 0), d1 = R(1, 1), d2 = R(2, 2);
  Vec4 q;
  if (tr >= d0 && tr >= d1 && tr >= d2) {
    const double f = 2.0 * std::sqrt(1.0 + tr);  // 4 s
    q << 0.25 * f, (R(2, 1) - R(1, 2)) / f, (R(0, 2) - R(2, 0)) / f, (R(1, 0) - R(0, 1)) / f;
  } else if (d0 >= d1 && d0 >= d2) {
    const double f = 2.0 * std::sqrt(1.0 + 2.0 * d0 - tr);  // 4 x
    q << (R(2, 1) - R(1, 2)) / f, 0.25 * f, (R(0, 1) + R(1, 0)) / f, (R(0, 2) + R(2, 0)) / f;
  } else if (d1 >= d2) {
    const double f = 2.0 * std::sqrt(1.0 + 2.0 * d1 - tr);  // 4 y
    q << (R(0, 2) - R(2, 0)) / f, (R(0, 1) + R(1, 0)) / f, 0.25 * f, (R(1, 2) + R(2, 1)) / f;
  } else {
    const double f = 2.0 * std::sqrt(1.0 + 2.0 * d2 - tr);  // 4 z
    q << (R(1, 0) - R(0, 1)) / f, (R(0, 2) + R(2, 0)) / f, (R(1, 2) + R(2, 1)) / f, 0.25 * f;
  }
  if (q[0] < 0.0) q = -q;
  return q.normalized();
}

Vec4 quat_exp(const Vec3& w) noexcept {
  const double t = w.norm();
  const double h = 0.5 * t;
  const double sinc = (t < 1e-4) ? 0.5 - t * t / 48.0 : std::sin(h) / t;  // sin(θ/2)/θ
  Vec4 q;
  q << std::cos(h), sinc * w;
  return q;
}

Vec3 quat_log(const Vec4& q) noexcept {
  const Vec4 u = (q[0] < 0.0) ? Vec4(-q) : q;  // same rotation, angle ≤ π
  const Vec3 v = u.tail<3>();
  const double sn = v.norm();
  const double t = 2.0 * screwkit::detail::atan2(sn, u[0]);
  const double f = (sn < 1e-8) ? 2.0 / u[0] : t / sn;
  return f * v;
}

QVPair qv_mul(const QVPair& a, const QVPair& b) noexcept {
  return QVPair{quat_mul(a.q, b.q), quat_rotate(a.q, b.p) + a.p};
}

QVPair qv_inverse(const QVPair& a) noexcept {
  const Vec4 qc = quat_conj(a.q);
  return QVPair{qc, -quat_rotate(qc, a.p)};
}

Vec3 qv_act(const QVPair& a, const Vec3& x) noexcept { return quat_rotate(a.q, x) + a.p; }

Mat4 qv_to_matrix(const QVPair& a) noexcept {
  Mat4 T = Mat4::Identity();
  T.topLeftCorner<3, 3>() = quat_to_matrix(a.q);
  T.topRightCorner<3, 1>() = a.p;
  return T;
}

QVPair qv_from_matrix(const Mat4& T) noexcept {
  return QVPair{quat_from_matrix(T.topLeftCorner<3, 3>()), T.topRightCorner<3, 1>()};
}

}  // namespace screwkit::lie
