#include "screwkit/poly/homotopy.hpp"

#include <Eigen/LU>
#include <cmath>
#include <algorithm>
#include <limits>
#include <random>
#include <stdexcept>

namespace screwkit::poly {

namespace {

using cd = std::complex<double>;
using VecC = Eigen::VectorXcd;
using MatC = Eigen::MatrixXcd;

/// A homogeneous polynomial in X = (x0, x1, …, xn): Σ_t c_t X^{e_t}, or (a product start
/// polynomial) x0^{power} Π_k (x_{var_k} − root_k x0).
struct Homogeneous {
  VecC c;
  Eigen::MatrixXi e;  // terms × (n + 1)
  std::vector<int> var;
  std::vector<cd> root;
  int power = 0;
};

Homogeneous homogenize(const Polynomial& f, int degree) {
  const int terms = static_cast<int>(f.coeffs.size()), n = static_cast<int>(f.exps.cols());
  Homogeneous h{f.coeffs, Eigen::MatrixXi(terms, n + 1), {}, {}, 0};
  for (int t = 0; t < terms; ++t) {
    h.e(t, 0) = degree - f.exps.row(t).sum();
    h.e.row(t).tail(n) = f.exps.row(t);
  }
  return h;
}

/// x0^{e − Σ_j d_j} Π_j Π_{m < d_j} (x_j − r_jm x0) with random complex roots r_jm (also returned
/// in roots[j]), kept in factored form.
template <class Normal, class Rng>
Homogeneous product_start(const Eigen::RowVectorXi& d, int e, Normal& normal, Rng& rng,
                          std::vector<std::vector<cd>>& roots) {
  Homogeneous h;
  h.power = e - d.sum();
  for (int j = 0; j < d.size(); ++j)
    for (int m = 0; m < d[j]; ++m) {
      roots[j].emplace_back(normal(rng), normal(rng));
      h.var.push_back(j + 1), h.root.push_back(roots[j].back());
    }
  return h;
}

/// Values and Jacobian rows of the polynomials at X: a term's partial derivatives from prefix and
/// suffix products of its powers (from a table: no pow()), a product's from those of its factors.
void evaluate(const std::vector<Homogeneous>& P, const VecC& X, int max_degree, VecC& value, MatC& jac,
              MatC& pw) {
  const int m = static_cast<int>(X.size());
  pw.resize(m, max_degree + 1);
  for (int j = 0; j < m; ++j) {
    pw(j, 0) = 1.0;
    for (int k = 1; k <= max_degree; ++k) pw(j, k) = pw(j, k - 1) * X[j];
  }
  const int n = static_cast<int>(P.size());
  value.setZero(n);
  jac.setZero(n, m);
  cd pre[64], suf[64];  // prefix and suffix products (m, the factor count ≤ 63)
  for (int i = 0; i < n; ++i) {
    const Homogeneous& h = P[i];
    if (!h.var.empty()) {  // x0^p Π_k f_k, f_k = x_{v_k} − r_k x0
      const int K = static_cast<int>(h.var.size());
      pre[0] = 1.0;
      for (int k = 0; k < K; ++k) pre[k + 1] = pre[k] * (X[h.var[k]] - h.root[k] * X[0]);
      suf[K] = 1.0;
      for (int k = K - 1; k >= 0; --k) suf[k] = suf[k + 1] * (X[h.var[k]] - h.root[k] * X[0]);
      const cd x0p = pw(0, h.power);
      value[i] = x0p * pre[K];
      if (h.power > 0) jac(i, 0) += static_cast<double>(h.power) * pw(0, h.power - 1) * pre[K];
      for (int k = 0; k < K; ++k) {
        const cd others = x0p * pre[k] * suf[k + 1];
        jac(i, h.var[k]) += others;
        jac(i, 0) -= h.root[k] * others;
      }
      continue;
    }
    for (int t = 0; t < h.c.size(); ++t) {
      pre[0] = h.c[t];
      for (int j = 0; j < m; ++j) pre[j + 1] = pre[j] * pw(j, h.e(t, j));
      value[i] += pre[m];
      suf[m] = 1.0;
      for (int j = m - 1; j >= 0; --j) suf[j] = suf[j + 1] * pw(j, h.e(t, j));
      for (int j = 0; j < m; ++j) {
        const int ej = h.e(t, j);
        if (ej > 0) jac(i, j) += static_cast<double>(ej) * pw(j, ej - 1) * pre[j] * suf[j + 1];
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

  mutable VecC f, g, H, Ht;  // workspaces (no allocation per evaluation)
  mutable MatC Jf, Jg, J, pw;
  mutable Eigen::PartialPivLU<MatC> lu;

  /// H(X, t), its X-Jacobian (with the patch row) and ∂H/∂t.
  void eval(const VecC& X, double t, VecC& H, MatC& J, VecC& Ht) const {
    evaluate(F, X, max_degree, f, Jf, pw);
    evaluate(G, X, max_degree, g, Jg, pw);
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
    eval(X, t, H, J, Ht);
    lu.compute(J);
    return -lu.solve(Ht);
  }

  /// Newton on H(·, t); true when the update falls below `tol`·‖X‖ within `iterations`.
  bool correct(VecC& X, double t, int iterations, double tol) const {
    for (int it = 0; it < iterations; ++it) {
      eval(X, t, H, J, Ht);
      lu.compute(J);
      const VecC dX = lu.solve(H);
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
  if (n > 62) throw std::invalid_argument("solve_homotopy: at most 62 variables");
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
  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * M_PI);
  // the start system and its solutions (as functions of the path number)
  std::vector<Homogeneous> Fh, Gh;
  long paths = 1;
  std::vector<VecC> starts;  // the product start system's solutions, x0 = 1
  if (options.start == HomotopyStart::TotalDegree) {
    for (int i = 0; i < n; ++i) {
      Fh.push_back(homogenize(F[i], degree[i]));
      Homogeneous g{VecC(2), Eigen::MatrixXi::Zero(2, n + 1)};
      g.c << 1.0, -1.0;
      g.e(0, i + 1) = degree[i];
      g.e(1, 0) = degree[i];
      Gh.push_back(g);
    }
    for (int d : degree) {
      paths *= d;
      if (paths > 10'000'000) throw std::invalid_argument("solve_homotopy: more than 10^7 paths (total degree)");
    }
  } else {
    Eigen::MatrixXi d(n, n);  // d(i, j): the degree of F_i in x_j
    for (int i = 0; i < n; ++i) d.row(i) = F[i].exps.colwise().maxCoeff();
    std::vector<std::vector<std::vector<cd>>> r(n, std::vector<std::vector<cd>>(n));  // r[i][j][m]
    for (int i = 0; i < n; ++i) {
      if (d.row(i).sum() > 63) throw std::invalid_argument("solve_homotopy: a product start polynomial of degree > 63");
      const int e = std::max(degree[i], d.row(i).sum());  // G_i's degree: F_i is homogenised to it too
      max_degree = std::max(max_degree, e);
      Fh.push_back(homogenize(F[i], e));
      Gh.push_back(product_start(d.row(i), e, normal, rng, r[i]));
    }
    // solutions: equation i pins variable σ(i) (σ a permutation) at one of its d(i, σ(i)) roots
    std::vector<int> sigma(n);
    for (int i = 0; i < n; ++i) sigma[i] = i;
    do {
      std::vector<int> m(n, 0);
      bool any = true;
      for (int i = 0; i < n; ++i) any = any && d(i, sigma[i]) > 0;
      while (any) {
        VecC X(n + 1);
        X[0] = 1.0;
        for (int i = 0; i < n; ++i) X[sigma[i] + 1] = r[i][sigma[i]][m[i]];
        starts.push_back(X);
        if (starts.size() > 1'000'000) throw std::invalid_argument("solve_homotopy: more than 10^6 paths (product)");
        int i = 0;
        while (i < n && ++m[i] == d(i, sigma[i])) m[i++] = 0;
        if (i == n) break;
      }
    } while (std::next_permutation(sigma.begin(), sigma.end()));
    paths = static_cast<long>(starts.size());
  }
  VecC a(n + 1);
  for (int j = 0; j <= n; ++j) a[j] = cd(normal(rng), normal(rng));
  const Tracker tr{Fh, Gh, a.conjugate(), std::polar(1.0, angle(rng)), max_degree, {}, {}, {}, {}, {}, {}, {}, {}, {}};

  HomotopyResult out;
  out.solutions = MatC::Constant(n, paths, cd(std::numeric_limits<double>::quiet_NaN(), 0.0));
  out.ends.assign(paths, PathEnd::Failed);
  out.residuals = Eigen::VectorXd::Constant(paths, std::numeric_limits<double>::quiet_NaN());
  out.steps.assign(paths, 0);
  for (long p = 0; p < paths; ++p) {
    // start point (total degree: x_i = exp(2πi k_i / d_i)), x0 = 1, scaled onto the patch
    VecC X(n + 1);
    if (starts.empty()) {
      X[0] = 1.0;
      long rest = p;
      for (int i = 0; i < n; ++i) {
        X[i + 1] = std::polar(1.0, 2.0 * M_PI * static_cast<double>(rest % degree[i]) / degree[i]);
        rest /= degree[i];
      }
    } else {
      X = starts[p];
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
      MatC pw;
      evaluate(Fh, Xa, max_degree, f, J, pw);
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
