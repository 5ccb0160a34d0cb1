#include "screwkit/poly/roots.hpp"

#include <algorithm>
#include <cmath>

namespace screwkit::poly {

namespace {

double horner(const double* c, int deg, double x, double* deriv) noexcept {
  double p = c[deg], dp = 0.0;
  for (int k = deg - 1; k >= 0; --k) {
    dp = dp * x + p;
    p = p * x + c[k];
  }
  *deriv = dp;
  return p;
}

/// The root of c in [lo, hi], where c(lo) = plo and c(hi) = phi differ in sign and c is monotonic:
/// Newton steps from the secant point, replaced by bisection whenever one leaves the shrinking
/// bracket.
double bracketed_root(const double* c, int deg, double lo, double hi, double plo, double phi) noexcept {
  double x = lo - plo * (hi - lo) / (phi - plo);
  for (int it = 0; it < 100; ++it) {
    double d;
    const double p = horner(c, deg, x, &d);
    if (p == 0.0) return x;
    if ((p > 0.0) == (plo > 0.0)) lo = x, plo = p;
    else hi = x;
    const double tiny = 4e-16 * (1.0 + std::abs(x));
    if (d != 0.0 && std::abs(p / d) <= tiny) return x - p / d;  // converged (the step may cross the bracket by rounding)
    double xn = (d != 0.0) ? x - p / d : 0.5 * (lo + hi);
    if (!(xn > std::min(lo, hi) && xn < std::max(lo, hi))) xn = 0.5 * (lo + hi);
    if (std::abs(hi - lo) <= tiny) return xn;
    x = xn;
  }
  return x;
}

}  // namespace

int real_roots_quadratic(double a, double b, double c, double* roots, double rel_tol) noexcept {
  const double scale = std::max({std::abs(a), std::abs(b), std::abs(c)});
  if (scale == 0.0) return 0;
  if (std::abs(c) <= rel_tol * scale) {  // linear
    if (std::abs(b) <= rel_tol * scale) return 0;
    roots[0] = -a / b;
    return 1;
  }
  double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) {
    if (disc < -rel_tol * b * b - 1e-14 * scale * scale) return 0;
    disc = 0.0;  // a double root perturbed by rounding
  }
  if (disc <= rel_tol * b * b) {
    roots[0] = -b / (2.0 * c);
    return 1;
  }
  const double qq = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  roots[0] = qq / c;
  roots[1] = a / qq;
  return 2;
}

int real_roots(const double* c, int deg, double* roots, double imag_tol, bool* clustered) noexcept {
  double scale = 0.0;
  for (int k = 0; k <= deg; ++k) scale = std::max(scale, std::abs(c[k]));
  if (scale == 0.0) return 0;
  while (deg > 0 && std::abs(c[deg]) <= 1e-13 * scale) --deg;
  if (deg <= 0) return 0;
  if (deg <= 2) {
    const int k = real_roots_quadratic(c[0], c[1], deg == 2 ? c[2] : 0.0, roots);
    if (clustered)
      for (int a = 0; a < k; ++a) clustered[a] = k == 1 && deg == 2;
    return k;
  }
  // Real-root isolation by the critical points (the roots of c′, found the same way): between
  // consecutive ones c is monotonic, so each interval with a sign change holds one root, found by
  // safeguarded Newton; the outer intervals end at Cauchy's bound. A critical point where c nearly
  // touches zero, within what a complex pair x ± iy with y ≤ imag_tol (1 + |x|) gives, is kept as
  // a double root perturbed by rounding.
  double d[4], crit[3];
  for (int k = 1; k <= deg; ++k) d[k - 1] = k * c[k];
  int ncrit = real_roots(d, deg - 1, crit, 0.0, nullptr);
  std::sort(crit, crit + ncrit);
  double bound = 0.0;
  for (int k = 0; k < deg; ++k) bound = std::max(bound, std::abs(c[k] / c[deg]));
  bound += 1.0;
  double ends[5], vals[5];
  int ne = 0;
  ends[ne++] = -bound;
  for (int k = 0; k < ncrit; ++k)
    if (crit[k] > -bound && crit[k] < bound) ends[ne++] = crit[k];
  ends[ne++] = bound;
  for (int k = 0; k < ne; ++k) {
    double dd;
    vals[k] = horner(c, deg, ends[k], &dd);
  }
  int n = 0;
  bool dbl[4] = {false, false, false, false};
  auto sgn = [](double v) { return (v > 0.0) - (v < 0.0); };
  for (int k = 1; k < ne && n < deg; ++k) {
    if (sgn(vals[k - 1]) * sgn(vals[k]) < 0) roots[n++] = bracketed_root(c, deg, ends[k - 1], ends[k], vals[k - 1], vals[k]);
    if (k == ne - 1 || n == deg) continue;
    // the interior critical point ends[k]: a (near-)double root where c touches zero, or turns back
    // towards it from the same side within the complex-pair tolerance
    const double x = ends[k], y = imag_tol * (1.0 + std::abs(x));
    double c2 = 0.0;  // c″(x) / 2
    for (int j = deg; j >= 2; --j) c2 = c2 * x + 0.5 * j * (j - 1) * c[j];
    const bool turn = sgn(vals[k - 1]) == sgn(vals[k]) && sgn(vals[k + 1]) == sgn(vals[k]) && sgn(c2) == sgn(vals[k]);
    if (vals[k] == 0.0 || (turn && std::abs(vals[k]) <= std::abs(c2) * y * y)) {
      dbl[n] = true;
      roots[n++] = x;
    }
  }
  if (clustered) {  // a double root splits by ~√ε under rounding; the caller decides which it is
    for (int a = 0; a < n; ++a) {
      clustered[a] = dbl[a];
      for (int b = 0; b < n; ++b)
        if (b != a && std::abs(roots[a] - roots[b]) <= 1e-6 * (1.0 + std::abs(roots[a]))) clustered[a] = true;
    }
  }
  return n;
}

}  // namespace screwkit::poly
