// Discrete mechanics and optimal control (Ober-Blöbaum, Junge & Marsden §2): the transcription of
// the discrete Lagrangian optimal control problem (Problem 2.5) for a forced variational integrator
// with an explicit discrete Lagrangian (midpoint or trapezoid), with analytic, block-banded
// constraint Jacobians for an NLP solver.
//
// Decision variables z = [q_0 … q_N, u_0 … u_{N−1}]: N + 1 configurations (n each) and the control
// samples of each step (s·m each, sample-major, as VariationalIntegrator::step takes them).
// Equations e = 0 … N, n rows each, all "the momentum entering equals the momentum leaving":
//   c_e = p⁺_{e−1} − p⁻_e,  p⁻_k = −D₁L_d(q_k, q_{k+1}) − f_k⁻,  p⁺_k = D₂L_d(q_k, q_{k+1}) + f_k⁺,
// with p⁺_{−1} = D₂L(q_0, q̇⁰) (the initial condition 2.8), p⁻_N = D₂L(q_N, q̇ᵀ) (the final
// condition 2.9), and the forced discrete Euler–Lagrange equations (2.10d) for e = 1 … N−1.
// Equation e involves only q_{e−1}, q_e, q_{e+1}, u_{e−1} and u_e (and the step h, when the final
// time T = N h is free: then h is one more variable, the last column of every block).
#pragma once

#include <utility>
#include <vector>

#include "screwkit/types.hpp"
#include "screwkit/variational/integrator.hpp"

namespace screwkit::dmoc {

/// The equations [e_begin, e_end) and the variables they involve: q_{q_begin} … q_{q_end − 1} and
/// u_{u_begin} … u_{u_end − 1}, in that order (the columns of their Jacobian).
struct Block {
  long e_begin = 0, e_end = 0, q_begin = 0, q_end = 0, u_begin = 0, u_end = 0;
};

/// Problem 2.5, with the final time T = N h fixed (h = the integrator's) or free (h a variable).
/// Keeps a reference to `integrator` (and through it to its Lagrangian and force), which must
/// outlive it.
class Transcription {
 public:
  /// `integrator`: midpoint or trapezoid, with or without a force; N ≥ 1 steps; the boundary velocities q̇⁰,
  /// q̇ᵀ (n each, finite; q⁰ and qᵀ enter as bounds on q_0, q_N, not here); `free_time`: h is a
  /// variable (the integrator's h is then only a default).
  Transcription(const variational::VariationalIntegrator& integrator, long N, const Eigen::VectorXd& qd_start,
                const Eigen::VectorXd& qd_end, bool free_time = false);
  int dof() const noexcept { return n_; }
  long steps() const noexcept { return N_; }
  /// Control values per step, s·m.
  int step_controls() const noexcept { return sm_; }
  bool free_time() const noexcept { return free_time_; }
  long num_variables() const noexcept { return (N_ + 1) * n_ + N_ * sm_ + (free_time_ ? 1 : 0); }
  long num_equations() const noexcept { return (N_ + 1) * n_; }
  const variational::VariationalIntegrator& integrator() const noexcept { return vi_; }

  /// The block of equations [e_begin, e_end) (0 ≤ e_begin < e_end ≤ N + 1); evaluate() and
  /// sparsity() take only blocks made here (they check).
  Block block(long e_begin, long e_end) const;
  /// Rows ((e_end − e_begin)·n) and columns (its q's · n + its u's · s·m, + 1 for h when the time
  /// is free) of a block's Jacobian.
  static int rows(const Block& b, int n) noexcept { return static_cast<int>((b.e_end - b.e_begin) * n); }
  int rows(const Block& b) const noexcept { return rows(b, n_); }
  int cols(const Block& b) const noexcept {
    return static_cast<int>((b.q_end - b.q_begin) * n_ + (b.u_end - b.u_begin) * sm_ + (free_time_ ? 1 : 0));
  }
  /// The residuals c_e of the block (rows) and their Jacobian in the block's variables (rows × cols,
  /// row-major, dense; zero off the sparsity pattern) from those variables' values: q (q_end −
  /// q_begin rows of n), u (u_end − u_begin rows of s·m) and the step h (0: the integrator's; the
  /// last column of jac is ∂c/∂h when the time is free). `jac` may be null. Allocates nothing.
  void evaluate(const Block& b, const double* q, const double* u, double* c, double* jac, double h = 0.0) const;
  /// Where evaluate()'s Jacobian may be non-zero (row, column): dense n×n blocks on the three-step
  /// band, dense n×m blocks for the control samples each p± sees (midpoint: the step's one sample;
  /// trapezoid: p⁻ the first, p⁺ the last), and the h column when the time is free. A superset of
  /// the non-zeros: a force's own zeros (joint torques: ∂f/∂u = I) are not known here.
  std::vector<std::pair<int, int>> sparsity(const Block& b) const;
  /// Dimension of a step's variables x_k = (q_k, q_{k+1}, u_k[, h]): 2n + s·m (+ 1).
  int step_variables() const noexcept { return 2 * n_ + sm_ + (free_time_ ? 1 : 0); }
  /// The Hessian of λᵀc over the whole problem, as N dense step blocks (step_variables()² each,
  /// row-major, into `blocks`): block k is ∇²_{x_k} of step k's terms λ_{k+1}·p⁺_k − λ_k·p⁻_k, with
  /// the boundary terms λ_0·D₂L(q_0, q̇⁰) (in block 0) and −λ_N·D₂L(q_N, q̇ᵀ) (in block N − 1) —
  /// central differences (step 6e-6 relative) of the analytic gradients. q: (N + 1)·n, u: N·s·m,
  /// λ: (N + 1)·n, h: the step (0: the integrator's). For Newton-type solvers with the exact
  /// Lagrangian Hessian.
  void lagrangian_hessian(const double* q, const double* u, double h, const double* lambda, double* blocks) const;
  /// Weights w of the control effort ∫ Σ_j R_j u_j² dt ≈ Σ_i w_i u_i² over the stacked controls
  /// (N·s·m), by the scheme's quadrature (w = h b_l R_j: of the discrete Lagrangian's order 2) at
  /// the integrator's h (w/h is the same for any h). R: m positive weights (empty: all 1).
  Eigen::VectorXd effort_weights(const Eigen::VectorXd& R = Eigen::VectorXd()) const;

 private:
  void check(const Block& b) const;
  const variational::VariationalIntegrator& vi_;
  long N_;
  int n_, sm_;
  bool free_time_;
  JointVector qd0_, qdT_;
};

}  // namespace screwkit::dmoc
