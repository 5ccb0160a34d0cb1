#include "newton.hpp"

#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "../lie/small_angle.hpp"
#include "screwkit/lie/so3.hpp"
#include "screwkit/poly/roots.hpp"

namespace screwkit::detail {

namespace {

/// x with J x = b (6 × 6): Gaussian elimination with partial pivoting on [J | b], column-major as
/// J is, rows exchanged through an index; a zero pivot is taken as 1e-300 (a singular J gives a
/// huge step, which the error test then rejects).
Eigen::Matrix<double, 6, 1> solve6(const Jacobian& J, const Twist& b) noexcept {
  double a[7][6];  // a[column][row]
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 6; ++i) a[j][i] = J(i, j);
  for (int i = 0; i < 6; ++i) a[6][i] = b[i];
  int r[6] = {0, 1, 2, 3, 4, 5};
  double inv[6];
#pragma GCC unroll 6
  for (int k = 0; k < 6; ++k) {
    int p = k;
    for (int i = k + 1; i < 6; ++i)
      if (std::abs(a[k][r[i]]) > std::abs(a[k][r[p]])) p = i;
    std::swap(r[k], r[p]);
    const double pk = a[k][r[k]];
    inv[k] = pk != 0.0 ? 1.0 / pk : 1e300;
    double f[6];
    for (int i = k + 1; i < 6; ++i) f[i] = a[k][r[i]] * inv[k];
    for (int j = k + 1; j < 7; ++j) {
      const double pj = a[j][r[k]];
      for (int i = k + 1; i < 6; ++i) a[j][r[i]] -= f[i] * pj;
    }
  }
  Eigen::Matrix<double, 6, 1> x;
  for (int k = 5; k >= 0; --k) {
    double t = a[6][r[k]];
    for (int j = k + 1; j < 6; ++j) t -= a[j][r[k]] * x[j];
    x[k] = t * inv[k];
  }
  return x;
}

/// The space twist that moves fk F onto T to first order, [dw; dp − dw × p] (dw ≈ the rotation
/// error, dp the translation's, p F's position); dp is written to *dp.
Twist twist_error(const Mat4& T, const Mat4& F, Vec3* dp) {
  const Vec3 p = F.topRightCorner<3, 1>();
  const Vec3 dw = lie::vee3(T.topLeftCorner<3, 3>() * F.topLeftCorner<3, 3>().transpose());
  *dp = Vec3(T.topRightCorner<3, 1>()) - p;
  Twist V;
  V << dw, *dp - dw.cross(p);
  return V;
}

}  // namespace

bool refine_on_fk(const Chain& chain, const Mat4& T, double* q, int fixed, double scale, int iterations,
                  double give_up, const NewtonStart* start) {
  const int n = chain.dof();
  Eigen::Map<Eigen::Matrix<double, 6, 1>> qv(q);
  double c[6], s[6];
  if (start) std::copy(start->cos_q, start->cos_q + n, c), std::copy(start->sin_q, start->sin_q + n, s);
  // fk at q, and J_s there when asked
  auto evaluate = [&](Jacobian* J) {
    if (start) return chain.fk_cos_sin(c, s, J);
    if (J) {
      Mat4 F;
      *J = chain.jacobian_space(qv, F);
      return F;
    }
    return chain.fk(qv);
  };
  Eigen::Matrix<double, 6, 1> best = qv;
  double best_err = 1e300;
  Jacobian J;
  const Jacobian* Jp = start ? start->J : nullptr;  // J_s at q, when known
  Mat4 F = start && start->F ? *start->F : evaluate(nullptr);
  for (int it = 0;; ++it) {
    Vec3 dp;
    const Twist V = twist_error(T, F, &dp);
    const double err = std::max(dp.norm() / scale, V.head<3>().norm());
    if (err < best_err) best_err = err, best = qv;
    if (err <= 1e-15 || err > give_up || it + 1 >= iterations) break;
    if (!Jp) F = evaluate(&J), Jp = &J;
    Eigen::Matrix<double, 6, 1> dq = Eigen::Matrix<double, 6, 1>::Zero();
    if (fixed < 0) {
      dq = solve6(*Jp, V);
    } else {
      Eigen::Matrix<double, 6, 5> Jr;
      for (int j = 0, k = 0; j < 6; ++j)
        if (j != fixed) Jr.col(k++) = Jp->col(j);
      const Eigen::Matrix<double, 5, 1> d = Jr.colPivHouseholderQr().solve(V);
      for (int j = 0, k = 0; j < 6; ++j)
        if (j != fixed) dq[j] = d[k++];
    }
    qv += dq;
    if (start)
      for (int j = 0; j < n; ++j) {
        double cd, sd;
        cos_sin_small(dq[j], cd, sd);
        const double cj = c[j] * cd - s[j] * sd;
        s[j] = s[j] * cd + c[j] * sd, c[j] = cj;
      }
    F = evaluate(nullptr);
    Jp = nullptr;
  }
  qv = best;
  return best_err <= 1e-10;
}

int fold_starts(const Chain& chain, const Mat4& T, const double* q0, double scale, double* starts) {
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  Vec6 unit;  // a joint's unit: 1 rad, or the reach for a prismatic joint
  for (int j = 0; j < 6; ++j) unit[j] = chain.joint_types()[j] == JointType::Revolute ? 1.0 : scale;
  // the twist error of fk(q) (as refine_on_fk's), its translation in units of the reach
  auto error = [&](const Vec6& q, Jacobian* J) {
    Mat4 F;
    if (J) *J = chain.jacobian_space(q, F);
    else F = chain.fk(q);
    Vec3 dp;
    Vec6 V = twist_error(T, F, &dp);
    V.tail<3>() /= scale;
    return V;
  };
  Vec6 q = Eigen::Map<const Vec6>(q0);
  Jacobian J;
  const Vec6 e0 = error(q, &J);
  J.bottomRows<3>() /= scale;
  const Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>> svd(J * unit.asDiagonal(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  Vec6 dx = Vec6::Zero();
  for (int k = 0; k < 5; ++k)  // (a second nearly singular direction left alone: no jump along it)
    if (svd.singularValues()[k] > 1e-6 * svd.singularValues()[0])
      dx += (svd.matrixU().col(k).dot(e0) / svd.singularValues()[k]) * svd.matrixV().col(k);
  q += unit.cwiseProduct(dx);
  const Vec6 u = svd.matrixU().col(5), step = unit.cwiseProduct(svd.matrixV().col(5));
  constexpr double h = 1e-3;
  const double e1 = u.dot(error(q, nullptr)), ep = u.dot(error(q + h * step, nullptr)),
               em = u.dot(error(q - h * step, nullptr));
  const double g = (ep - em) / (2.0 * h), kappa = (ep + em - 2.0 * e1) / (h * h);
  double t[2];
  int n = poly::real_roots_quadratic(e1, g, 0.5 * kappa, t);
  if (n == 0) t[0] = kappa != 0.0 ? -g / kappa : 0.0, n = 1;
  for (int k = 0; k < n; ++k) Eigen::Map<Vec6>(starts + 6 * k) = q + t[k] * step;
  return n;
}

}  // namespace screwkit::detail
