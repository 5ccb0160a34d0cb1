// Joint-space trajectories for tracking controllers: piecewise quintic Hermite interpolation of
// knots (t_k, q_k, q̇_k, q̈_k) (C², exact at the knots), and such a trajectory derived from a rigid
// motion by closed-form inverse kinematics.
#pragma once

#include <vector>

#include "screwkit/kinematics/chain.hpp"
#include "screwkit/motion/frames.hpp"
#include "screwkit/types.hpp"

namespace screwkit::control {

/// Default singularity guard of the controllers and of from_motion: the smallest reciprocal
/// condition number (1-norm) of J_s accepted. On a PUMA 560 it is reached ~6e-3 rad from the
/// wrist singularity θ5 = 0.
inline constexpr double kDefaultMinRcond = 1e-3;

/// A joint trajectory through knots t_0 < … < t_m, defined on [t_0, t_m].
class JointTrajectory {
 public:
  /// knots t (increasing, ≥ 2), and per knot q, q̇, q̈ (m rows of n, row-major). Throws std::invalid_argument.
  JointTrajectory(std::vector<double> t, int n, std::vector<double> q, std::vector<double> qd, std::vector<double> qdd);

  /// The motion's joint path: at each t_k the closed-form IK solution of g(t_k) nearest the
  /// previous knot's (the first nearest q_start; revolute angles unwrapped by 2π to stay
  /// continuous), q̇ = J_s⁻¹ q(t_k) and q̈ = J_s⁻¹ (q̇(t_k) − J̇_s q̇). 6-joint chains; throws
  /// std::domain_error naming t_k where the pose is unreachable or J_s is singular (reciprocal
  /// condition below min_rcond).
  static JointTrajectory from_motion(const Chain& chain, const motion::Motion& motion, const std::vector<double>& t,
                                     const Eigen::Ref<const Eigen::VectorXd>& q_start, double min_rcond = kDefaultMinRcond);

  int dof() const noexcept { return n_; }
  double t_begin() const noexcept { return t_.front(); }
  double t_end() const noexcept { return t_.back(); }
  const std::vector<double>& knots() const noexcept { return t_; }
  /// q, q̇, q̈ at t (quintic Hermite on the knot interval holding t). Throws std::domain_error for t
  /// outside [t_0, t_m] (or NaN).
  void sample(double t, JointVector& q, JointVector& qd, JointVector& qdd) const;

 private:
  std::vector<double> t_, q_, qd_, qdd_;
  int n_;
};

}  // namespace screwkit::control
