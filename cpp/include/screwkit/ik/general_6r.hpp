// Inverse kinematics of a general 6R chain by Raghavan–Roth elimination (Roth's slides; the
// determinant solved on the circle, or Manocha–Canny's eigenvalue form): all real solutions, up to 16.
#pragma once

#include <Eigen/Core>

#include "screwkit/kinematics/chain.hpp"

namespace screwkit::ik {

/// How General6R finds θ3 from the 12 × 12 matrix polynomial M (both then share the rest).
enum class General6RMethod {
  Determinant,  ///< det M(θ3) as a degree-8 trigonometric polynomial, interpolated and solved on the circle
  Eigenvalues,  ///< the 24 × 24 companion (or, M2 ill-conditioned, QZ) eigenvalues of M(x3), x3 = tan(θ3'/2)
};

/// General 6R inverse kinematics. With joint frames F_i (z along axis i at home), the chain is
/// T = G1 Rz(θ1) G2 Rz(θ2) … G6 Rz(θ6) G7, so Rz(θ3) G4 Rz(θ4) G5 Rz(θ5) G6 = G3⁻¹ Rz(−θ2) G2⁻¹
/// Rz(−θ1) G1⁻¹ T G7⁻¹ Rz(−θ6); its third and fourth columns l, p are free of θ6. These 6
/// equations and the 8 made from them (p·p, p·l, p × l, (p·p) l − 2 (p·l) p) read
/// A(θ3) X45 = B X12 with X45 = (s4 s5, s4 c5, c4 s5, c4 c5, s4, c4, s5, c5, 1), X12 likewise in
/// θ1, θ2 (without the 1), A = A0 + c3 A1 + s3 A2 (14 × 9) and B (14 × 8). The coefficients are
/// fitted exactly from samples of the two sides on a grid of angles (left once per chain, right per
/// pose). The left null space of B removes X12: 6 equations in X45; the half-angle tangents of
/// θ4, θ5 (measured from fixed offsets) and one more set multiplied by x4 give M(θ3) m = 0
/// (12 × 12, m the monomials x4^i x5^j, i ≤ 3, j ≤ 2, M = M0 + cos θ3' M1 + sin θ3' M2).
/// θ3 (Determinant, the default): det M(θ3') is a trigonometric polynomial of degree 8 (the
/// half-angle form's factor (1 + x3²)^4 divided out), interpolated from 17 values computed by an LU
/// that skips M's zero blocks, its real roots isolated on the circle (poly::trig_real_roots); where
/// it cannot resolve a root cluster (|det| within rounding of zero over an interval) or a root's
/// null vector is not a monomial vector, the pose is redone by the eigenvalues (Eigenvalues: the
/// 24 × 24 companion matrix of M(x3) = M0 + x3 M1 + x3² M2, x3 = tan(θ3'/2), or its QZ pencil when
/// M2 is ill-conditioned). m is the null vector of M(θ3) by inverse iteration (two vectors and a
/// quadratic for two solutions sharing θ3); θ4, θ5 from ratios of m, θ1, θ2 from B X12 = A X45,
/// θ6 from the remaining rotation; each candidate is Newton-polished on fk and kept when fk
/// matches T to 1e-10 (position relative to the reach, rotation in rad).
class General6R {
 public:
  /// Throws std::invalid_argument unless the chain has 6 revolute joints and the elimination is
  /// regular for it: three fixed probe poses must give back their angles (special geometry, e.g.
  /// the intersecting and parallel axes of Pieper and UR arms, makes B or the pencil singular).
  explicit General6R(const Chain& chain, General6RMethod method = General6RMethod::Determinant);

  /// All real solutions for T (angles in (−π, π], limits not applied), at most 16, distinct to
  /// 1e-7; writes min(k, capacity) rows of 6 to out and returns k.
  int solve(const Mat4& T, double* out, int capacity) const;

  const Chain& chain() const noexcept { return chain_; }
  General6RMethod method() const noexcept { return method_; }

 private:
  Chain chain_;
  Mat4 G_[7];                           // translations in units of scale_
  double offset_[3];                    // θ3, θ4, θ5 = half-angle variable + offset
  double offset_cos_[3], offset_sin_[3];
  Mat4 E6s_, E6c_;                      // G7⁻¹ Rz(θ6) G7 = I + sin θ6 E6s_ + (1 − cos θ6) E6c_ (chain units)
  Eigen::Matrix<double, 14, 27> left_;  // (1, c3', s3') ⊗ X45' coefficients of the 14 left quantities
  Eigen::Matrix<double, 14, 27> leftK_;  // the same in the monomials of the half-angle tangents x4, x5
  double scale_;                        // the reach: the length unit inside, and of the tolerance
  General6RMethod method_;
};

}  // namespace screwkit::ik
