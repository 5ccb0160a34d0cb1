#include "screwkit/motion/path_ik.hpp"

#include "../format.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "screwkit/lie/se3.hpp"

namespace screwkit::motion {

namespace {

using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDof, 1>;

/// ẏ at (t, y): order 1, y = θ and θ̇ = J_s⁻¹ (q + gain · e), e = log(g T(θ)⁻¹) the space twist
/// from T(θ) to g(t); order 2, y = (θ, θ̇) and θ̈ = J_s⁻¹ (q̇ − J̇_s θ̇) + gain (J_s⁻¹ q − θ̇).
Vec rates(const Chain& chain, const Motion& motion, double t, const Vec& y, const PathIKOptions& o) {
  const int n = chain.dof();
  const MotionSample s = motion.sample(t);
  const Vec theta = y.head(n);
  Mat4 T;
  const Jacobian J = chain.jacobian_space(theta, T);
  const Eigen::Matrix<double, 6, 6> Js = J;
  const Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>> svd(Js);
  if (svd.singularValues()[5] < o.min_sigma)
    throw std::invalid_argument("follow_path: near a singularity at t = " + detail::num(t) +
                                " (smallest singular value of J_s " + detail::num(svd.singularValues()[5]) +
                                " < min_sigma)");
  const Eigen::PartialPivLU<Eigen::Matrix<double, 6, 6>> lu(Js);
  if (o.order == 1) {
    Twist V = s.q;
    if (o.gain > 0.0) V += o.gain * lie::log_se3(s.g * lie::inverse_se3(T));
    return lu.solve(V);
  }
  const Vec rate = y.tail(n);
  Vec out(2 * n);
  out.head(n) = rate;
  out.tail(n) = lu.solve(Twist(s.q_dot - jacobian_dot_times(J, rate)));
  if (o.gain > 0.0) out.tail(n) += o.gain * (lu.solve(s.q) - rate);
  return out;
}

}  // namespace

void follow_path(const Chain& chain, const Motion& motion, const double* theta0, const double* ts, int m,
                 double* out, const PathIKOptions& o) {
  const int n = chain.dof();
  if (n != 6) throw std::invalid_argument("follow_path: the chain must have 6 joints (J_s square)");
  for (int k = 1; k < m; ++k)
    if (!(ts[k] >= ts[k - 1])) throw std::invalid_argument("follow_path: the times must be increasing");
  if (o.order != 1 && o.order != 2) throw std::invalid_argument("follow_path: order must be 1 or 2");
  if (!(o.rtol >= 0.0 && o.atol >= 0.0 && std::isfinite(o.rtol) && std::isfinite(o.atol)) || o.rtol + o.atol == 0.0)
    throw std::invalid_argument("follow_path: rtol and atol must be finite and ≥ 0, not both 0");
  if (!(o.min_sigma >= 0.0 && std::isfinite(o.min_sigma)) || !(o.gain >= 0.0 && std::isfinite(o.gain)) || o.max_steps < 1)
    throw std::invalid_argument("follow_path: min_sigma and gain must be finite and ≥ 0, max_steps ≥ 1");
  Vec theta = Eigen::Map<const Eigen::VectorXd>(theta0, n);
  if (!theta.allFinite()) throw std::invalid_argument("follow_path: theta0 must be finite");
  if (o.order == 2 && m > 0) {  // the state (θ, θ̇) with θ̇ = J_s⁻¹ q at t_0 (checked for a singularity)
    PathIKOptions first = o;
    first.order = 1, first.gain = 0.0;
    Vec y(2 * n);
    y.head(n) = theta, y.tail(n) = rates(chain, motion, ts[0], theta, first);
    theta = y;
  }
  // Dormand–Prince 5(4) tableau
  static constexpr double c[7] = {0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1, 1};
  static constexpr double a[7][6] = {{0, 0, 0, 0, 0, 0},
                                     {1.0 / 5, 0, 0, 0, 0, 0},
                                     {3.0 / 40, 9.0 / 40, 0, 0, 0, 0},
                                     {44.0 / 45, -56.0 / 15, 32.0 / 9, 0, 0, 0},
                                     {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729, 0, 0},
                                     {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656, 0},
                                     {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84}};
  static constexpr double b5[7] = {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84, 0};
  static constexpr double e[7] = {71.0 / 57600, 0, -71.0 / 16695, 71.0 / 1920, -17253.0 / 339200, 22.0 / 525,
                                  -1.0 / 40};  // 5th- minus 4th-order weights
  double t = m > 0 ? ts[0] : 0.0, h = 1e-3;
  int steps = 0;
  for (int k = 0; k < m; ++k) {
    while (t < ts[k]) {
      if (++steps > o.max_steps) throw std::invalid_argument("follow_path: too many steps before t = " + detail::num(ts[k]));
      h = std::min(h, ts[k] - t);
      Vec K[7];
      K[0] = rates(chain, motion, t, theta, o);
      for (int s = 1; s < 7; ++s) {
        Vec y = theta;
        for (int r = 0; r < s; ++r) y += h * a[s][r] * K[r];
        K[s] = rates(chain, motion, t + c[s] * h, y, o);
      }
      Vec next = theta, err = Vec::Zero(theta.size());
      for (int r = 0; r < 7; ++r) next += h * b5[r] * K[r], err += h * e[r] * K[r];
      double ratio = 0.0;
      for (int i = 0; i < theta.size(); ++i)
        ratio = std::max(ratio, std::abs(err[i]) / (o.atol + o.rtol * std::abs(next[i])));
      if (!next.allFinite()) ratio = 1e300;  // (NaN ratios are rejected below too)
      if (ratio <= 1.0) {
        t = (h == ts[k] - t) ? ts[k] : t + h;
        theta = next;
      } else if (h < 1e-14 * (1.0 + std::abs(t))) {
        throw std::invalid_argument("follow_path: the step size underflowed at t = " + detail::num(t));
      }
      h *= (ratio <= 1e300) ? std::clamp(0.9 * std::pow(std::max(ratio, 1e-300), -0.2), 0.2, 5.0) : 0.2;
    }
    for (int i = 0; i < n; ++i) out[n * k + i] = theta[i];
  }
}

}  // namespace screwkit::motion
