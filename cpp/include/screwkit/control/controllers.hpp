// Joint-torque controllers for a serial arm: Selig & Wu's nonlinear path-following law (§V,
// eq. 25–35) with gravity compensation and a pose-error term, and computed-torque tracking of a
// joint trajectory. Each is a small object whose torque(t, q, q̇) allocates nothing.
#pragma once

#include "screwkit/control/trajectory.hpp"
#include "screwkit/dynamics/dynamics.hpp"
#include "screwkit/motion/frames.hpp"
#include "screwkit/types.hpp"

namespace screwkit::control {

/// A joint-torque feedback law τ(t, θ, θ̇).
class Controller {
 public:
  virtual ~Controller() = default;
  virtual int dof() const noexcept = 0;
  /// Joint torques (n) at time t and state (θ, θ̇).
  virtual JointVector torque(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                             const Eigen::Ref<const Eigen::VectorXd>& qd) const = 0;
};

/// Errors of the path-following law at one state (twists in the base frame, [ω; v]).
struct PathErrors {
  Twist velocity;   ///< q(t) − z: desired velocity screw minus the end effector's, z = Σ θ̇_i s_i
  Twist reference;  ///< z_ref − z, z_ref = q + k_pose ζ: decays like e^{−λt} in closed loop
  Twist pose;       ///< ζ = log(g_d(t) T(θ)⁻¹): the pose error as a spatial twist
};

/// Selig & Wu eq. (35) with gravity, damping and a pose-error term:
///   θ̈* = W (ż_ref + λ (z_ref − z) − J̇ θ̇),  τ = A θ̈* + C θ̇ + b θ̇ − τ_g  (Newton–Euler at θ̈*),
/// with W = J_s⁻¹ (rows: the wrenches W_i of eq. 22), J̇ θ̇ = Σ θ̇_j θ̇_k [s_j, s_k] (j < k, so that
/// W J̇ θ̇ = Γ θ̇ θ̇ of eq. 27), z_ref = q + k ζ and ż_ref = q̇ + k ζ̇, ζ̇ = dexp_ζ⁻¹ (q − Ad(e^ζ) z).
/// With k = 0 and no gravity this is eq. (35) exactly. On the model, the closed loop obeys
/// d/dt(z_ref − z) = −λ (z_ref − z), and the body-frame pose error ξ = log(T⁻¹ g_d) = Ad(g_d)⁻¹ ζ
/// obeys ξ̇ = −k ξ + dexp_{−ξ}⁻¹ Ad(g_d)⁻¹ (z_ref − z): a cascade of two exponentially stable
/// systems, so the pose converges like e^{−min(λ, k) t} (for |rotation error| < π).
/// Needs 6 joints and a model with mass; throws std::domain_error near a singularity (reciprocal
/// condition of J_s below min_rcond; J_s mixes rad/s and m/s rows, so it depends on the units and on
/// where the base origin is) and outside the motion's range. Keeps a reference to `motion`, which
/// must outlive it. torque() allocates nothing when motion.sample() does not (Frenet, Bishop).
class PathFollowingController : public Controller {
 public:
  PathFollowingController(dynamics::Dynamics model, const motion::Motion& motion, double lambda,
                          double k_pose = 0.0, double min_rcond = kDefaultMinRcond);
  int dof() const noexcept override { return model_.dof(); }
  JointVector torque(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& qd) const override;
  PathErrors errors(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                    const Eigen::Ref<const Eigen::VectorXd>& qd) const;
  const dynamics::Dynamics& model() const noexcept { return model_; }
  double lambda() const noexcept { return lambda_; }
  double k_pose() const noexcept { return k_pose_; }

 private:
  // z, z_ref, ż_ref at (t, state); returns the motion's velocity screw q(t) in *q_des
  void reference(double t, const dynamics::KinematicState& st, const Eigen::Ref<const Eigen::VectorXd>& qd,
                 Twist& z, Twist& z_ref, Twist& z_ref_dot, Twist& q_des, Twist& zeta) const;
  dynamics::Dynamics model_;
  const motion::Motion& motion_;
  double lambda_, k_pose_, min_rcond_;
};

/// Computed-torque tracking of a joint trajectory (q_d, q̇_d, q̈_d)(t):
///   τ = A (q̈_d + k_d (q̇_d − θ̇) + k_p (q_d − θ)) + C θ̇ + b θ̇ − τ_g;
/// on the model the error e = q_d − θ obeys ë + k_d ė + k_p e = 0. Keeps a reference to the
/// trajectory, which must outlive it.
class ComputedTorqueController : public Controller {
 public:
  ComputedTorqueController(dynamics::Dynamics model, const JointTrajectory& trajectory, double kp, double kd);
  int dof() const noexcept override { return model_.dof(); }
  JointVector torque(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& qd) const override;
  const dynamics::Dynamics& model() const noexcept { return model_; }

 private:
  dynamics::Dynamics model_;
  const JointTrajectory& trajectory_;
  double kp_, kd_;
};

/// Open loop: torques interpolated linearly between samples τ_k at increasing times t_k (an
/// optimal control's replay, or zero torques for the free motion); throws std::domain_error for t
/// outside [t_0, t_m].
class OpenLoopController : public Controller {
 public:
  /// t: m ≥ 1 increasing times (one sample: that torque on [t_0, t_0]); tau: m rows of n.
  OpenLoopController(std::vector<double> t, int n, std::vector<double> tau);
  int dof() const noexcept override { return n_; }
  JointVector torque(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& qd) const override;

 private:
  std::vector<double> t_, tau_;
  int n_;
};

/// Closed loop θ̈ = FD(θ, θ̇, controller(t, θ, θ̇)) on `plant` by classical RK4 with steps ≤ dt
/// landing on every ts[k] (increasing); writes θ, θ̇ and τ at each ts[k] (m rows of n each). A step's
/// last stage is evaluated at the left limit of its end, so steps that end on a jump of the controller's
/// reference (the knots of a cubic spline, where q̇(t) jumps; put them in ts) integrate one piece.
void simulate(const dynamics::Dynamics& plant, const Controller& controller, const Eigen::Ref<const Eigen::VectorXd>& q0,
              const Eigen::Ref<const Eigen::VectorXd>& qd0, const double* ts, int m, double dt, double* q_out,
              double* qd_out, double* tau_out);

}  // namespace screwkit::control
