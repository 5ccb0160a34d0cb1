// Space curves for interpolated rigid-body motions (Selig & Wu §III–IV): p(t) with its first three
// derivatives, the arc-length speed, curvature and torsion.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "screwkit/types.hpp"

namespace screwkit::motion {

/// p(t) and its first four derivatives ṗ, p̈, p⃛, p⁗ (the fourth for the derivative of the torsion).
struct CurveJet {
  Vec3 p, d1, d2, d3, d4;
};

/// Arc-length speed v = |ṗ|, curvature κ = |ṗ × p̈| / v³ and torsion τ = (ṗ × p̈)·p⃛ / |ṗ × p̈|².
struct FrenetScalars {
  double v, kappa, tau;
};

/// v, κ, τ from a jet (Frenet–Serret); κ = τ = 0 where |ṗ × p̈| ≤ 1e-9 |ṗ| |p̈| (straight to
/// rounding: τ undefined there).
FrenetScalars frenet_scalars(const CurveJet& j) noexcept;

/// A parametrised space curve on [t_begin, t_end] (evaluation outside extends the end pieces);
/// users add their own by implementing jet().
class Curve {
 public:
  virtual ~Curve() = default;
  /// p, ṗ, p̈, p⃛, p⁗ at t.
  virtual CurveJet jet(double t) const noexcept = 0;
  virtual double t_begin() const noexcept = 0;
  virtual double t_end() const noexcept = 0;
};

/// p(t) = Σ_i c_ki (t − b_k)^i on [b_k, b_{k+1}] (piece k; coefficient column i of coeffs[k]).
class PiecewisePolynomial : public Curve {
 public:
  using Coeffs = Eigen::Matrix<double, 3, Eigen::Dynamic>;
  /// breaks b_0 < … < b_m (m ≥ 1 pieces), one 3 × (degree + 1) coefficient block per piece, all
  /// finite. Throws std::invalid_argument otherwise.
  PiecewisePolynomial(std::vector<double> breaks, std::vector<Coeffs> coeffs);
  CurveJet jet(double t) const noexcept override;
  double t_begin() const noexcept override { return breaks_.front(); }
  double t_end() const noexcept override { return breaks_.back(); }
  const std::vector<double>& breaks() const noexcept { return breaks_; }
  const std::vector<Coeffs>& coeffs() const noexcept { return coeffs_; }

 private:
  std::vector<double> breaks_;
  std::vector<Coeffs> coeffs_;
};

/// End conditions of a cubic spline.
enum class SplineEnd { Natural, Clamped };

/// The C² cubic spline through points[i] at parameters t[i] (increasing, ≥ 2 points): natural
/// (p̈ = 0 at both ends) or clamped (ṗ = d_begin, d_end there); the tridiagonal system for the knots'
/// second derivatives solved by the Thomas algorithm (diagonally dominant). Throws
/// std::invalid_argument on non-increasing or non-finite input.
PiecewisePolynomial cubic_spline(const std::vector<double>& t, const std::vector<Vec3>& points,
                                 SplineEnd end = SplineEnd::Natural, const Vec3& d_begin = Vec3::Zero(),
                                 const Vec3& d_end = Vec3::Zero());

/// The circular helix p(t) = R (r cos t, r sin t, h t) + o about the z axis of the frame (R, o)
/// (default: the base frame) on [t_begin, t_end]: v = √(r² + h²), κ = r / (r² + h²), τ = h / (r² + h²).
class Helix : public Curve {
 public:
  /// r > 0, finite h, t_begin < t_end, a rigid frame. Throws std::invalid_argument otherwise.
  Helix(double radius, double pitch, double t_begin, double t_end, const Mat4& frame = Mat4::Identity());
  CurveJet jet(double t) const noexcept override;
  double t_begin() const noexcept override { return t0_; }
  double t_end() const noexcept override { return t1_; }
  double radius() const noexcept { return r_; }
  double pitch() const noexcept { return h_; }
  const Mat4& frame() const noexcept { return frame_; }

 private:
  double r_, h_, t0_, t1_;
  Mat4 frame_;
};

}  // namespace screwkit::motion
