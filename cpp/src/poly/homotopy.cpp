#include "screwkit/poly/homotopy.hpp"

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace screwkit::poly {

namespace {

using cd = std::complex<double>;
using VecC = Eigen::VectorXcd;
using MatC = Eigen::MatrixXcd;

/// A homogeneous polynomial in X = (x0, x1, …, xn).
struct Homogeneous {
  VecC c;
  Eigen::MatrixXi e;  // terms × (n + 1)
};

Homogeneous homogenize(const Polynomial& f, int degree) {
  const int terms = static_cast<int>(f.coeffs.size()), n = static_cast<int>(f.exps.cols());
  Homogeneous h{f.coeffs, Eigen::MatrixXi(terms, n + 1)};
  for (int t = 0; t < terms; ++t) {
    h.e(t, 0) = degree - f.exps.row(t).sum();
    h.e.row(t).tail(n) = f.exps.row(t);
  }
  return h;
}

/// Values and Jacobian rows of the polynomials at X (powers from a table: no pow()).
void evaluate(const std::vector<Homogeneous>& P, const VecC& X, int max_degree, VecC& value, MatC& jac) {
  const int m = static_cast<int>(X.size());
  MatC pw(m, max_degree + 1);
  for (int j = 0; j < m; ++j) {
    pw(j, 0) = 1.0;
    for (int k = 1; k <= max_degree; ++k) pw(j, k) = pw(j, k - 1) * X[j];
  }
  const int n = static_cast<int>(P.size());
  value.setZero(n);
  jac.setZero(n, m);
  for (int i = 0; i < n; ++i) {
    const Homogeneous& h = P[i];
    for (int t = 0; t < h.c.size(); ++t) {
      cd mono = h.c[t];
      for (int j = 0; j < m; ++j) mono *= pw(j, h.e(t, j));
      value[i] += mono;
      for (int j = 0; j < m; ++j) {
        const int ej = h.e(t, j);
        if (ej == 0) continue;
        cd d = h.c[t] * static_cast<double>(ej) * pw(j, ej - 1);
        for (int l = 0; l < m; ++l)
          if (l != j) d *= pw(l, h.e(t, l));
        jac(i, j) += d;
      }
    }
  }
}

struct Tracker {
  const std::vector<Homogeneous>& F;
  const std::vector<Homogeneous>& G;
  VecC patch;  // a · X = 1
  cd gamma;
  int max_degree;

  /// H(X, t), its X-Jacobian (with the patch row) and ∂H/∂t.
  void eval(const VecC& X, double t, VecC& H, MatC& J, VecC& Ht) const {
    VecC f, g;
    MatC Jf, Jg;
    evaluate(F, X, max_degree, f, Jf);
    evaluate(G, X, max_degree, g, Jg);
    const int n = static_cast<int>(f.size());
    H.resize(n + 1);
    J.resize(n + 1, n + 1);
    H.head(n) = (1.0 - t) * gamma * g + t * f;
    H[n] = patch.dot(X) - 1.0;  // dot() conjugates its left side: patch holds conj(a)
    J.topRows(n) = (1.0 - t) * gamma * Jg + t * Jf;
    J.row(n) = patch.adjoint();
    Ht.resize(n + 1);
    Ht.head(n) = f - gamma * g;
    Ht[n] = 0.0;
  }

  /// dX/dt = −J⁻¹ ∂H/∂t.
  VecC velocity(const VecC& X, double t) const {
    VecC H, Ht;
    MatC J;
    eval(X, t, H, J, Ht);
    return -J.partialPivLu().solve(Ht);
  }

  /// Newton on H(·, t); true when the update falls below `tol`·‖X‖ within `iterations`.
  bool correct(VecC& X, double t, int iterations, double tol) const {
    VecC H, Ht;
    MatC J;
    for (int it = 0; it < iterations; ++it) {
      eval(X, t, H, J, Ht);
      const VecC dX = J.partialPivLu().solve(H);
      if (!dX.allFinite()) return false;
      X -= dX;
      if (dX.norm() <= tol * X.norm()) return true;
    }
    return false;
  }
};

/// Affine residual of F at x, scaled by the size of its terms.
double scaled_residual(const std::vector<Polynomial>& F, const VecC& x) {
  double worst = 0.0;
  for (const Polynomial& f : F) {
    cd v = 0.0;
    double size = 0.0;
    for (int t = 0; t < f.coeffs.size(); ++t) {
      cd mono = f.coeffs[t];
      for (int j = 0; j < x.size(); ++j)
        for (int k = 0; k < f.exps(t, j); ++k) mono *= x[j];
      v += mono;
      size = std::max(size, std::abs(mono));
    }
    worst = std::max(worst, std::abs(v) / (1.0 + size));
  }
  return worst;
}

}  // namespace

HomotopyResult solve_homotopy(const std::vector<Polynomial>& F, const HomotopyOptions& options) {
  const int n = static_cast<int>(F.size());
  if (n < 1) throw std::invalid_argument("solve_homotopy: the system has no equations");
  std::vector<int> degree(n);
  int max_degree = 1;
  for (int i = 0; i < n; ++i) {
    const Polynomial& f = F[i];
    if (f.exps.cols() != n) throw std::invalid_argument("solve_homotopy: the system must be square (n equations in n variables)");
    if (f.exps.rows() != f.coeffs.size() || f.coeffs.size() == 0)
      throw std::invalid_argument("solve_homotopy: each equation needs one exponent row per coefficient");
    if (!f.coeffs.allFinite()) throw std::invalid_argument("solve_homotopy: coefficients must be finite");
    if (f.exps.minCoeff() < 0) throw std::invalid_argument("solve_homotopy: exponents must be non-negative");
    degree[i] = f.exps.rowwise().sum().maxCoeff();
    if (degree[i] < 1) throw std::invalid_argument("solve_homotopy: an equation is constant");
    max_degree = std::max(max_degree, degree[i]);
  }
  std::vector<Homogeneous> Fh, Gh;
  for (int i = 0; i < n; ++i) {
    Fh.push_back(homogenize(F[i], degree[i]));
    Homogeneous g{VecC(2), Eigen::MatrixXi::Zero(2, n + 1)};
    g.c << 1.0, -1.0;
    g.e(0, i + 1) = degree[i];
    g.e(1, 0) = degree[i];
    Gh.push_back(g);
  }
  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * M_PI);
  VecC a(n + 1);
  for (int j = 0; j <= n; ++j) a[j] = cd(normal(rng), normal(rng));
  const Tracker tr{Fh, Gh, a.conjugate(), std::polar(1.0, angle(rng)), max_degree};

  long paths = 1;
  for (int d : degree) {
    paths *= d;
    if (paths > 10'000'000) throw std::invalid_argument("solve_homotopy: more than 10^7 paths (total degree)");
  }
  HomotopyResult out;
  out.solutions = MatC::Constant(n, paths, cd(std::numeric_limits<double>::quiet_NaN(), 0.0));
  out.ends.assign(paths, PathEnd::Failed);
  out.residuals = Eigen::VectorXd::Constant(paths, std::numeric_limits<double>::quiet_NaN());
  out.steps.assign(paths, 0);
  for (long p = 0; p < paths; ++p) {
    // start point: x_i = exp(2πi k_i / d_i), x0 = 1, scaled onto the patch
    VecC X(n + 1);
    X[0] = 1.0;
    long rest = p;
    for (int i = 0; i < n; ++i) {
      X[i + 1] = std::polar(1.0, 2.0 * M_PI * static_cast<double>(rest % degree[i]) / degree[i]);
      rest /= degree[i];
    }
    X /= a.transpose() * X;
    // Track to t = 1 through checkpoints 1 − 10^−k (k = 2 … 8), recording |x0|/‖X‖ there: a path
    // to infinity through a singular endpoint has x0 ~ (1 − t)^{1/c} (c the cycle number), which
    // the checkpoints show even when Newton at t = 1 itself is slow.
    constexpr int kCheckpoints = 7;
    double ratio[kCheckpoints + 1];
    double t = 0.0, dt = 0.02;
    int steps = 0;
    bool ok = true;
    for (int c = 0; c <= kCheckpoints && ok; ++c) {
      const double target = c < kCheckpoints ? 1.0 - std::pow(10.0, -(c + 2)) : 1.0;
      while (t < target) {
        if (++steps > options.max_steps || dt < 1e-15) {
          ok = false;
          break;
        }
        const double h = std::min(dt, target - t);
        const VecC k1 = tr.velocity(X, t), k2 = tr.velocity(X + 0.5 * h * k1, t + 0.5 * h);
        const VecC k3 = tr.velocity(X + 0.5 * h * k2, t + 0.5 * h), k4 = tr.velocity(X + h * k3, t + h);
        VecC Y = X + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        const VecC pred = Y;
        const bool end = t + h >= 1.0;
        if (Y.allFinite() && tr.correct(Y, t + h, end ? 6 : 3, end ? 1e-13 : 1e-9) &&
            (Y - pred).norm() <= 0.05 * (1.0 + X.norm())) {
          X = Y;
          t = (t + h >= target) ? target : t + h;
          dt = std::min(1.5 * dt, 0.1);
        } else if (end && Y.allFinite() && dt < 1e-6) {
          X = Y;  // a singular endpoint (a multiple root, or one at infinity): Newton converges slowly
          t = 1.0;
        } else {
          dt *= 0.5;
        }
      }
      ratio[c] = std::abs(X[0]) / X.norm();
    }
    out.steps[p] = steps;
    if (!ok) continue;
    // at infinity: x0 vanishes at t = 1, or shrinks towards it like (1 − t)^{1/c} with c ≤ 8 (by
    // 10^0.5 or more over the last four decades of 1 − t; a finite endpoint keeps x0)
    if (ratio[kCheckpoints] <= options.infinity_tol ||
        (ratio[kCheckpoints - 1] <= 1e-2 && ratio[kCheckpoints - 1] <= 0.316 * ratio[kCheckpoints - 5])) {
      out.ends[p] = PathEnd::Infinite;
      continue;
    }
    VecC x = X.tail(n) / X[0];
    for (int it = 0; it < 8; ++it) {  // polish on F itself
      VecC f;
      MatC J;
      VecC Xa(n + 1);
      Xa << 1.0, x;
      evaluate(Fh, Xa, max_degree, f, J);
      const VecC dx = J.rightCols(n).partialPivLu().solve(f);
      if (!dx.allFinite()) break;
      x -= dx;
      if (dx.norm() <= 1e-15 * (1.0 + x.norm())) break;
    }
    const double r = scaled_residual(F, x);
    out.residuals[p] = r;
    if (x.allFinite() && r <= options.tol) {
      out.solutions.col(p) = x;
      out.ends[p] = PathEnd::Finite;
    }
  }
  return out;
}

}  // namespace screwkit::poly
