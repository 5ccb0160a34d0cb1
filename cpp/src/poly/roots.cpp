#include "screwkit/poly/roots.hpp"

#include "../lie/small_angle.hpp"

#include <algorithm>
#include <array>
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


constexpr int kTrigGrid = 128;  // the sampling grid on the circle

/// cos kθ_j and sin kθ_j, k = 1 … 16, θ_j = 2π j / 128 (row k − 1, contiguous in j).
struct TrigTable {
  double c[16][kTrigGrid], s[16][kTrigGrid];
};
const TrigTable& trig_table() {
  static const TrigTable table = [] {
    TrigTable t{};
    for (int k = 1; k <= 16; ++k)
      for (int j = 0; j < kTrigGrid; ++j) {
        const int m = (k * j) % kTrigGrid;  // exact argument reduction
        t.c[k - 1][j] = std::cos(2.0 * M_PI * m / kTrigGrid), t.s[k - 1][j] = std::sin(2.0 * M_PI * m / kTrigGrid);
      }
    return t;
  }();
  return table;
}

/// p, p′, p″ of the trigonometric polynomial at θ (cos kθ, sin kθ by rotation from cos θ, sin θ,
/// which come from the grid's table and the Taylor series of the offset, |δ| ≤ π/128).
void trig_eval(const double* a, const double* b, int n, double t, double* v) noexcept {
  const TrigTable& tab = trig_table();
  const double h = 2.0 * M_PI / kTrigGrid;
  const double jr = std::nearbyint(t / h), d = t - jr * h;
  const int j = static_cast<int>(jr) & (kTrigGrid - 1);  // two's complement: negative j wraps too
  double cd, sd;
  detail::cos_sin_small(d, cd, sd);
  const double c1 = tab.c[0][j] * cd - tab.s[0][j] * sd, s1 = tab.s[0][j] * cd + tab.c[0][j] * sd;
  double ck = 1.0, sk = 0.0, p = a[0], dp = 0.0, dd = 0.0;
  for (int k = 1; k <= n; ++k) {
    const double cn = ck * c1 - sk * s1;
    sk = sk * c1 + ck * s1, ck = cn;
    const double u = a[k] * ck + b[k] * sk, w = b[k] * ck - a[k] * sk;
    p += u, dp += k * w, dd -= k * k * u;
  }
  v[0] = p, v[1] = dp, v[2] = dd;
}

/// Newton on p (order 0) or p′ (order 1) from t, kept inside [lo, hi] (else bisection on the values
/// flo, fhi of opposite signs there), until a step is ≤ 1e-8 (the result then is good to ~1e-16).
/// v gets p, p′, p″ at the last evaluation.
double trig_newton(const double* a, const double* b, int n, int order, double t, double lo, double hi, double flo,
                   double* v) noexcept {
  for (int it = 0; it < 60; ++it) {
    trig_eval(a, b, n, t, v);
    const double f = v[order], df = v[order + 1];
    if (f == 0.0) return t;
    if ((f > 0.0) == (flo > 0.0)) lo = t, flo = f;
    else hi = t;
    const double tn = df != 0.0 ? t - f / df : 0.5 * (lo + hi);
    if (std::abs(tn - t) <= 1e-8 && tn >= std::min(lo, hi) && tn <= std::max(lo, hi)) return tn;
    t = (tn > std::min(lo, hi) && tn < std::max(lo, hi)) ? tn : 0.5 * (lo + hi);
    if (std::abs(hi - lo) <= 1e-15) return t;
  }
  return t;
}

/// The root in [sa, sb] ⊂ [0, 1] of the cubic c0 + c1 s + c2 s² + c3 s³, monotonic there with values
/// fa, fb of opposite signs at the ends: safeguarded Newton from the secant's root.
double cubic_root(const double* c, double sa, double sb, double fa, double fb) noexcept {
  double s = sa + (sb - sa) * fa / (fa - fb);  // the secant's root: the start
  for (int it = 0; it < 60; ++it) {
    const double f = ((c[3] * s + c[2]) * s + c[1]) * s + c[0], df = (3.0 * c[3] * s + 2.0 * c[2]) * s + c[1];
    if (f == 0.0) return s;
    if ((f > 0.0) == (fa > 0.0)) sa = s, fa = f;
    else sb = s;
    double sn = df != 0.0 ? s - f / df : 0.5 * (sa + sb);
    if (!(sn > std::min(sa, sb) && sn < std::max(sa, sb))) sn = 0.5 * (sa + sb);
    if (std::abs(sn - s) <= 1e-10) return sn;
    s = sn;
  }
  return s;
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
  for (int i = 1; i < ncrit; ++i)  // ascending (≤ 3 of them)
    for (int j = i; j > 0 && crit[j] < crit[j - 1]; --j) std::swap(crit[j], crit[j - 1]);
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

namespace {

/// Root isolation of a trigonometric polynomial on grid intervals (see trig_real_roots).
struct TrigRoots {
  static constexpr int kCap = 64;  // raw roots kept before the clean-up (> 2n: rounding can add some)
  const double *a, *b;
  int n;
  double B4, floor, imag_tol;
  double roots[kCap] = {};
  bool dbl[kCap] = {};
  int count = 0;
  bool unresolved = false;  // an ambiguity left at the resolution limit
  // work left (interval examinations and extremum searches): a flat stretch or a dense cluster
  // (|p| within rounding of zero over a range) costs at most this much, and is then unresolved
  int work = kMaxWork;
  static constexpr int kMaxWork = 120;

  void add(double t, bool is_double) noexcept {
    if (count == kCap) {
      unresolved = true;
      return;
    }
    dbl[count] = is_double;
    roots[count++] = t;
  }

  /// The extremum near t in [lo, hi] (Newton on p′ from t) when p touches zero there, dips through
  /// it (`cross`: a double root split by rounding), or turns back within what a complex pair θ ± iη
  /// (η ≤ imag_tol) gives: one (double) root.
  void touch(double t, double lo, double hi, bool cross_allowed, int side_sign) noexcept {
    auto sgn = [](double v) { return (v > 0.0) - (v < 0.0); };
    if ((work -= 8) < 0) {
      unresolved = true;
      return;
    }
    double v[3], vlo[3];
    trig_eval(a, b, n, lo, vlo);
    const double te = trig_newton(a, b, n, 1, t, lo, hi, vlo[1], v);
    trig_eval(a, b, n, te, v);
    const bool same = sgn(v[0]) == side_sign;
    if ((cross_allowed && !same) || v[0] == 0.0 ||
        (same && sgn(v[2]) == sgn(v[0]) && std::abs(v[0]) <= 0.5 * std::abs(v[2]) * imag_tol * imag_tol))
      add(te, true);
  }

  /// The common case: no root in an interval of length h with p, p′ = p0, d0 and p1, d1 at its
  /// ends, where |p − H| ≤ E for the cubic Hermite interpolant H: H is monotonic (H′ keeps its sign
  /// at the ends and at its vertex) and stays further than E from zero.
  static bool clear(double h, double E, double p0, double p1, double d0, double d1) noexcept {
    // without branches (the grid's intervals are tested in a vectorisable loop); c3 = 0 gives an
    // infinite or NaN vertex, not inside
    const double c2 = 3.0 * (p1 - p0) - h * (2.0 * d0 + d1), c3 = 2.0 * (p0 - p1) + h * (d0 + d1);
    const double sv = -c2 / (3.0 * c3);
    const bool inside = (sv > 0.0) & (sv < 1.0);
    const bool keeps_sign = !inside | (((2.0 * c2 + 3.0 * c3 * sv) * sv + h * d0) * d0 > 0.0);
    return (p0 * p1 > 0.0) & (std::min(std::abs(p0), std::abs(p1)) > E) & (d0 * d1 > 0.0) & keeps_sign;
  }

  /// The roots in (t0, t0 + h] from p, p′ at the ends.
  void interval(double t0, double h, double p0, double p1, double d0, double d1) noexcept {
    auto sgn = [](double v) { return (v > 0.0) - (v < 0.0); };
    // |p − H| ≤ E and |p′ − H′| ≤ E1 for the cubic Hermite interpolant H (max|p⁗| ≤ B4), plus rounding
    const double h3 = h * h * h, E = h3 * h / 384.0 * B4 + floor, E1 = 0.02 * h3 * B4 + n * floor;
    if (clear(h, E, p0, p1, d0, d1)) return;
    if (--work < 0) {
      unresolved = true;
      return;
    }
    const bool can_split = h3 * h / 384.0 * B4 > floor && h > 1e-12;
    const double c[4] = {p0, h * d0, 3.0 * (p1 - p0) - h * (2.0 * d0 + d1), 2.0 * (p0 - p1) + h * (d0 + d1)};
    auto H = [&](double s) { return ((c[3] * s + c[2]) * s + c[1]) * s + c[0]; };
    auto dH = [&](double s) { return (3.0 * c[3] * s + 2.0 * c[2]) * s + c[1]; };
    auto d2H = [&](double s) { return 6.0 * c[3] * s + 2.0 * c[2]; };
    const double eta2 = imag_tol * imag_tol;
    // breakpoints: the ends and H's extrema inside
    double s[4] = {0.0}, f[4] = {p0};
    int nb = 1;
    double e[2];
    const int ne = real_roots_quadratic(c[1], 2.0 * c[2], 3.0 * c[3], e);
    if (ne == 2 && e[0] > e[1]) std::swap(e[0], e[1]);
    for (int k = 0; k < ne; ++k)
      if (e[k] > 0.0 && e[k] < 1.0) s[nb] = e[k], f[nb++] = H(e[k]);
    s[nb] = 1.0, f[nb++] = p1;
    // H tells p's roots apart unless it comes within 2E of zero at an extremum, or within E at a
    // flat end without crossing, or crosses with slope within 2E1: then halve the interval (E
    // shrinks 16-fold)
    double sr[3];
    bool flat[4] = {false, false, false, false};
    bool ambiguous = false;
    for (int k = 1; k + 1 < nb; ++k) ambiguous = ambiguous || std::abs(f[k]) <= 2.0 * E;
    for (int k = 0; k + 1 < nb; ++k) {
      // a piece without a sign change has no root unless an end is within E of zero with a slope
      // within 2E1 (p may turn there); one with a sign change has one unless H crosses that slowly
      sr[k] = sgn(f[k]) * sgn(f[k + 1]) < 0 ? cubic_root(c, s[k], s[k + 1], f[k], f[k + 1]) : -1.0;
      auto flat_end = [&](int e) { return std::abs(f[e]) <= E && std::abs(dH(s[e])) <= 2.0 * E1 * h; };
      if (sr[k] < 0.0) flat[k] = flat[k] || flat_end(k), flat[k + 1] = flat[k + 1] || flat_end(k + 1);
      ambiguous = ambiguous || (sr[k] < 0.0 ? flat_end(k) || flat_end(k + 1) : std::abs(dH(sr[k])) <= 2.0 * E1 * h);
    }
    if (ambiguous && can_split) {
      double v[3];
      trig_eval(a, b, n, t0 + 0.5 * h, v);
      interval(t0, 0.5 * h, p0, v[0], d0, v[1]);
      interval(t0 + 0.5 * h, 0.5 * h, v[0], p1, v[1], d1);
      return;
    }
    unresolved = unresolved || ambiguous;
    for (int k = 0; k + 1 < nb; ++k) {
      if (k > 0) {
        const bool side = sgn(f[k - 1]) == sgn(f[k]) && sgn(f[k + 1]) == sgn(f[k]);
        if (std::abs(f[k]) <= 2.0 * E)  // at the resolution limit: located on p′, p there exact
          touch(t0 + s[k] * h, t0 + s[k - 1] * h, t0 + s[k + 1] * h, true, sgn(f[k - 1]));
        else if (side && sgn(d2H(s[k])) == sgn(f[k]) && std::abs(f[k]) <= 0.5 * std::abs(d2H(s[k])) / (h * h) * eta2)
          touch(t0 + s[k] * h, t0 + s[k - 1] * h, t0 + s[k + 1] * h, false, sgn(f[k]));  // a near-double root
      } else if (flat[0] && !can_split) {  // a flat grid end at the resolution limit
        touch(t0, t0, t0 + s[1] * h, false, sgn(f[0]) != 0 ? sgn(f[0]) : sgn(f[1]));
      }
      if (k + 2 == nb && flat[k + 1] && !can_split)
        touch(t0 + h, t0 + s[k] * h, t0 + h, false, sgn(f[k + 1]) != 0 ? sgn(f[k + 1]) : sgn(f[k]));
      if (sr[k] < 0.0) continue;
      double v[3];  // one root in the piece: Newton on p from H's
      add(trig_newton(a, b, n, 0, t0 + sr[k] * h, t0 + s[k] * h, t0 + s[k + 1] * h, f[k], v), false);
    }
    if (p1 == 0.0) add(t0 + h, d1 == 0.0);
  }
};

}  // namespace

int trig_real_roots(const double* a_in, const double* b_in, int n, double* roots, double imag_tol, bool* double_root,
                    bool* unresolved, double rounding) noexcept {
  if (unresolved) *unresolved = false;
  if (n < 1 || n > 16) return 0;
  // coefficients scaled to a largest of 1 (no overflow in the bounds below)
  double scale = std::abs(a_in[0]);
  for (int k = 1; k <= n; ++k) scale = std::max({scale, std::abs(a_in[k]), std::abs(b_in[k])});
  if (!(scale > 0.0) || !std::isfinite(scale)) {  // zero (every θ a root) or not finite
    if (unresolved) *unresolved = true;
    return 0;
  }
  double a[17], b[17] = {0.0};
  for (int k = 0; k <= n; ++k) a[k] = a_in[k] / scale, b[k] = k > 0 ? b_in[k] / scale : 0.0;
  const TrigTable& tab = trig_table();
  constexpr int N = kTrigGrid;
  double p[N + 1], d[N + 1];
  for (int j = 0; j < N; ++j) p[j] = a[0], d[j] = 0.0;
  double size = std::abs(a[0]), B4 = 0.0;
  for (int k = 1; k <= n; ++k) {
    const double ak = a[k], bk = b[k];
    for (int j = 0; j < N; ++j) {
      p[j] += ak * tab.c[k - 1][j] + bk * tab.s[k - 1][j];
      d[j] += k * (bk * tab.c[k - 1][j] - ak * tab.s[k - 1][j]);
    }
    size += std::abs(ak) + std::abs(bk);
    B4 += double(k) * k * k * k * (std::abs(ak) + std::abs(bk));
  }
  p[N] = p[0], d[N] = d[0];
  TrigRoots r{a, b, n, B4, rounding * size, imag_tol};
  if (p[0] == 0.0) r.add(0.0, d[0] == 0.0);
  const double h = 2.0 * M_PI / N;
  const double E = h * h * h * h / 384.0 * B4 + r.floor;  // as in TrigRoots::interval
  bool busy[N];
  for (int j = 0; j < N; ++j) busy[j] = !TrigRoots::clear(h, E, p[j], p[j + 1], d[j], d[j + 1]);
  for (int j = 0; j < N; ++j)
    if (busy[j]) r.interval(j * h, h, p[j], p[j + 1], d[j], d[j + 1]);
  // clean-up: into [0, 2π), ascending, one root where a grid point or the interval logic reported
  // it twice (within 1e-12, or 1e-8 for a double one), and at most 2n: beyond that (rounding in a
  // cluster) the closest neighbours merge, and the result is flagged unresolved
  int m = r.count;
  int idx[TrigRoots::kCap];
  for (int i = 0; i < m; ++i) {
    if (r.roots[i] >= 2.0 * M_PI) r.roots[i] -= 2.0 * M_PI;
    if (r.roots[i] < 0.0) r.roots[i] = 0.0;
    idx[i] = i;
  }
  std::sort(idx, idx + m, [&](int x, int y) { return r.roots[x] < r.roots[y]; });
  double t[TrigRoots::kCap];
  bool f[TrigRoots::kCap];
  int k = 0;
  for (int i = 0; i < m; ++i) {
    const double x = r.roots[idx[i]];
    const bool dx = r.dbl[idx[i]];
    if (k > 0 && x - t[k - 1] <= ((dx || f[k - 1]) ? 1e-8 : 1e-12)) {
      f[k - 1] = f[k - 1] || dx;
      continue;
    }
    t[k] = x, f[k++] = dx;
  }
  if (k > 1 && t[0] + 2.0 * M_PI - t[k - 1] <= ((f[0] || f[k - 1]) ? 1e-8 : 1e-12)) f[0] = f[0] || f[k - 1], --k;
  bool over = false;
  while (k > 2 * n) {  // merge the closest adjacent pair
    int best = 0;
    for (int i = 1; i + 1 < k; ++i)
      if (t[i + 1] - t[i] < t[best + 1] - t[best]) best = i;
    t[best] = 0.5 * (t[best] + t[best + 1]), f[best] = true;
    for (int i = best + 1; i + 1 < k; ++i) t[i] = t[i + 1], f[i] = f[i + 1];
    --k, over = true;
  }
  for (int i = 0; i < k; ++i) {
    roots[i] = t[i];
    if (double_root) double_root[i] = f[i];
  }
  if (unresolved) *unresolved = r.unresolved || over;
  return k;
}

}  // namespace screwkit::poly
