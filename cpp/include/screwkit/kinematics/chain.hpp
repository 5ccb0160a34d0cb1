// Serial chains of revolute and prismatic joints in product-of-exponentials form (Selig & Wu §II):
//   T_base_ee(q) = exp(q1 S1) … exp(qn Sn) M,
// with S_i the home joint screws in the base frame and M the home end-effector pose.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "screwkit/types.hpp"

namespace screwkit {

enum class JointType : std::uint8_t { Revolute, Prismatic };

/// Inertial parameters of one link, in that link's frame.
struct LinkInertia {
  double mass = 0.0;
  Vec3 com = Vec3::Zero();          ///< centre of mass p_LLcm_L
  Mat3 inertia = Mat3::Zero();      ///< rotational inertia about the centre of mass, in L
};

enum class DHConvention : std::uint8_t { Standard, Modified };

/// Denavit–Hartenberg parameters of one joint. Standard: T_{i-1,i} = Rz(θ) Tz(d) Tx(a) Rx(α);
/// modified (Craig): T_{i-1,i} = Rx(α) Tx(a) Rz(θ) Tz(d), the row holding α_{i-1}, a_{i-1}.
/// θ = q + theta_offset for a revolute joint, d = q + d for a prismatic one.
struct DHRow {
  double a = 0.0, alpha = 0.0, d = 0.0, theta_offset = 0.0;
  JointType type = JointType::Revolute;
};

/// A serial chain: an immutable model. All kinematic queries are const, allocation-free and
/// thread-safe. Frames: "space" = base frame, "body" = end-effector frame.
class Chain {
 public:
  /// Builds a chain from home screws S_i = [ω; v] (base frame), home pose M = T_base_ee(0) and joint
  /// types. Revolute: |ω| = 1, ω·v = 0. Prismatic: ω = 0, |v| = 1. `link_frames` are the home poses
  /// T_base_Li(0) of the link frames (empty: each link frame sits on its joint axis, base-aligned).
  /// Throws std::invalid_argument on inconsistent input.
  Chain(const std::vector<Twist>& screws, const Mat4& home, const std::vector<JointType>& types,
        const std::vector<Mat4>& link_frames = {});

  /// Chain from DH rows; T_base_ee(0) = base · Π T_{i-1,i}(0) · tool; link frame i is DH frame i.
  static Chain from_dh(const std::vector<DHRow>& rows, DHConvention convention,
                       const Mat4& base = Mat4::Identity(), const Mat4& tool = Mat4::Identity());

  int dof() const noexcept { return static_cast<int>(screws_.size()); }
  const std::vector<Twist>& screws_home() const noexcept { return screws_; }
  const Mat4& home() const noexcept { return home_; }
  const std::vector<JointType>& joint_types() const noexcept { return types_; }
  const std::vector<Mat4>& link_frames_home() const noexcept { return link_frames_; }
  const Eigen::VectorXd& lower() const noexcept { return lower_; }
  const Eigen::VectorXd& upper() const noexcept { return upper_; }
  const std::vector<LinkInertia>& inertias() const noexcept { return inertias_; }
  /// Viscous joint damping b_i (N·m·s/rad or N·s/m): the joint force −b_i q̇_i. Default 0.
  const Eigen::VectorXd& damping() const noexcept { return damping_; }
  /// Armature (reflected rotor inertia, kg·m² or kg) added to the mass matrix diagonal. Default 0.
  const Eigen::VectorXd& armature() const noexcept { return armature_; }
  const std::string& name() const noexcept { return name_; }

  /// A copy with joint limits (default: [−π, π] revolute, (−∞, ∞) prismatic). Throws
  /// std::invalid_argument unless lower ≤ upper, lower < ∞ and upper > −∞.
  Chain with_limits(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) const;
  /// A copy with link inertias (mass ≥ 0, symmetric positive semi-definite inertia obeying the
  /// triangle inequality, zero inertia when the mass is zero). Throws std::invalid_argument otherwise.
  Chain with_inertias(const std::vector<LinkInertia>& inertias) const;
  /// A copy with joint damping and armature (n each, finite, ≥ 0). Throws std::invalid_argument otherwise.
  Chain with_joint_dynamics(const Eigen::VectorXd& damping, const Eigen::VectorXd& armature) const;
  /// A copy with a name.
  Chain with_name(std::string name) const;

  /// T_base_ee(q) = exp(q1 S1) … exp(qn Sn) M.
  Mat4 fk(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  /// T_base_Li(q) = exp(q1 S1) … exp(qi Si) T_base_Li(0), i = 1..n, written to out[0..n-1].
  void link_poses(const Eigen::Ref<const Eigen::VectorXd>& q, Mat4* out) const;
  /// Current joint screws S_i(q) = Ad(exp(q1 S1) … exp(q_{i-1} S_{i-1})) S_i: the space Jacobian.
  Jacobian jacobian_space(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  /// Body Jacobian J_b = Ad(T_base_ee⁻¹) J_s: twist of the end effector in its own frame.
  Jacobian jacobian_body(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  /// J_s, T_base_ee and the link poses T_base_Li(q) (into link_poses[0..n-1]) in one pass.
  Jacobian jacobian_space(const Eigen::Ref<const Eigen::VectorXd>& q, Mat4& T_base_ee, Mat4* link_poses) const;
  /// Space Jacobian and end-effector pose in one pass.
  Jacobian jacobian_space(const Eigen::Ref<const Eigen::VectorXd>& q, Mat4& T_base_ee) const;
  /// T_base_ee (and J_s into *J_space when given) at the joint angles with cosines cos_q[i] and
  /// sines sin_q[i] (n each): fk without trigonometric calls, for solvers that have them. Throws
  /// std::invalid_argument unless every joint is revolute.
  Mat4 fk_cos_sin(const double* cos_q, const double* sin_q, Jacobian* J_space = nullptr) const;
  /// Selig & Wu §II: dS_j/dt = Σ_{i<j} q̇_i [S_i, S_j]; the columns of dJ_s/dt.
  Jacobian screw_rates(const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& qd) const;
  /// Velocity (base frame) of the point with coordinates p_ee in the end-effector frame:
  /// ṗ = Σ q̇_i S_i p.
  Vec3 point_velocity(const Eigen::Ref<const Eigen::VectorXd>& q,
                      const Eigen::Ref<const Eigen::VectorXd>& qd, const Vec3& p_ee) const;
  /// Corrected point acceleration, Selig & Wu §II:
  /// p̈ = {Σ q̈_i S_i + q̇_i² S_i² + 2 Σ_{i<j} q̇_i q̇_j S_i S_j} p (4×4 screws on the homogeneous point).
  Vec3 point_acceleration(const Eigen::Ref<const Eigen::VectorXd>& q,
                          const Eigen::Ref<const Eigen::VectorXd>& qd,
                          const Eigen::Ref<const Eigen::VectorXd>& qdd, const Vec3& p_ee) const;

 private:
  // exp(q S_i) = J_i Z(q) J_i⁻¹ with J_i a frame whose z axis is joint i's axis, so that
  // T(q) = L_1 Z(q1) L_2 Z(q2) … L_n Z(qn) L_{n+1}, L_i = J_{i-1}⁻¹ J_i, L_{n+1} = J_n⁻¹ M.
  void check_q(const Eigen::Ref<const Eigen::VectorXd>& v, const char* what) const;
  // Walks the chain to T = T_base_ee; calls visit(i, T_i) with the pose of joint frame J_i (after
  // Z(q_i)): revolute joint i by cos c[i] and sin s[i], prismatic joint i by q[i].
  template <class Visit>
  void walk(const double* c, const double* s, const double* q, Mat4& T, Visit&& visit) const;
  // The same at q (checked for size).
  template <class Visit>
  void walk(const Eigen::Ref<const Eigen::VectorXd>& q, Mat4& T, Visit&& visit) const;

  std::vector<Twist> screws_;
  Mat4 home_;
  std::vector<JointType> types_;
  std::vector<Mat4> link_frames_;
  Eigen::VectorXd lower_, upper_;
  std::vector<LinkInertia> inertias_;
  Eigen::VectorXd damping_, armature_;
  std::string name_;
  std::vector<Mat4> steps_;            // L_1 … L_{n+1}
  std::vector<Mat4> link_from_joint_;  // J_i⁻¹ T_base_Li(0)
};

/// J̇_s q̇ = Σ_{j<k} q̇_j q̇_k [S_j, S_k] = Σ_k q̇_k [V_{k−1}, S_k], V_{k−1} = Σ_{j<k} q̇_j S_j, from
/// the current screws S (the columns of J_s(q)): the velocity-product term of Selig & Wu §II.
Twist jacobian_dot_times(const Jacobian& S, const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept;


}  // namespace screwkit
