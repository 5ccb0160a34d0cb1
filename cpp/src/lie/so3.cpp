#include "screwkit/lie/so3.hpp"

#include <cmath>

#include "atan2.hpp"
#include "exp_coefficients.hpp"

namespace screwkit::lie {

Mat3 hat3(const Vec3& w) noexcept {
  Mat3 W;
  W << 0.0, -w.z(), w.y(),  //
      w.z(), 0.0, -w.x(),   //
      -w.y(), w.x(), 0.0;
  return W;
}

Vec3 vee3(const Mat3& W) noexcept {
  return 0.5 * Vec3(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1));
}


Mat3 exp_so3(const Vec3& w) noexcept {
  const detail::ExpCoefficients k = detail::exp_coefficients(w.squaredNorm());
  return detail::rodrigues(w, k.a, k.b);
}

Vec3 log_so3(const Mat3& R) noexcept {
  const Vec3 axis2 = Vec3(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));  // 2 sin θ k
  const double c = 0.5 * (R.trace() - 1.0);
  const double s = 0.5 * axis2.norm();
  const double t = screwkit::detail::atan2(s, c);
  if (c > 0.0) {
    // θ < π/2: the skew part is well conditioned. θ / sin θ by Taylor near 0.
    const double f = (t < 1e-4) ? 1.0 + t * t / 6.0 : t / s;
    return 0.5 * f * axis2;
  }
  // θ ≥ π/2: k kᵀ = (sym(R) − cos θ I)/(1 − cos θ); take the best-conditioned column.
  Mat3 kk = 0.5 * (R + R.transpose());
  kk.diagonal().array() -= c;
  kk /= (1.0 - c);
  int i = 0;
  kk.diagonal().maxCoeff(&i);
  Vec3 k = kk.col(i) / std::sqrt(kk(i, i));
  k.normalize();
  if (k.dot(axis2) < 0.0) k = -k;
  return t * k;
}

Mat3 jac_left_so3(const Vec3& w) noexcept {
  const detail::ExpCoefficients k = detail::exp_coefficients(w.squaredNorm());
  return detail::rodrigues(w, k.b, k.c);
}

Mat3 jac_left_so3_inv(const Vec3& w) noexcept {
  const double t2 = w.squaredNorm();
  double d;  // 1/θ² − cot(θ/2)/(2θ)
  if (t2 < 1e-4) {
    d = 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0;
  } else {
    const double t = std::sqrt(t2);
    d = 1.0 / t2 - 0.5 / (t * std::tan(0.5 * t));
  }
  return detail::rodrigues(w, -0.5, d);
}

Mat3 jac_right_so3(const Vec3& w) noexcept { return jac_left_so3(-w); }

Mat3 jac_right_so3_inv(const Vec3& w) noexcept { return jac_left_so3_inv(-w); }

}  // namespace screwkit::lie
