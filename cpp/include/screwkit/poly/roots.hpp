// Real roots of low-degree univariate polynomials, for closed-form inverse kinematics.
#pragma once

namespace screwkit::poly {

/// Real roots of c[0] + c[1] x + … + c[deg] x^deg (deg ≤ 4; degree reduced while the leading
/// coefficient is negligible), isolated between the critical points (the real roots of the
/// derivative) and Cauchy's bound and found by safeguarded Newton to full precision. A critical
/// point where the polynomial touches zero, or turns back towards it as a complex pair x ± iy with
/// y ≤ `imag_tol`·(1 + |x|) does, is one real root (a near-double root perturbed by rounding).
/// Where `clustered` is given, it marks those and the roots within 1e-6·(1 + |x|) of another: they
/// are ill-conditioned and may be one double root split by rounding. Writes ≤ deg roots, returns
/// the count.
int real_roots(const double* c, int deg, double* roots, double imag_tol = 1e-6, bool* clustered = nullptr) noexcept;

/// Roots of a + b x + c x² = 0 (stable form, no cancellation); a double root is returned once, as
/// are two roots whose discriminant is below rel_tol·b² (a double root split by rounding).
int real_roots_quadratic(double a, double b, double c, double* roots, double rel_tol = 1e-14) noexcept;

}  // namespace screwkit::poly
