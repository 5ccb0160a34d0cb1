// Projection-based interpolation of rigid motions (Selig & Wu §VI): Belta–Kumar's affine
// interpolation projected by the polar decomposition, and Hofer–Pottmann–Ravani's least-squares fit
// of interpolated body points, with the velocity screws from the differentiated polar decomposition.
#pragma once

#include <vector>

#include "screwkit/motion/frames.hpp"

namespace screwkit::motion {

/// Interpolating functions f_i(t), t ∈ [0, 1], i = 1 … n (each family sums to 1).
enum class Basis {
  Bernstein,  ///< Bézier: C(n−1, i) tⁱ (1 − t)^{n−1−i}
  BSpline,    ///< cubic B-splines on clamped uniform knots (n ≥ 4)
  Lagrange,   ///< Lagrange polynomials on the nodes i / (n − 1) (interpolating)
};

/// f_i(t), ḟ_i(t), f̈_i(t) of the basis (n functions) into f[0..2][0..n−1].
void basis_functions(Basis basis, int n, double t, std::vector<double> (&f)[3]);

/// The motion g(t) = (R(t), d(t)), t ∈ [0, 1], through or near poses (R_i, t_i): with M = Σ f_i R_i
/// and T = Σ f_i t_i, R is the rotation of the polar decomposition M W = R S (S symmetric positive
/// definite) and d = T + (M − R) c. Belta–Kumar: W symmetric positive definite, c = 0.
/// Hofer–Pottmann–Ravani for body points a_j: the least-squares rigid fit of the interpolated
/// points Σ f_i (R_i a_j + t_i), i.e. W = Σ (a_j − c)(a_j − c)ᵀ with c the centroid; the two coincide
/// for points centred at the origin with W = Σ a_j a_jᵀ (the regular tetrahedron of eq. (45): W = I).
/// Velocities: Ω = RᵀṘ from S Ω + Ω S = RᵀȦ − ȦᵀR, i.e. ((tr S) I − S) ω_b = vee(RᵀȦ − ȦᵀR).
class ProjectedMotion : public Motion {
 public:
  /// Belta–Kumar. Throws std::invalid_argument unless ≥ 2 rigid poses (≥ 4 for B-splines) and W
  /// symmetric positive definite.
  ProjectedMotion(std::vector<Mat4> poses, Basis basis, const Mat3& W);
  /// Hofer–Pottmann–Ravani. Throws std::invalid_argument unless ≥ 4 points, not coplanar.
  static ProjectedMotion from_points(std::vector<Mat4> poses, Basis basis, const std::vector<Vec3>& points);
  /// Throws std::invalid_argument naming t where det M W ≤ 0 (no nearby rotation) or t ∉ [0, 1].
  MotionSample sample(double t) const override;
  double t_begin() const noexcept override { return 0.0; }
  double t_end() const noexcept override { return 1.0; }
  const Mat3& W() const noexcept { return W_; }
  const Vec3& centre() const noexcept { return c_; }

 private:
  ProjectedMotion(std::vector<Mat4> poses, Basis basis, const Mat3& W, const Vec3& c);
  std::vector<Mat4> poses_;
  Basis basis_;
  Mat3 W_;
  Vec3 c_;
};

}  // namespace screwkit::motion
