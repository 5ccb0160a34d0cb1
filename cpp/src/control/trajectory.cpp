#include "screwkit/control/trajectory.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "screwkit/ik/closed_form.hpp"
#include "screwkit/lie/se3.hpp"
#include "../format.hpp"

namespace screwkit::control {

JointTrajectory::JointTrajectory(std::vector<double> t, int n, std::vector<double> q, std::vector<double> qd,
                                 std::vector<double> qdd)
    : t_(std::move(t)), q_(std::move(q)), qd_(std::move(qd)), qdd_(std::move(qdd)), n_(n) {
  const std::size_t m = t_.size();
  if (n < 1 || n > kMaxDof) throw std::invalid_argument("JointTrajectory: n must be in [1, " + std::to_string(kMaxDof) + "]");
  if (m < 2) throw std::invalid_argument("JointTrajectory: needs at least 2 knots");
  if (q_.size() != m * n || qd_.size() != m * n || qdd_.size() != m * n)
    throw std::invalid_argument("JointTrajectory: q, qd and qdd need one row of n values per knot");
  for (std::size_t k = 0; k < m; ++k) {
    if (!std::isfinite(t_[k])) throw std::invalid_argument("JointTrajectory: knot times must be finite");
    if (k > 0 && !(t_[k] > t_[k - 1])) throw std::invalid_argument("JointTrajectory: knot times must be strictly increasing");
  }
  for (const std::vector<double>* v : {&q_, &qd_, &qdd_})
    for (double x : *v)
      if (!std::isfinite(x)) throw std::invalid_argument("JointTrajectory: q, qd and qdd must be finite");
}

void JointTrajectory::sample(double t, JointVector& q, JointVector& qd, JointVector& qdd) const {
  const double t0 = t_.front(), t1 = t_.back(), slack = 1e-9 * (t1 - t0);
  if (!(t >= t0 - slack && t <= t1 + slack))
    throw std::domain_error("JointTrajectory: t = " + detail::num(t) + " is outside the knots' [" + detail::num(t0) +
                            ", " + detail::num(t1) + "]");
  q.resize(n_), qd.resize(n_), qdd.resize(n_);
  t = std::clamp(t, t0, t1);
  const std::size_t k = std::min(static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()),
                                 t_.size() - 1) - 1;
  const double h = t_[k + 1] - t_[k], u = (t - t_[k]) / h;
  for (int i = 0; i < n_; ++i) {
    // p(u) = Σ c_r u^r with p, p', p'' matching (q, h q̇, h² q̈) at u = 0 and u = 1.
    const std::size_t a = k * n_ + i, b = a + n_;
    const double c0 = q_[a], c1 = h * qd_[a], c2 = 0.5 * h * h * qdd_[a];
    const double d0 = q_[b] - c0 - c1 - c2, d1 = h * qd_[b] - c1 - 2 * c2, d2 = h * h * qdd_[b] - 2 * c2;
    const double c3 = 10 * d0 - 4 * d1 + 0.5 * d2, c4 = -15 * d0 + 7 * d1 - d2, c5 = 6 * d0 - 3 * d1 + 0.5 * d2;
    q[i] = c0 + u * (c1 + u * (c2 + u * (c3 + u * (c4 + u * c5))));
    qd[i] = (c1 + u * (2 * c2 + u * (3 * c3 + u * (4 * c4 + u * 5 * c5)))) / h;
    qdd[i] = (2 * c2 + u * (6 * c3 + u * (12 * c4 + u * 20 * c5))) / (h * h);
  }
}

JointTrajectory JointTrajectory::from_motion(const Chain& chain, const motion::Motion& motion,
                                             const std::vector<double>& t, const Eigen::Ref<const Eigen::VectorXd>& q_start,
                                             double min_rcond) {
  const int n = chain.dof();
  if (n != 6) throw std::invalid_argument("JointTrajectory::from_motion needs a 6-joint chain, got " + std::to_string(n));
  if (q_start.size() != n || !q_start.allFinite()) throw std::invalid_argument("q_start must be 6 finite joint values");
  const ik::ClosedFormIK solver(chain);
  const int cap = solver.max_solutions(false);
  std::vector<double> sols(static_cast<std::size_t>(cap) * n);
  std::vector<double> Q, QD, QDD;
  Eigen::VectorXd prev = q_start;
  ik::SolveOptions opt;
  opt.limits = false;
  for (double tk : t) {
    const motion::MotionSample s = motion.sample(tk);
    opt.q_ref = prev.data();
    const int found = std::min(solver.solve(s.g, sols.data(), cap, opt), cap);
    if (found == 0) throw std::domain_error("JointTrajectory::from_motion: the pose at t = " + detail::num(tk) + " is unreachable");
    double best = INFINITY;
    Eigen::VectorXd q(n);
    for (int r = 0; r < found; ++r) {
      Eigen::VectorXd c = Eigen::Map<const Eigen::VectorXd>(sols.data() + r * n, n);
      for (int i = 0; i < n; ++i)
        if (chain.joint_types()[i] == JointType::Revolute) c[i] += 2 * M_PI * std::round((prev[i] - c[i]) / (2 * M_PI));
      const double d = (c - prev).norm();
      if (d < best) best = d, q = c;
    }
    Mat4 T;
    const Jacobian J = chain.jacobian_space(q, T);
    const Eigen::PartialPivLU<Mat6> lu{Mat6(J)};
    if (!(lu.rcond() >= min_rcond))
      throw std::domain_error("JointTrajectory::from_motion: J_s is singular at t = " + detail::num(tk) +
                              " (reciprocal condition " + detail::num(lu.rcond()) + " < min_rcond)");
    const Vec6 qd = lu.solve(s.q);
    const Vec6 qdd = lu.solve(s.q_dot - jacobian_dot_times(J, qd));
    for (int i = 0; i < n; ++i) Q.push_back(q[i]), QD.push_back(qd[i]), QDD.push_back(qdd[i]);
    prev = q;
  }
  return JointTrajectory(t, n, std::move(Q), std::move(QD), std::move(QDD));
}

}  // namespace screwkit::control
