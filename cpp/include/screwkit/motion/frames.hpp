// Rigid motions along a space curve (Selig & Wu §III–IV): the Frenet–Serret and the Bishop
// (rotation-minimising) frames, with their velocity screws and the screws' derivatives.
#pragma once

#include <vector>

#include "screwkit/motion/curve.hpp"

namespace screwkit::motion {

/// A rigid motion's pose g(t), velocity screw q = ġ g⁻¹ as the twist [ω; v] and its derivative q̇.
struct MotionSample {
  Mat4 g;
  Twist q, q_dot;
};

/// q = (ω, ṗ − ω × p) and q̇ = (ω̇, p̈ − ω̇ × p − ω × ṗ) of the motion (R, p) with angular velocity ω.
MotionSample screw_sample(const Mat3& R, const CurveJet& j, const Vec3& w, const Vec3& w_dot) noexcept;

/// A rigid motion sampled by its pose, velocity screw and the screw's derivative at t.
class Motion {
 public:
  virtual ~Motion() = default;
  virtual MotionSample sample(double t) const = 0;
  /// The parameter range [t_begin, t_end] on which sample() is defined (outside: it throws).
  virtual double t_begin() const noexcept = 0;
  virtual double t_end() const noexcept = 0;
};

/// Frenet–Serret motion (§III): R = [t n b] (t = ṗ/v, b = ṗ × p̈ / |ṗ × p̈|, n = b × t), Darboux
/// vector ω = vτ t + vκ b, ω̇ = (vτ)˙ t + (vκ)˙ b. The curve must outlive the motion.
class FrenetMotion : public Motion {
 public:
  explicit FrenetMotion(const Curve& curve) : curve_(curve) {}
  /// Throws std::invalid_argument naming t where the frame is undefined (|ṗ × p̈| ≤ 1e-9 |ṗ| |p̈|:
  /// κ → 0, a straight stretch or an inflection), or t outside the curve's range.
  MotionSample sample(double t) const override;
  double t_begin() const noexcept override { return curve_.t_begin(); }
  double t_end() const noexcept override { return curve_.t_end(); }

 private:
  const Curve& curve_;
};

/// Bishop motion (§IV): R = [t n1 n2] with ṫ = v k1 n1 + v k2 n2, ṅ1 = −v k1 t, ṅ2 = −v k2 t, so
/// ω = t × ṫ = −v k2 n1 + v k1 n2 (no component along t) and ω̇ = t × ẗ, from the curve's jet; the
/// normal n1 is parallel-transported, ṅ1 = −(ṫ · n1) t, by RK4 with steps chosen so that one step
/// and two half steps agree to `tol` (a local tolerance, ≥ 1e-14: the error grows with the number
/// of steps, ~1e-12 over 1 500 of them; kept, and the sample at t integrated from the knot before
/// it), so it is defined through inflection points (κ = 0). The curve must outlive the motion.
class BishopMotion : public Motion {
 public:
  /// n1 at t_begin: `normal0` made perpendicular to t and unit. Throws std::invalid_argument when
  /// normal0 is not finite or parallel to t, the range is empty, or the curve is not regular (ṗ = 0).
  BishopMotion(const Curve& curve, const Vec3& normal0, double tol = 1e-13);
  /// Throws std::invalid_argument for t outside [t_begin, t_end].
  MotionSample sample(double t) const override;
  double t_begin() const noexcept override { return knots_.front(); }
  double t_end() const noexcept override { return knots_.back(); }
  /// The integration knots and n1 there (for inspection).
  const std::vector<double>& knots() const noexcept { return knots_; }
  const std::vector<Vec3>& normals() const noexcept { return normals_; }

 private:
  Vec3 step(double s, const Vec3& n, double h) const;  // one RK4 step of ṅ1 = −(ṫ · n1) t
  const Curve& curve_;
  std::vector<double> knots_;
  std::vector<Vec3> normals_;
};

/// The Frenet normal at t where it is defined, else the unit vector closest to e_x (or e_y) that is
/// perpendicular to the tangent: a default initial normal for BishopMotion.
Vec3 default_normal(const Curve& curve, double t);

}  // namespace screwkit::motion
