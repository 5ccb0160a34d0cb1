#include "screwkit/control/controllers.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "screwkit/lie/se3.hpp"
#include "../format.hpp"

namespace screwkit::control {

using dynamics::Dynamics;
using dynamics::KinematicState;

namespace {

void check_state(int n, double t, const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd) {
  if (!std::isfinite(t)) throw std::invalid_argument("controller: t must be finite");
  if (q.size() != n || qd.size() != n)
    throw std::invalid_argument("controller: q and qd must have " + std::to_string(n) + " entries, got " +
                                std::to_string(q.size()) + " and " + std::to_string(qd.size()));
  if (!q.allFinite() || !qd.allFinite()) throw std::invalid_argument("controller: q and qd must be finite");
}

// A model with no mass and no armature would command zero torques whatever the error.
void check_has_inertia(const Dynamics& model, const char* who) {
  double total = model.chain().armature().sum();
  for (const LinkInertia& li : model.chain().inertias()) total += li.mass;
  if (!(total > 0.0))
    throw std::invalid_argument(std::string(who) + ": the model has no mass and no armature (give the chain inertias)");
}

}  // namespace

PathFollowingController::PathFollowingController(Dynamics model, const motion::Motion& motion, double lambda,
                                                 double k_pose, double min_rcond)
    : model_(std::move(model)), motion_(motion), lambda_(lambda), k_pose_(k_pose), min_rcond_(min_rcond) {
  if (model_.dof() != 6)
    throw std::invalid_argument("PathFollowingController needs a 6-joint chain (J_s square), got " + std::to_string(model_.dof()));
  check_has_inertia(model_, "PathFollowingController");
  if (!(std::isfinite(lambda) && lambda >= 0.0)) throw std::invalid_argument("lambda must be finite and >= 0");
  if (!(std::isfinite(k_pose) && k_pose >= 0.0)) throw std::invalid_argument("k_pose must be finite and >= 0");
  if (!(min_rcond >= 0.0 && min_rcond < 1.0)) throw std::invalid_argument("min_rcond must be in [0, 1)");
}

void PathFollowingController::reference(double t, const KinematicState& st, const Eigen::Ref<const Eigen::VectorXd>& qd,
                                        Twist& z, Twist& z_ref, Twist& z_ref_dot, Twist& q_des, Twist& zeta) const {
  const motion::MotionSample s = motion_.sample(t);
  z = st.S * qd;
  q_des = s.q;
  z_ref = s.q;
  z_ref_dot = s.q_dot;
  const Mat4 E = s.g * lie::inverse_se3(st.T_ee);  // g_d T⁻¹
  zeta = lie::log_se3(E);
  if (k_pose_ > 0.0) {
    // d/dt e^ζ e^{−ζ} = q − Ad(e^ζ) z, and d/dt e^ζ e^{−ζ} = dexp_ζ ζ̇.
    const Twist zeta_dot = lie::jac_left_se3_inv(zeta) * (s.q - lie::Ad_apply(E, z));
    z_ref += k_pose_ * zeta;
    z_ref_dot += k_pose_ * zeta_dot;
  }
}

JointVector PathFollowingController::torque(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                                            const Eigen::Ref<const Eigen::VectorXd>& qd) const {
  check_state(6, t, q, qd);
  const KinematicState st = model_.state(q);
  Twist z, z_ref, z_ref_dot, q_des, zeta;
  reference(t, st, qd, z, z_ref, z_ref_dot, q_des, zeta);
  const Eigen::PartialPivLU<Mat6> lu{Mat6(st.S)};
  if (!(lu.rcond() >= min_rcond_))
    throw std::domain_error("PathFollowingController: J_s is singular at t = " + detail::num(t) +
                            " (reciprocal condition " + detail::num(lu.rcond()) + " < min_rcond)");
  const Twist acc = z_ref_dot + lambda_ * (z_ref - z) - jacobian_dot_times(st.S, qd);
  const Vec6 qdd = lu.solve(acc);
  return model_.inverse_dynamics(st, qd, qdd);
}

PathErrors PathFollowingController::errors(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                                           const Eigen::Ref<const Eigen::VectorXd>& qd) const {
  check_state(6, t, q, qd);
  const KinematicState st = model_.state(q);
  Twist z, z_ref, z_ref_dot, q_des, zeta;
  reference(t, st, qd, z, z_ref, z_ref_dot, q_des, zeta);
  return PathErrors{q_des - z, z_ref - z, zeta};
}

ComputedTorqueController::ComputedTorqueController(Dynamics model, const JointTrajectory& trajectory, double kp, double kd)
    : model_(std::move(model)), trajectory_(trajectory), kp_(kp), kd_(kd) {
  if (trajectory.dof() != model_.dof())
    throw std::invalid_argument("ComputedTorqueController: the trajectory has " + std::to_string(trajectory.dof()) +
                                " joints, the model " + std::to_string(model_.dof()));
  if (!(std::isfinite(kp) && kp >= 0.0 && std::isfinite(kd) && kd >= 0.0))
    throw std::invalid_argument("ComputedTorqueController: kp and kd must be finite and >= 0");
  check_has_inertia(model_, "ComputedTorqueController");
}

JointVector ComputedTorqueController::torque(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                                             const Eigen::Ref<const Eigen::VectorXd>& qd) const {
  check_state(model_.dof(), t, q, qd);
  JointVector q_d, qd_d, qdd_d;
  trajectory_.sample(t, q_d, qd_d, qdd_d);
  const JointVector qdd = qdd_d + kd_ * (qd_d - qd) + kp_ * (q_d - q);
  return model_.inverse_dynamics(model_.state(q), qd, qdd);
}

OpenLoopController::OpenLoopController(std::vector<double> t, int n, std::vector<double> tau)
    : t_(std::move(t)), tau_(std::move(tau)), n_(n) {
  if (n < 1 || n > kMaxDof) throw std::invalid_argument("OpenLoopController: n must be in [1, " + std::to_string(kMaxDof) + "]");
  if (t_.empty() || tau_.size() != t_.size() * static_cast<std::size_t>(n))
    throw std::invalid_argument("OpenLoopController: one row of n torques per time, at least one");
  for (std::size_t k = 0; k < t_.size(); ++k)
    if (!std::isfinite(t_[k]) || (k > 0 && !(t_[k] > t_[k - 1])))
      throw std::invalid_argument("OpenLoopController: times must be finite and strictly increasing");
  for (double x : tau_)
    if (!std::isfinite(x)) throw std::invalid_argument("OpenLoopController: torques must be finite");
}

JointVector OpenLoopController::torque(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                                       const Eigen::Ref<const Eigen::VectorXd>& qd) const {
  check_state(n_, t, q, qd);
  const double t0 = t_.front(), t1 = t_.back(), slack = 1e-9 * std::max(t1 - t0, 1.0);
  if (!(t >= t0 - slack && t <= t1 + slack))
    throw std::domain_error("OpenLoopController: t = " + detail::num(t) + " is outside the samples' [" + detail::num(t0) +
                            ", " + detail::num(t1) + "]");
  JointVector tau(n_);
  const std::size_t m = t_.size();
  if (m == 1) {
    for (int i = 0; i < n_; ++i) tau[i] = tau_[i];
    return tau;
  }
  t = std::clamp(t, t0, t1);
  const std::size_t k = std::min(static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()), m - 1) - 1;
  const double w = (t - t_[k]) / (t_[k + 1] - t_[k]);
  for (int i = 0; i < n_; ++i) tau[i] = (1.0 - w) * tau_[k * n_ + i] + w * tau_[(k + 1) * n_ + i];
  return tau;
}

void simulate(const Dynamics& plant, const Controller& controller, const Eigen::Ref<const Eigen::VectorXd>& q0,
              const Eigen::Ref<const Eigen::VectorXd>& qd0, const double* ts, int m, double dt, double* q_out,
              double* qd_out, double* tau_out) {
  const int n = plant.dof();
  if (controller.dof() != n)
    throw std::invalid_argument("simulate: the controller has " + std::to_string(controller.dof()) + " joints, the plant " +
                                std::to_string(n));
  check_state(n, ts[0], q0, qd0);
  if (!(dt > 0.0 && std::isfinite(dt))) throw std::invalid_argument("simulate: dt must be finite and > 0");
  if (m < 1) throw std::invalid_argument("simulate: needs at least one output time");
  constexpr double kMaxSteps = 1e8;  // per output interval: a bound on the run time, and on int
  for (int k = 0; k < m; ++k)
    if (!std::isfinite(ts[k]) || (k > 0 && !(ts[k] > ts[k - 1])))
      throw std::invalid_argument("simulate: ts must be finite and strictly increasing");
  JointVector q = q0, v = qd0;
  auto accel = [&](double t, const JointVector& qq, const JointVector& vv) {
    return plant.forward_dynamics(qq, vv, controller.torque(t, qq, vv));
  };
  auto record = [&](int k, double t) {
    const JointVector tau = controller.torque(t, q, v);
    for (int i = 0; i < n; ++i) q_out[k * n + i] = q[i], qd_out[k * n + i] = v[i], tau_out[k * n + i] = tau[i];
  };
  record(0, ts[0]);
  for (int k = 1; k < m; ++k) {
    const double want = std::ceil((ts[k] - ts[k - 1]) / dt - 1e-9);
    if (!(want <= kMaxSteps))
      throw std::invalid_argument("simulate: dt = " + detail::num(dt) + " needs more than 1e8 steps between ts[" +
                                  std::to_string(k - 1) + "] and ts[" + std::to_string(k) + "]");
    const int steps = std::max(1, static_cast<int>(want));
    const double h = (ts[k] - ts[k - 1]) / steps;
    for (int s = 0; s < steps; ++s) {
      // step times from ts[k − 1] (no accumulated rounding), the last step ending on ts[k] exactly
      const double t = ts[k - 1] + s * h, t1 = (s + 1 == steps) ? ts[k] : ts[k - 1] + (s + 1) * h;
      const JointVector a1 = accel(t, q, v);
      const JointVector q2 = q + 0.5 * h * v, v2 = v + 0.5 * h * a1;
      const JointVector a2 = accel(t + 0.5 * h, q2, v2);
      const JointVector q3 = q + 0.5 * h * v2, v3 = v + 0.5 * h * a2;
      const JointVector a3 = accel(t + 0.5 * h, q3, v3);
      const JointVector q4 = q + h * v3, v4 = v + h * a3;
      // the last stage at the left limit of t1: a step ending on a jump of the reference (the
      // knots of a cubic spline, where q̇ jumps) integrates the piece it lies in
      const JointVector a4 = accel(std::nextafter(t1, t), q4, v4);
      q += (h / 6.0) * (v + 2.0 * v2 + 2.0 * v3 + v4);
      v += (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    }
    record(k, ts[k]);
  }
}

}  // namespace screwkit::control
