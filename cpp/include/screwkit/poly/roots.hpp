// Real roots of low-degree univariate polynomials (closed-form inverse kinematics) and of
// trigonometric polynomials (the general 6R's determinant in one joint angle).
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

/// Real roots θ ∈ [0, 2π) of p(θ) = a[0] + Σ_{k=1..n} (a[k] cos kθ + b[k] sin kθ) (n ≤ 16, b[0]
/// unused), at most 2n, ascending. p and p′ are sampled on 128 points; on each interval p is within
/// E = h⁴/384 · Σ k⁴ (|a_k| + |b_k|) of the cubic Hermite interpolant H, so H's extrema split it into
/// pieces with one sign change each, whose roots are found by Newton (from H's root) to full
/// precision. An extremum where p touches zero, or turns back towards it as a complex pair θ ± iη
/// with η ≤ imag_tol would (located on p when |H| ≤ 2E there), is one root (a near-double root),
/// flagged in `double_root` when given. Ambiguous intervals are halved (E shrinks 16-fold) down to
/// the coefficients' rounding level (`rounding` times their sum; the coefficients are scaled to a
/// largest of 1 first), with a bounded amount of work in all; `unresolved`, when given, is set if an
/// ambiguity remains there or after them (a root cluster or a flat stretch within rounding of zero:
/// the roots reported there are unreliable), if
/// rounding produced more than 2n sign changes (the closest are merged), or if p ≡ 0. Returns the
/// count (≤ 2n, distinct, ascending in [0, 2π)).
int trig_real_roots(const double* a, const double* b, int n, double* roots, double imag_tol = 1e-6,
                    bool* double_root = nullptr, bool* unresolved = nullptr, double rounding = 1e-14) noexcept;

}  // namespace screwkit::poly
