// Path-following inverse kinematics (Selig & Wu §V): the joint rates that move the end effector
// with a rigid motion, integrated along it.
#pragma once

#include <vector>

#include "screwkit/kinematics/chain.hpp"
#include "screwkit/motion/frames.hpp"

namespace screwkit::motion {

struct PathIKOptions {
  double rtol = 1e-10;      ///< Dormand–Prince error control: per step, |err| ≤ atol + rtol |θ|
  double atol = 1e-12;
  double min_sigma = 1e-4;  ///< stop where the smallest singular value of J_s falls below this
  double gain = 0.0;        ///< closed loop, 1/s: order 1, θ̇ = J_s⁻¹ (q + gain · log(g T(θ)⁻¹)); order 2, the
                            ///< λ of eq. (34): θ̈ = W (q̇ − J̇_s θ̇) + λ (W q − θ̇)
  int order = 1;            ///< 1: eq. (24); 2: eq. (26)–(28), θ̈_i + Γ_ijk θ̇_j θ̇_k = W_iᵀ q̇ from θ̇ = W q at t_0
  int max_steps = 100000;
};

/// θ(t_k) along `motion` from θ(t_0) = theta0: θ̇ = J_s(θ)⁻¹ q(t) (eq. 24: θ̇_i = W_iᵀ q with the
/// wrenches W_i, the rows of J_s⁻¹, W_iᵀ S_j = δ_ij, eq. 22), or the second-order form (eq. 26–28:
/// J̇_s θ̇ = Σ_{j<k} θ̇_j θ̇_k [S_j, S_k], Γ_ijk θ̇_j θ̇_k = W_iᵀ J̇_s θ̇), plus the closed-loop term
/// when gain > 0, by the embedded Runge–Kutta pair of Dormand–Prince 5(4) with step control,
/// hitting each t_k (increasing) exactly; writes len(ts) rows of n to out. Throws
/// std::invalid_argument naming t where σ_min(J_s) < min_sigma (a singularity ahead) or the step
/// control fails.
void follow_path(const Chain& chain, const Motion& motion, const double* theta0, const double* ts, int m,
                 double* out, const PathIKOptions& options = {});

}  // namespace screwkit::motion
