// Rigid-body dynamics of a serial chain in screw form (Selig & Wu §V, eq. 29). Base-frame
// algorithms: accuracy is relative to the moments about the base origin, so keep the base near the
// arm (forward dynamics loses ~1e-9 relative at 100 m from it).
//   A_ij(θ) θ̈_j + B_ijk(θ) θ̇_j θ̇_k + b_i θ̇_i − τ_g,i(θ) = τ_i,
// everything in the base ("space") frame: joint screws s_i(θ), link spatial inertias N_l(θ) =
// Ad(h_l)⁻ᵀ N_l(0) Ad(h_l)⁻¹ with h_l = exp(θ_1 S_1) … exp(θ_l S_l), twists [ω; v], wrenches [M; F].
#pragma once

#include "screwkit/kinematics/chain.hpp"
#include "screwkit/types.hpp"

namespace screwkit::dynamics {

/// Spatial inertia about the frame origin, wrench = N twist: N = [[I_c + m ĉĉᵀ, m ĉ], [m ĉᵀ, m 1]].
Mat6 spatial_inertia(double mass, const Vec3& com, const Mat3& inertia_com) noexcept;

/// A rigid body's inertia in the base frame: mass m, first moment h = m c (c the centre of mass) and
/// rotational inertia I_o about the base origin. Sums of bodies are composite bodies.
/// Uninitialised by default (arrays of them sit in hot paths); zero() is the empty body.
struct BodyInertia {
  double m;
  Vec3 h;
  Mat3 I;
  static BodyInertia zero() noexcept { return {0.0, Vec3::Zero(), Mat3::Zero()}; }
  /// Momentum wrench N V = [I_o ω + h × v; m v − h × ω].
  Wrench operator*(const Twist& V) const noexcept {
    const Vec3 w = V.head<3>(), v = V.tail<3>();
    Wrench out;
    out.head<3>() = I * w + h.cross(v);
    out.tail<3>() = m * v - h.cross(w);
    return out;
  }
  BodyInertia& operator+=(const BodyInertia& o) noexcept {
    m += o.m, h += o.h, I += o.I;
    return *this;
  }
};

/// Everything the dynamics needs from one forward-kinematics pass at θ.
struct KinematicState {
  Jacobian S;                      ///< current joint screws s_i(θ) (the space Jacobian), 6×n
  Mat4 T_ee;                       ///< T_base_ee(θ)
  BodyInertia links[kMaxDof];      ///< link inertias in the base frame at θ
};

/// The dynamics of a Chain (its link inertias, joint damping and armature) in a uniform gravity
/// field. Immutable; every query is const, allocation-free and thread-safe.
class Dynamics {
 public:
  /// gravity: the gravity acceleration in the base frame (m/s²), e.g. (0, 0, −9.81).
  explicit Dynamics(Chain chain, const Vec3& gravity = Vec3(0.0, 0.0, -9.81));

  const Chain& chain() const noexcept { return chain_; }
  const Vec3& gravity() const noexcept { return gravity_; }
  int dof() const noexcept { return chain_.dof(); }

  /// Screws, end-effector pose and base-frame link inertias at θ (one pass along the chain).
  KinematicState state(const Eigen::Ref<const Eigen::VectorXd>& q) const;

  /// A_ij = s_iᵀ C_max(i,j) s_j + armature_i δ_ij, C_k = Σ_{l≥k} N_l (composite rigid bodies, space frame).
  JointMatrix mass_matrix(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  /// The same at a state from this model's state() (throws std::invalid_argument for another size).
  JointMatrix mass_matrix(const KinematicState& st) const;
  /// Coriolis and centrifugal forces B_ijk θ̇_j θ̇_k = C(θ, θ̇) θ̇ (Drake's CalcBiasTerm): Newton–Euler at θ̈ = 0, no gravity.
  JointVector bias(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd) const;
  /// Generalised gravity forces τ_g = −∂V/∂θ (Drake's CalcGravityGeneralizedForces).
  JointVector gravity_forces(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  /// Recursive Newton–Euler in the space frame: τ = A θ̈ + C θ̇ + b θ̇ − τ_g, from the link twists
  /// V_l = Σ_{i≤l} s_i θ̇_i, accelerations V̇_l = V̇_{l−1} + s_l θ̈_l + [V_l, s_l] θ̇_l (V̇_0 = [0; −g]),
  /// link wrenches F_l = N_l V̇_l − ad(V_l)ᵀ N_l V_l and τ_i = s_iᵀ Σ_{l≥i} F_l.
  JointVector inverse_dynamics(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                               const Eigen::Ref<const Eigen::VectorXd>& qdd) const;
  /// The same at a state from this model's state(); gravity and damping included when
  /// `with_gravity` / `with_damping`. Throws std::invalid_argument when the sizes do not match.
  JointVector inverse_dynamics(const KinematicState& st, const Eigen::Ref<const Eigen::VectorXd>& qd,
                               const Eigen::Ref<const Eigen::VectorXd>& qdd, bool with_gravity = true,
                               bool with_damping = true) const;
  /// Forward dynamics θ̈ = A⁻¹ (τ − C θ̇ − b θ̇ + τ_g) (Cholesky of A). Throws std::domain_error when
  /// A is not positive definite to working precision (smallest Cholesky pivot² < 1e-12 × largest:
  /// e.g. a link with no inertia about its joint axis and no armature).
  JointVector forward_dynamics(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                               const Eigen::Ref<const Eigen::VectorXd>& tau) const;
  /// Kinetic energy ½ θ̇ᵀ A θ̇ = ½ Σ_l V_lᵀ N_l V_l + ½ Σ_i armature_i θ̇_i².
  double kinetic_energy(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd) const;
  /// Potential energy V = −Σ_l m_l gᵀ c_l(θ) (zero with every centre of mass at the base origin).
  double potential_energy(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  /// ∂A/∂θ_k into dA[0..n−1] (k = 1..n). For i ≤ j: 0 if k < i; [s_i, s_k]ᵀ C_j s_j if i ≤ k ≤ j;
  /// [s_i, s_k]ᵀ C_k s_j + s_iᵀ C_k [s_j, s_k] if k > j (from ∂s_j/∂θ_k = [s_k, s_j], k < j).
  void mass_matrix_derivatives(const Eigen::Ref<const Eigen::VectorXd>& q, JointMatrix* dA) const;
  /// Christoffel symbols of eq. (29): B[i](j, k) = ½ (∂A_ij/∂θ_k + ∂A_ik/∂θ_j − ∂A_jk/∂θ_i), so that
  /// Σ_jk B_ijk θ̇_j θ̇_k = C(θ, θ̇) θ̇. (Not a hot path: allocates its n ∂A/∂θ_k on the heap.)
  void coriolis_coefficients(const Eigen::Ref<const Eigen::VectorXd>& q, JointMatrix* B) const;

 private:
  void check(const Eigen::Ref<const Eigen::VectorXd>& v, const char* what) const;
  Chain chain_;
  Vec3 gravity_;
};

}  // namespace screwkit::dynamics
