// Mechanical Lagrangians L(q, v) with their first and second derivatives, for variational
// integrators (Ober-Blöbaum, Junge & Marsden §1) and DMOC: a serial chain's
// L = ½ vᵀ A(q) v − V(q) in screw form, and small systems with closed forms for validation.
#pragma once

#include "screwkit/dynamics/dynamics.hpp"
#include "screwkit/types.hpp"

namespace screwkit::variational {

/// L and its derivatives at one (q, v): gradients L_q = ∂L/∂q, L_v = ∂L/∂v and, when asked for,
/// the Hessian blocks L_qq, L_qv (row i, column j: ∂²L/∂q_i∂v_j) and L_vv.
struct LagrangianJet {
  double L = 0.0;
  JointVector Lq, Lv;
  JointMatrix Lqq, Lqv, Lvv;
};

/// A Lagrangian on TQ = Rⁿ × Rⁿ. Implement eval() to add your own system in C++.
class Lagrangian {
 public:
  virtual ~Lagrangian() = default;
  virtual int dof() const noexcept = 0;
  /// L, L_q, L_v at (q, v); with `second`, also L_qq, L_qv, L_vv.
  virtual void eval(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                    LagrangianJet& out, bool second) const = 0;
  /// Legendre transform p = ∂L/∂v (q, v).
  JointVector momentum(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v) const;
  /// The v with ∂L/∂v (q, v) = p (Newton on L_vv; one step for a mechanical L, linear in v).
  JointVector velocity(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& p) const;
  /// Energy E = ∂L/∂v · v − L at (q, v), and the Hamiltonian H(q, p) = E(q, velocity(q, p)).
  double energy(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v) const;
  double hamiltonian(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& p) const;
};

/// A serial chain: L = ½ vᵀ A(q) v − V(q) with gravity and armature (damping is a force, not
/// part of L). With link twists V_l = Σ_{i≤l} s_i v_i, momenta P_k = Σ_{l≥k} N_l V_l, composite
/// inertias C_k = Σ_{l≥k} N_l and b_k = [s_k, V_k] (= −ṡ_k):
///   ∂T/∂q_k = −P_k · b_k,  ∂T/∂v_j = s_j · P_j (+ armature),
///   ∂²T/∂q_k∂v_j = −(C_max(k,j) s_j) · b_k + [j ≤ k] P_k · [s_j, s_k],
///   ∂²T/∂q_k∂q_m = b_Lᵀ C_L b_E + P_L · [s_L, b_E]  (L = max(k, m), E = min(k, m)),
/// all in O(n²) from the joint screws' brackets (no second derivatives of A are formed).
class ChainLagrangian : public Lagrangian {
 public:
  explicit ChainLagrangian(dynamics::Dynamics dynamics) : dyn_(std::move(dynamics)) {}
  int dof() const noexcept override { return dyn_.dof(); }
  void eval(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v, LagrangianJet& out,
            bool second) const override;
  const dynamics::Dynamics& dynamics() const noexcept { return dyn_; }

 private:
  dynamics::Dynamics dyn_;
};

/// n uncoupled oscillators L = ½ Σ m v_i² − ½ Σ k q_i².
class HarmonicOscillator : public Lagrangian {
 public:
  HarmonicOscillator(double mass, double stiffness, int n = 1);
  int dof() const noexcept override { return n_; }
  void eval(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v, LagrangianJet& out,
            bool second) const override;

 private:
  double m_, k_;
  int n_;
};

/// A planar pendulum, point mass m on a massless rod of length l, angle q from the downward
/// vertical: L = ½ m l² v² + m g l cos q.
class Pendulum : public Lagrangian {
 public:
  Pendulum(double mass, double length, double gravity = 9.81);
  int dof() const noexcept override { return 1; }
  void eval(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v, LagrangianJet& out,
            bool second) const override;

 private:
  double m_, l_, g_;
};

/// A planar double pendulum of point masses m1, m2 on massless rods l1, l2, absolute angles from
/// the downward vertical: L = ½ (m1 + m2) l1² v1² + ½ m2 l2² v2² + m2 l1 l2 v1 v2 cos(q1 − q2)
/// + (m1 + m2) g l1 cos q1 + m2 g l2 cos q2.
class DoublePendulum : public Lagrangian {
 public:
  DoublePendulum(double m1, double m2, double l1, double l2, double gravity = 9.81);
  int dof() const noexcept override { return 2; }
  void eval(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v, LagrangianJet& out,
            bool second) const override;

 private:
  double m1_, m2_, l1_, l2_, g_;
};

/// The planar Kepler problem in polar coordinates q = (r, φ): L = ½ m (ṙ² + r² φ̇²) + γM m / r.
/// φ is cyclic: its momentum m r² φ̇ (the angular momentum) is conserved.
class KeplerPolar : public Lagrangian {
 public:
  explicit KeplerPolar(double mass = 1.0, double gm = 1.0);
  int dof() const noexcept override { return 2; }
  void eval(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v, LagrangianJet& out,
            bool second) const override;

 private:
  double m_, gm_;
};

}  // namespace screwkit::variational
