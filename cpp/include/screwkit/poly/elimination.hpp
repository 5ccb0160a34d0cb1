// Elimination tools (Roth's slides: resultants and dialytic elimination): Sylvester resultants of
// bivariate polynomials and the eigenvalue solution of matrix polynomials M(x) v = 0.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <vector>

namespace screwkit::poly {

/// The (m+n)×(m+n) Sylvester matrix of a(y) = Σ a_j y^j (degree m) and b(y) (degree n),
/// coefficients in increasing powers: rows 0…n−1 hold a shifted by one each, rows n…n+m−1 hold b;
/// its determinant is the resultant Res_y(a, b) (with the leading coefficients as given).
Eigen::MatrixXcd sylvester_matrix(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b);

/// Res_y(P, Q)(x) for P(x, y) = Σ p(i, j) x^i y^j and Q likewise (rows: powers of x, columns:
/// powers of y; the y-degrees are the last nonzero columns): coefficients of the resultant in
/// increasing powers of x, degree ≤ n·deg_x P + m·deg_x Q. The Sylvester determinant is evaluated
/// at that many + 1 points of the unit circle (complex LU) and interpolated by the inverse DFT.
Eigen::VectorXd sylvester_resultant(const Eigen::MatrixXd& p, const Eigen::MatrixXd& q);

/// Solutions λ, v ≠ 0 of (M_0 + λ M_1 + … + λ^d M_d) v = 0 (d ≥ 1, square matrices of one size n).
struct MatrixPolynomialEigen {
  Eigen::VectorXcd values;   ///< the finite eigenvalues (at most n·d)
  Eigen::MatrixXcd vectors;  ///< v for each, unit 2-norm, as columns
  int infinite = 0;          ///< eigenvalues at infinity (M_d singular), dropped
};

/// The eigenvalues of a matrix polynomial by its first companion linearization A z = λ B z,
/// z = [v; λ v; …; λ^{d−1} v], solved as a generalized (QZ) problem, so that a singular or
/// ill-conditioned leading coefficient M_d gives eigenvalues at infinity (|β| ≤ inf_tol·‖B‖·|α|) instead of
/// garbage; v is the block of z of largest norm (the first one for |λ| ≤ 1), normalized.
MatrixPolynomialEigen matrix_polynomial_eigen(const std::vector<Eigen::MatrixXd>& M, double inf_tol = 1e-12);

}  // namespace screwkit::poly
