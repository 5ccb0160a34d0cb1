// Polynomial homotopy continuation (Roth's slides; Sommese–Wampler): all isolated solutions of a
// square polynomial system, as an independent check on elimination.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <cstdint>
#include <vector>

namespace screwkit::poly {

/// Σ_t coeffs[t] Π_i x_i^exps(t, i): one equation of a system in n variables (exps is terms × n).
struct Polynomial {
  Eigen::VectorXcd coeffs;
  Eigen::MatrixXi exps;
};

/// The start system G of the homotopy.
enum class HomotopyStart : std::uint8_t {
  TotalDegree,  ///< G_i = x_i^{d_i} − 1, d_i the total degree of F_i: Π d_i paths
  Product,      ///< G_i = Π_j Π_{m ≤ d_ij} (x_j − r_ijm), d_ij the degree of F_i in x_j, random r
                ///< (Morgan–Sommese's multihomogeneous structure, one variable per group): as many
                ///< paths as the permanent of (d_ij), fewer when the F_i are low-degree per variable
};

struct HomotopyOptions {
  HomotopyStart start = HomotopyStart::TotalDegree;
  std::uint64_t seed = 1;        ///< for the random γ and projective patch
  double tol = 1e-10;            ///< a finite solution's residual ‖F(x)‖∞ / (1 + max |coeff|·max|monomial|)
  double infinity_tol = 1e-8;    ///< |x0| / ‖X‖ below this: the path ends at infinity
  int max_steps = 20000;         ///< per path
};

enum class PathEnd : std::uint8_t { Finite = 0, Infinite = 1, Failed = 2 };

struct HomotopyResult {
  Eigen::MatrixXcd solutions;        ///< one column per path: the endpoint x (finite paths), else NaN
  std::vector<PathEnd> ends;         ///< how each path ended
  Eigen::VectorXd residuals;         ///< scaled ‖F(x)‖∞ at each finite endpoint
  std::vector<int> steps;            ///< steps taken per path
};

/// Homotopy H = (1 − t) γ G + t F from a start system G (total-degree: G_i = x_i^{d_i} − 1, Π d_i
/// start solutions; or the product form above), γ a random unit complex (the "gamma trick" keeps
/// paths apart for all t < 1), tracked in projective
/// space with a random affine patch (paths to infinity stay bounded) by an RK4 predictor and Newton
/// corrector with step control; endpoints are classified (finite, at infinity, failed) and finite
/// ones polished by Newton on F. Throws std::invalid_argument unless F is square (n equations in
/// n variables, n ≥ 1) with finite coefficients and non-negative exponents, or with more than 10^7
/// paths (total degree) or 10^6 (product).
HomotopyResult solve_homotopy(const std::vector<Polynomial>& F, const HomotopyOptions& options = {});

}  // namespace screwkit::poly
