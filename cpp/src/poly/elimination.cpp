#include "screwkit/poly/elimination.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <stdexcept>

namespace screwkit::poly {

namespace {

using cd = std::complex<double>;

int y_degree(const Eigen::MatrixXd& p) {
  int m = -1;
  for (int j = 0; j < p.cols(); ++j)
    if (p.col(j).cwiseAbs().maxCoeff() > 0.0) m = j;
  return m;
}

int x_degree(const Eigen::MatrixXd& p) {
  int d = -1;
  for (int i = 0; i < p.rows(); ++i)
    if (p.row(i).cwiseAbs().maxCoeff() > 0.0) d = i;
  return d;
}

/// Σ_i p(i, j) x^i for every column j: the coefficients in y at x.
Eigen::VectorXcd at_x(const Eigen::MatrixXd& p, int m, cd x) {
  Eigen::VectorXcd c = Eigen::VectorXcd::Zero(m + 1);
  for (int j = 0; j <= m; ++j) {
    cd s = 0.0;
    for (int i = static_cast<int>(p.rows()) - 1; i >= 0; --i) s = s * x + p(i, j);
    c[j] = s;
  }
  return c;
}

}  // namespace

Eigen::MatrixXcd sylvester_matrix(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
  const int m = static_cast<int>(a.size()) - 1, n = static_cast<int>(b.size()) - 1;
  if (m < 0 || n < 0 || m + n == 0) throw std::invalid_argument("sylvester_matrix: polynomials of degree ≥ 0, not both constant");
  Eigen::MatrixXcd S = Eigen::MatrixXcd::Zero(m + n, m + n);
  // columns are the powers y^{m+n−1} … y^0, so each row is the coefficient list, highest first
  for (int r = 0; r < n; ++r)
    for (int j = 0; j <= m; ++j) S(r, r + (m - j)) = a[j];
  for (int r = 0; r < m; ++r)
    for (int j = 0; j <= n; ++j) S(n + r, r + (n - j)) = b[j];
  return S;
}

Eigen::VectorXd sylvester_resultant(const Eigen::MatrixXd& p, const Eigen::MatrixXd& q) {
  if (p.size() == 0 || q.size() == 0) throw std::invalid_argument("sylvester_resultant: empty coefficient arrays");
  if (!p.allFinite() || !q.allFinite()) throw std::invalid_argument("sylvester_resultant: coefficients must be finite");
  const int m = y_degree(p), n = y_degree(q);
  if (m < 0 || n < 0) throw std::invalid_argument("sylvester_resultant: a polynomial is zero");
  if (m + n == 0) throw std::invalid_argument("sylvester_resultant: both polynomials are free of y");
  const int deg = n * std::max(x_degree(p), 0) + m * std::max(x_degree(q), 0);
  const int N = deg + 1;
  Eigen::VectorXcd values(N);
  for (int k = 0; k < N; ++k) {
    const cd x = std::polar(1.0, 2.0 * M_PI * k / N);
    values[k] = sylvester_matrix(at_x(p, m, x), at_x(q, n, x)).partialPivLu().determinant();
  }
  Eigen::VectorXd r(N);  // inverse DFT: r_j = (1/N) Σ_k values_k e^{−2πi jk/N}
  for (int j = 0; j < N; ++j) {
    cd s = 0.0;
    for (int k = 0; k < N; ++k) s += values[k] * std::polar(1.0, -2.0 * M_PI * static_cast<double>(j) * k / N);
    r[j] = s.real() / N;
  }
  return r;
}

MatrixPolynomialEigen matrix_polynomial_eigen(const std::vector<Eigen::MatrixXd>& M, double inf_tol) {
  const int d = static_cast<int>(M.size()) - 1;
  if (d < 1) throw std::invalid_argument("matrix_polynomial_eigen: need at least M_0 and M_1");
  const int n = static_cast<int>(M[0].rows());
  if (n == 0) throw std::invalid_argument("matrix_polynomial_eigen: the matrices are empty");
  for (const auto& Mk : M) {
    if (Mk.rows() != n || Mk.cols() != n) throw std::invalid_argument("matrix_polynomial_eigen: the matrices must be square, of one size");
    if (!Mk.allFinite()) throw std::invalid_argument("matrix_polynomial_eigen: entries must be finite");
  }
  const int N = n * d;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(N, N), B = Eigen::MatrixXd::Identity(N, N);
  for (int k = 0; k + 1 < d; ++k) A.block(k * n, (k + 1) * n, n, n).setIdentity();
  for (int k = 0; k < d; ++k) A.block((d - 1) * n, k * n, n, n) = -M[k];
  B.block((d - 1) * n, (d - 1) * n, n, n) = M[d];
  Eigen::GeneralizedEigenSolver<Eigen::MatrixXd> ges(A, B, true);
  if (ges.info() != Eigen::Success) throw std::runtime_error("matrix_polynomial_eigen: the QZ iteration did not converge");
  const Eigen::VectorXcd alpha = ges.alphas();
  const Eigen::VectorXd beta = ges.betas();
  const double scale = std::max(1.0, B.cwiseAbs().maxCoeff());
  MatrixPolynomialEigen out;
  std::vector<int> keep;
  for (int k = 0; k < N; ++k) {
    if (std::abs(beta[k]) <= inf_tol * scale * std::abs(alpha[k])) ++out.infinite;
    else keep.push_back(k);
  }
  out.values.resize(static_cast<Eigen::Index>(keep.size()));
  out.vectors.resize(n, static_cast<Eigen::Index>(keep.size()));
  const Eigen::MatrixXcd Z = ges.eigenvectors();
  for (size_t c = 0; c < keep.size(); ++c) {
    const int k = keep[c];
    out.values[c] = alpha[k] / beta[k];
    int best = 0;  // the block λ^b v of largest norm: the best-conditioned copy of v
    for (int b = 1; b < d; ++b)
      if (Z.col(k).segment(b * n, n).norm() > Z.col(k).segment(best * n, n).norm()) best = b;
    Eigen::VectorXcd v = Z.col(k).segment(best * n, n);
    if (!v.allFinite() || v.norm() == 0.0) {  // Eigen's back-substitution gives 0/0 at repeated eigenvalues
      Eigen::MatrixXcd Ml = Eigen::MatrixXcd::Zero(n, n);
      for (int j = d; j >= 0; --j) Ml = Ml * out.values[c] + M[j].cast<std::complex<double>>();
      const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(Ml, Eigen::ComputeFullV);
      v = svd.matrixV().col(n - 1);
    }
    out.vectors.col(c) = v / v.norm();
  }
  return out;
}

}  // namespace screwkit::poly
