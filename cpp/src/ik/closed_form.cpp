#include "screwkit/ik/closed_form.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <initializer_list>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "screwkit/ik/subproblems.hpp"
#include "screwkit/lie/quaternion.hpp"
#include "screwkit/lie/se3.hpp"
#include "screwkit/lie/so3.hpp"
#include "screwkit/poly/roots.hpp"

#include "../lie/atan2.hpp"
#include "newton.hpp"

namespace screwkit::ik {

namespace {

using Axis = ClosedFormIK::Axis;
constexpr double kTwoPi = 2.0 * M_PI;

/// A joint variable with, for a revolute joint, its cosine and sine.
struct Var {
  double q, c, s;
  bool tangent = false;  // a double root: the equation is flat there, its residual bounds nothing
};

/// Residual penalty that sends a branch through the fk check when any of its roots is a double root.
double tangent_penalty(std::initializer_list<Var> vs) noexcept {
  for (const Var& v : vs)
    if (v.tangent) return 1.0;
  return 0.0;
}

Var revolute(double q) noexcept { return {q, std::cos(q), std::sin(q)}; }

/// c0 + c1 φ1 + c2 φ2 with φ = (cos u, sin u) for a revolute variable, (u, u²) for a prismatic one.
struct Poly3 {
  double c[3];
  double at(JointType t, const Var& u) const noexcept {
    return t == JointType::Revolute ? c[0] + c[1] * u.c + c[2] * u.s : c[0] + u.q * (c[1] + u.q * c[2]);
  }
};

/// Orbit of a point P under joint j: x(u) = o0 + o1 φ1(u) + o2 φ2(u) = exp(u S_j) P.
struct Orbit {
  JointType type;
  Vec3 o0, o1, o2;
  Vec3 at(const Var& u) const noexcept {
    return type == JointType::Revolute ? Vec3(o0 + u.c * o1 + u.s * o2) : Vec3(o0 + u.q * o1);
  }
};

inline Orbit orbit(const Axis& j, const Vec3& P) noexcept {
  if (j.type == JointType::Prismatic) return {j.type, P, j.a, Vec3::Zero()};
  const Vec3 o0 = j.r + j.a.dot(P - j.r) * j.a;
  const Vec3 d = P - o0;
  return {j.type, o0, d, j.a.cross(d)};
}

/// The two invariants of joint 2 along an orbit, as Poly3 in the orbit's variable: for a revolute
/// joint 2 the height along its axis and the squared distance from r2 (|o1| = |o2|, o1 ⊥ o2 on a
/// circle); for a prismatic one the projections on b[0], b[1] ⊥ its direction.
void joint2_invariants(const Axis& j2, const Vec3& r2, const Vec3* b, const Orbit& o, Poly3* e) noexcept {
  if (j2.type == JointType::Revolute) {
    const Vec3 d = o.o0 - r2;
    e[0] = {{j2.a.dot(o.o0), j2.a.dot(o.o1), j2.a.dot(o.o2)}};
    e[1] = (o.type == JointType::Revolute) ? Poly3{{d.dot(d) + o.o1.dot(o.o1), 2 * d.dot(o.o1), 2 * d.dot(o.o2)}}
                                           : Poly3{{d.dot(d), 2 * d.dot(o.o1), o.o1.dot(o.o1)}};
  } else {
    for (int k = 0; k < 2; ++k) e[k] = {{b[k].dot(o.o0), b[k].dot(o.o1), b[k].dot(o.o2)}};
  }
}

/// Roots of e(u) = 0 for the variable type t (a revolute one: |e0| beyond the reach of the cosine
/// and sine terms by up to rel_tol of it taken as the double root).
int solve_poly3(JointType t, const Poly3& e, Var* roots, double rel_tol) noexcept {
  double q[2], c[2] = {1.0, 1.0}, s[2] = {0.0, 0.0};
  const bool rev = t == JointType::Revolute;
  int n;
  if (rev) {
    n = solve_sin_cos(e.c[2], e.c[1], -e.c[0], q, c, s, rel_tol);
  } else {
    // a prismatic joint: c0 + c1 u + c2 u² = 0; a discriminant below zero by no more than rel_tol of
    // its terms (beyond reach by rounding, or by a near family's defect; 4 c2² for u² ≈ 0, where
    // the others vanish: u in units of the reach) is the double root
    const double disc = e.c[1] * e.c[1] - 4.0 * e.c[0] * e.c[2];
    n = poly::real_roots_quadratic(e.c[0], e.c[1], e.c[2], q);
    if (n == 0 && e.c[2] != 0.0 && disc < 0.0 &&
        -disc <= rel_tol * (e.c[1] * e.c[1] + 4.0 * std::abs(e.c[0] * e.c[2]) + 4.0 * e.c[2] * e.c[2]))
      q[0] = -e.c[1] / (2.0 * e.c[2]), n = 1;
  }
  const bool tangent = n == 1 && (rev || e.c[2] != 0.0);
  for (int k = 0; k < n; ++k) roots[k] = {q[k], c[k], s[k], tangent};
  return n;
}

/// t += s·p·q for p, q in (1, cos u, sin u), with t in the trigonometric basis
/// (1, cos u, sin u, cos 2u, sin 2u).
void add_trig_product(const Poly3& p, const Poly3& q, double* t, double s) noexcept {
  t[0] += s * (p.c[0] * q.c[0] + 0.5 * (p.c[1] * q.c[1] + p.c[2] * q.c[2]));
  t[1] += s * (p.c[0] * q.c[1] + p.c[1] * q.c[0]);
  t[2] += s * (p.c[0] * q.c[2] + p.c[2] * q.c[0]);
  t[3] += s * 0.5 * (p.c[1] * q.c[1] - p.c[2] * q.c[2]);
  t[4] += s * 0.5 * (p.c[1] * q.c[2] + p.c[2] * q.c[1]);
}

/// Roots u of t0 + t1 cos u + t2 sin u + t3 cos 2u + t4 sin 2u = 0 (at most 4): a quartic in
/// tan((u − u0)/2), u0 chosen so that u0 + π (where the tangent is infinite) is far from a root;
/// clustered roots are marked tangent.
int trig_quartic_roots(const double* t, Var* roots) noexcept {
  auto F = [&](double u) {
    return t[0] + t[1] * std::cos(u) + t[2] * std::sin(u) + t[3] * std::cos(2 * u) + t[4] * std::sin(2 * u);
  };
  double u0 = 0.0, best = -1.0;
  for (int k = 0; k < 6; ++k) {
    const double cand = k * M_PI / 3.0;
    const double v = std::abs(F(cand + M_PI));
    if (v > best) best = v, u0 = cand;
  }
  const double c1 = std::cos(u0), s1 = std::sin(u0), c2 = std::cos(2 * u0), s2 = std::sin(2 * u0);
  const double A0 = t[0], A1 = t[1] * c1 + t[2] * s1, B1 = -t[1] * s1 + t[2] * c1;
  const double A2 = t[3] * c2 + t[4] * s2, B2 = -t[3] * s2 + t[4] * c2;
  const double poly[5] = {A0 + A1 + A2, 2 * B1 + 4 * B2, 2 * A0 - 6 * A2, 2 * B1 - 4 * B2, A0 - A1 + A2};
  double tr[4];
  bool clustered[4];
  const int nr = poly::real_roots(poly, 4, tr, 1e-6, clustered);
  for (int k = 0; k < nr; ++k) {  // u = u0 + 2 atan t
    const double den = 1.0 + tr[k] * tr[k], cv = (1.0 - tr[k] * tr[k]) / den, sv = 2.0 * tr[k] / den;
    const double cu = cv * c1 - sv * s1, su = sv * c1 + cv * s1;
    roots[k] = {detail::atan2(su, cu), cu, su, clustered[k]};
  }
  return nr;
}

/// Subproblem 6, two equations linear in the cosines and sines of two angles:
/// L_k(u) = R_k(v), k = 0, 1 (Poly3 in (1, cos, sin)). The side whose 2×2 (cos, sin) block is the
/// better conditioned (rows of [L R] scaled to unit length) is solved for linearly in terms of the
/// other angle, and cos² + sin² = 1 on it is a trigonometric quartic in that angle; so the roots
/// stay simple when one equation hardly depends on one angle. Writes ≤ 4 pairs (u, v).
int solve_sp6(const Poly3* L, const Poly3* R, Var* u, Var* v) noexcept {
  double norm[2];
  for (int k = 0; k < 2; ++k)
    norm[k] = std::sqrt(L[k].c[1] * L[k].c[1] + L[k].c[2] * L[k].c[2] + R[k].c[1] * R[k].c[1] + R[k].c[2] * R[k].c[2]);
  auto det = [](const Poly3* P) { return P[0].c[1] * P[1].c[2] - P[0].c[2] * P[1].c[1]; };
  const bool solve_v = std::abs(det(R)) >= std::abs(det(L));  // the row scales cancel in the comparison
  const Poly3* F = solve_v ? L : R;  // the side of the quartic's angle
  const Poly3* E = solve_v ? R : L;  // the side solved for linearly
  const double D = det(E);
  if (std::abs(D) <= 1e-14 * norm[0] * norm[1]) return 0;
  // (cos, sin) of E's angle: E_blk⁻¹ (F_k − E_k0), as Poly3 in F's angle
  Poly3 y[2];
  for (int j = 0; j < 3; ++j) {
    const double f0 = F[0].c[j] - (j == 0 ? E[0].c[0] : 0.0), f1 = F[1].c[j] - (j == 0 ? E[1].c[0] : 0.0);
    y[0].c[j] = (E[1].c[2] * f0 - E[0].c[2] * f1) / D;
    y[1].c[j] = (E[0].c[1] * f1 - E[1].c[1] * f0) / D;
  }
  double t[5] = {-1.0, 0.0, 0.0, 0.0, 0.0};
  add_trig_product(y[0], y[0], t, 1.0);
  add_trig_product(y[1], y[1], t, 1.0);
  Var roots[4];
  const int nr = trig_quartic_roots(t, roots);
  for (int k = 0; k < nr; ++k) {
    const double c = y[0].at(JointType::Revolute, roots[k]), s = y[1].at(JointType::Revolute, roots[k]);
    const double nn = std::sqrt(c * c + s * s);
    const Var other{detail::atan2(s, c), c / nn, s / nn, roots[k].tangent};
    u[k] = solve_v ? roots[k] : other;
    v[k] = solve_v ? other : roots[k];
  }
  return nr;
}

/// x rotated about the unit axis by the angle v.
[[gnu::always_inline]] inline Vec3 rotate(const Vec3& axis, const Var& v, const Vec3& x) noexcept {
  const Vec3 par = axis.dot(x) * axis, per = x - par;
  return Vec3(par + v.c * per + v.s * axis.cross(per));
}

/// The angle of (c, s), with its cosine and sine normalized (0 for the zero vector).
Var unit_angle(double c, double s) noexcept {
  const double nn = std::sqrt(c * c + s * s);
  return nn > 0.0 ? Var{detail::atan2(s, c), c / nn, s / nn} : Var{0.0, 1.0, 0.0};
}

/// A (q1, q5) candidate of the three-parallel family (w = −q1): at most 4 solutions, and room for
/// near-duplicates from the polishing near the wrist singularity.
struct Pair {
  Var w, q5;
  double residual;
  std::uint8_t flags;
};
constexpr int kMaxPairs = 8;

/// Half-angle quaternion [cos(q/2); sin(q/2) a] from cos q and sin q, q ∈ (−π, π] (no trigonometry).
Vec4 half_angle_quat(const Vec3& a, double c, double s) noexcept {
  double ch, sh;
  if (c >= 0.0) {
    ch = std::sqrt(0.5 * (1.0 + c));
    sh = s / (2.0 * ch);
  } else {
    sh = std::copysign(std::sqrt(0.5 * (1.0 - c)), s);
    ch = s / (2.0 * sh);
  }
  return Vec4(ch, sh * a.x(), sh * a.y(), sh * a.z());
}

double wrap_pi(double a) noexcept {  // into (−π, π], branch-free for the few turns the solvers produce
  a -= kTwoPi * static_cast<double>(static_cast<long long>(a * (1.0 / kTwoPi) + std::copysign(0.5, a)));
  return (a <= -M_PI) ? a + kTwoPi : (a > M_PI ? a - kTwoPi : a);
}

/// Quaternion of exp(q S_j)'s rotation (identity for a prismatic joint).
Vec4 joint_quat(const Axis& j, const Var& v) noexcept {
  return j.type == JointType::Revolute ? half_angle_quat(j.a, v.c, v.s) : Vec4(1.0, 0.0, 0.0, 0.0);
}

Vec3 perpendicular(const Vec3& a) noexcept {
  const Vec3 e = (std::abs(a.x()) < 0.9) ? Vec3::UnitX() : Vec3::UnitY();
  return (e - e.dot(a) * a).normalized();
}

// Least-squares meeting point of lines (a_i, r_i) and the largest distance of it from them.
Vec3 meeting_point(const Axis* ax, int k, double* dist) {
  Mat3 A = Mat3::Zero();
  Vec3 b = Vec3::Zero();
  for (int i = 0; i < k; ++i) {
    const Mat3 P = Mat3::Identity() - ax[i].a * ax[i].a.transpose();
    A += P;
    b += P * ax[i].r;
  }
  const Vec3 x = A.fullPivLu().solve(b);
  *dist = 0.0;
  for (int i = 0; i < k; ++i) {
    const Vec3 d = x - ax[i].r;
    *dist = std::max(*dist, (d - d.dot(ax[i].a) * ax[i].a).norm());
  }
  return x;
}

bool parallel(const Vec3& a, const Vec3& b, double tol) noexcept { return a.cross(b).norm() <= tol; }

// Distance between two lines.
double line_distance(const Axis& p, const Axis& q) noexcept {
  const Vec3 n = p.a.cross(q.a);
  const Vec3 d = q.r - p.r;
  if (n.norm() < 1e-12) return (d - d.dot(p.a) * p.a).norm();
  return std::abs(d.dot(n)) / n.norm();
}

// Point of line p nearest to line q.
Vec3 nearest_point(const Axis& p, const Axis& q) noexcept {
  const Vec3 d = q.r - p.r;
  const double b = p.a.dot(q.a), den = 1.0 - b * b;
  if (den < 1e-12) return p.r;
  const double s = (d.dot(p.a) - b * d.dot(q.a)) / den;
  return p.r + s * p.a;
}

struct Geometry {
  double scale;
  Axis ax[6];
};

Geometry geometry(const Chain& chain) {
  Geometry g{};
  const auto& frames = chain.link_frames_home();
  double L = 0.0;
  Vec3 prev = Vec3::Zero();
  for (int i = 0; i < chain.dof(); ++i) {
    const Vec3 o = frames[i].topRightCorner<3, 1>();
    L += (o - prev).norm();
    prev = o;
    if (chain.joint_types()[i] == JointType::Prismatic && std::isfinite(chain.upper()[i] - chain.lower()[i]))
      L += chain.upper()[i] - chain.lower()[i];
  }
  L += (Vec3(chain.home().topRightCorner<3, 1>()) - prev).norm();
  g.scale = std::max(L, 1e-3);
  for (int i = 0; i < std::min(chain.dof(), 6); ++i) {
    const Twist& s = chain.screws_home()[i];
    const JointType t = chain.joint_types()[i];
    if (t == JointType::Revolute) {
      g.ax[i] = {t, s.head<3>(), s.head<3>().cross(s.tail<3>()) / g.scale};
    } else {
      g.ax[i] = {t, s.tail<3>(), Vec3::Zero()};
    }
  }
  return g;
}

std::string types_of(const Chain& c, int from, int to) {
  std::string s;
  for (int i = from; i < to; ++i) s += c.joint_types()[i] == JointType::Revolute ? 'R' : 'P';
  return s;
}

/// The (q1, q5) pairs of a three-parallel arm with axes 5 and 6 skew (see solve_parallel): e1(w) =
/// n·exp(w S1) P, xa = X a6, eq5 the rows n·exp(q5 S5) p6 and n·R5 a6, sin_a5 = |a5 × n|, the
/// aligning q5 (R5 a6 = ±n) and q_ref's w. Writes ≤ kMaxPairs pairs; returns the count.
int skew_pairs(const Vec3& a1, const Vec3& n, const Vec3& xa, const Poly3& e1, const double (*eq5)[3], double sin_a5,
               const double* align_q5, const double* align_sign, int nalign, const Var& ref_w, Pair* pairs) {
  int npair = 0;
  const Vec3 xpar = a1.dot(xa) * a1, xper = xa - xpar;
  const Poly3 e2{{n.dot(xpar), n.dot(xper), n.dot(a1.cross(xper))}};
  const Poly3 L[2] = {e1, e2}, R[2] = {{{eq5[0][0], eq5[0][1], eq5[0][2]}}, {{eq5[1][0], eq5[1][1], eq5[1][2]}}};
  Var ws[4], q5s[4];
  int nw;
  std::uint8_t flag = 0;
  if (std::max({std::abs(e1.c[1]), std::abs(e1.c[2]), std::abs(e2.c[1]), std::abs(e2.c[2])}) <= 1e-12) {
    // P on axis 1 and X a6 along it: q1 free, taken from q_ref (else 0); (c5, s5) from the 2×2 system
    const double det = R[0].c[1] * R[1].c[2] - R[0].c[2] * R[1].c[1];
    const double r0 = e1.c[0] - R[0].c[0], r1 = e2.c[0] - R[1].c[0];
    const double c5 = (R[1].c[2] * r0 - R[0].c[2] * r1) / det, s5 = (R[0].c[1] * r1 - R[1].c[1] * r0) / det;
    if (std::abs(std::hypot(c5, s5) - 1.0) > 1e-7) return 0;
    ws[0] = ref_w, q5s[0] = unit_angle(c5, s5), nw = 1, flag = kPositionSingular;
  } else {
    nw = solve_sp6(L, R, ws, q5s);
  }
  // Near the wrist singularity (R5 a6 = ±n: axes 4 and 6 aligned) two solutions meet and the
  // quartic resolves them to ~√ε only. There q5 = q_a + σD, q_a the aligning angle, with
  // sin(γ/2) = sin α5 sin(D/2) (γ: the angle of Rot(a1, w) X a6 from ±n, α5: of a5 from n), and the
  // first equation becomes F_σ(w) = e1(w) − β1(q_a + σD(w)) = 0. D is smallest at w_s, where
  // Rot(a1, w) X a6 comes nearest to ±n (subproblem 1), and F_σ is V-shaped about it at the scale of
  // the pose's distance from the singularity (the two solutions may even share σ, ~1e-9 apart):
  // every sign change on a geometric grid about w_s is bisected.
  auto F = [&](double w, int k, double sigma, Var* q5) {
    const Vec3 v = rotate(a1, revolute(w), xa), m = align_sign[k] * n;
    const double g = detail::atan2(v.cross(m).norm(), v.dot(m));
    const double D = 2.0 * std::asin(std::min(1.0, std::sin(0.5 * g) / sin_a5));
    const double q = align_q5[k] + sigma * D;
    *q5 = {q, std::cos(q), std::sin(q)};
    return e1.at(JointType::Revolute, revolute(w)) - R[0].at(JointType::Revolute, *q5);
  };
  auto add_pair = [&](const Var& w, const Var& q5) {
    for (int b = 0; b < npair; ++b)
      if (std::abs(wrap_pi(pairs[b].q5.q - q5.q)) <= 1e-10 && std::abs(wrap_pi(pairs[b].w.q - w.q)) <= 1e-10) return;
    if (npair == kMaxPairs) return;
    double r[2];
    for (int k = 0; k < 2; ++k) r[k] = L[k].at(JointType::Revolute, w) - R[k].at(JointType::Revolute, q5);
    pairs[npair++] = {w, q5, std::abs(r[0]) + std::abs(r[1]) + tangent_penalty({w, q5}), flag};
  };
  auto polish = [&](int k) {
    const double w_s = rotation_angle(a1, xa, align_sign[k] * n);
    bool found = false;
    Var t;
    for (double sigma : {1.0, -1.0}) {
      const double f_s = F(w_s, k, sigma, &t);
      for (double side : {-1.0, 1.0}) {
        // the grid, with the quartic's own roots on this side as extra points: two close roots
        // lie on either side of them, where a grid cell alone may hold both
        double offs[128];
        int noff = 0;
        for (double r = 1e-13; r <= 1e-2; r *= 1.25) offs[noff++] = r;
        for (int a = 0; a < nw; ++a) {
          const double d = side * wrap_pi(ws[a].q - w_s);
          if (d > 0.0 && d < 1e-2) offs[noff++] = d;
        }
        std::sort(offs, offs + noff);
        double prev = w_s, f_prev = f_s;
        for (int i = 0; i < noff; ++i) {
          const double w = w_s + side * offs[i], f = F(w, k, sigma, &t);
          if ((f > 0.0) != (f_prev > 0.0)) {
            double lo = prev, hi = w, flo = f_prev;
            for (int it = 0; it < 80 && std::abs(hi - lo) > 1e-16 * (1.0 + std::abs(lo)); ++it) {
              const double mid = 0.5 * (lo + hi), fm = F(mid, k, sigma, &t);
              if ((fm > 0.0) == (flo > 0.0)) lo = mid, flo = fm;
              else hi = mid;
            }
            const Var wr = revolute(0.5 * (lo + hi));
            F(wr.q, k, sigma, &t);
            // within 1e-10 of the singularity the pose is singular to the 1e-10 check: q5 snaps onto q_a
            if (std::abs(t.q - align_q5[k]) <= 1e-10) t = {align_q5[k], std::cos(align_q5[k]), std::sin(align_q5[k])};
            add_pair(wr, t);
            found = true;
          }
          prev = w, f_prev = f;
        }
      }
    }
    return found;
  };
  bool polished[2] = {false, false}, found[2] = {false, false};
  for (int a = 0; a < nw; ++a) {
    Var q5 = q5s[a];
    bool done = false;
    for (int k = 0; k < nalign && !done; ++k) {
      const double dq = wrap_pi(q5.q - align_q5[k]);
      if (std::abs(dq) > 1e-4) continue;
      if (!polished[k]) polished[k] = true, found[k] = polish(k);
      done = found[k];
      // no sign change: F touches zero, at the singularity itself (then q5 snaps) or where the two
      // solutions coincide (the quartic's double root is kept, and refined)
      if (!done && std::abs(dq) <= 1e-9 && (ws[a].tangent || q5.tangent))
        q5 = {align_q5[k], std::cos(align_q5[k]), std::sin(align_q5[k]), true};
    }
    if (!done && (ws[a].tangent || q5.tangent)) {
      // a double root split by rounding into two clustered roots: their mean is the accurate one
      for (int b = a + 1; b < nw; ++b) {
        const double dw = wrap_pi(ws[b].q - ws[a].q), d5 = wrap_pi(q5s[b].q - q5.q);
        if (std::abs(dw) > 1e-6 || std::abs(d5) > 1e-6) continue;
        Var wm = revolute(ws[a].q + 0.5 * dw), qm = revolute(q5.q + 0.5 * d5);
        wm.tangent = qm.tangent = true;
        add_pair(wm, qm);
      }
    }
    if (!done) add_pair(ws[a], q5);
  }
  return npair;
}

}  // namespace

Chain reversed_chain(const Chain& chain) {
  // fk(q)⁻¹ = M⁻¹ e^{−q6 S6} … e^{−q1 S1} = e^{−q6 S6'} … e^{−q1 S1'} M⁻¹ with S_i' = Ad(M⁻¹) S_i: a chain
  // from the tool to the base with the joints in reverse order and the same joint values.
  const int n = chain.dof();
  const Mat4 Minv = lie::inverse_se3(chain.home());
  std::vector<Twist> screws(n);
  std::vector<JointType> types(n);
  Eigen::VectorXd lower(n), upper(n);
  for (int i = 0; i < n; ++i) {
    screws[i] = -lie::Ad_apply(Minv, chain.screws_home()[n - 1 - i]);
    types[i] = chain.joint_types()[n - 1 - i];
    lower[i] = chain.lower()[n - 1 - i], upper[i] = chain.upper()[n - 1 - i];
  }
  return Chain(screws, Minv, types).with_limits(lower, upper);
}

namespace {

// *cost ranks the solvers, cheapest first (0 spherical wrist, 1 UR type, 2 three parallel, 3 none),
// to choose between a chain's family and its reversed chain's.
Classification classify_direct(const Chain& chain, double tol, int* cost) {
  Classification c;
  *cost = 3;
  if (chain.dof() != 6) {
    c.name = "none";
    c.detail = "closed-form IK needs 6 joints, this chain has " + std::to_string(chain.dof());
    return c;
  }
  const Geometry g = geometry(chain);
  const Axis* ax = g.ax;
  const bool wrist_rev = types_of(chain, 3, 6) == "RRR";
  double dist = 1.0;
  if (wrist_rev) meeting_point(ax + 3, 3, &dist);
  if (wrist_rev && dist <= tol && !parallel(ax[3].a, ax[4].a, tol) && !parallel(ax[4].a, ax[5].a, tol)) {
    const std::string pos = types_of(chain, 0, 3);
    const bool oblique = std::abs(ax[3].a.dot(ax[4].a)) > tol || std::abs(ax[4].a.dot(ax[5].a)) > tol;
    c.family = Family::SphericalWrist;
    *cost = 0;
    c.name = std::string(oblique ? "oblique spherical wrist, " : "spherical wrist, ") + pos + " positioning";
    std::string d = oblique ? "axes 4, 5, 6 meet in a point, axis 5 not perpendicular to 4 and 6 (wrist by "
                              "subproblems 2 and 1)"
                            : "axes 4, 5, 6 meet in a point";
    auto rel = [&](int i, int j) {
      if (ax[i].type != JointType::Revolute || ax[j].type != JointType::Revolute) return;
      const std::string pair = std::to_string(i + 1) + "," + std::to_string(j + 1);
      if (parallel(ax[i].a, ax[j].a, tol)) d += "; axes " + pair + " parallel";
      else if (line_distance(ax[i], ax[j]) <= tol) d += "; axes " + pair + " intersect";
    };
    rel(0, 1);
    rel(1, 2);
    c.detail = d;
    return c;
  }
  const bool par = types_of(chain, 0, 6) == "RRRRRR" && parallel(ax[1].a, ax[2].a, tol) &&
                   parallel(ax[1].a, ax[3].a, tol) && !parallel(ax[0].a, ax[1].a, tol) &&
                   !parallel(ax[3].a, ax[4].a, tol) && !parallel(ax[4].a, ax[5].a, tol);
  if (par) {
    c.family = Family::ThreeParallel;
    *cost = 2;
    if (line_distance(ax[4], ax[5]) <= tol) {
      *cost = 1;
      c.name = "three parallel axes (2, 3, 4), axes 5 and 6 intersect";
      c.detail = "UR-type arm: solved by subproblems (q1, q5, q6, then the planar 2, 3, 4)";
    } else {
      c.name = "three parallel axes (2, 3, 4)";
      c.detail = "axes 5 and 6 do not intersect: q1 and q5 from a quartic (two equations linear in the cosines "
                 "and sines of q1 and q5), then q6 and the planar 2, 3, 4 by subproblems";
    }
    return c;
  }
  c.name = "none";
  c.detail = "no closed-form family: axes 4, 5, 6 do not meet in a point and no three consecutive axes 2, 3, 4 "
             "(or 3, 4, 5) are parallel; a 6R chain is solved by the general 6R elimination (General6R)";
  return c;
}

}  // namespace

Classification classify(const Chain& chain, double tol) {
  int cost, cost_r;
  Classification c = classify_direct(chain, tol, &cost);
  if (cost == 0 || chain.dof() != 6) return c;
  Classification r = classify_direct(reversed_chain(chain), tol, &cost_r);
  if (cost_r >= cost) return c;
  r.name += ", base and tool swapped";
  r.detail = "the reversed chain (joints 6 … 1, from the tool to the base) has it: " + r.detail;
  r.reversed = true;
  return r;
}

namespace {

/// A pseudo-random number in [−1, 1) from a 64-bit linear congruential generator (Knuth's MMIX
/// constants; deterministic probes of random configurations).
double lcg_uniform(std::uint64_t& state) noexcept {
  state = state * 6364136223846793005ull + 1442695040888963407ull;
  return static_cast<double>(state >> 11) / 9007199254740992.0 * 2.0 - 1.0;
}

/// Why a chain with no closed-form family has no solver: too few degrees of freedom (the rank of
/// J_s at random configurations), not 6 joints, more than one prismatic joint, or the elimination's reason.
std::string not_solvable_reason(const Chain& chain, const std::string& general_why) {
  const int n = chain.dof();
  int rank = 0;
  std::uint64_t state = 0x2545F4914F6CDD1Dull;
  const double scale = geometry(chain).scale;
  for (int trial = 0; trial < 4; ++trial) {
    Eigen::VectorXd q(n);
    for (int j = 0; j < n; ++j) {
      q[j] = M_PI * lcg_uniform(state);
    }
    Eigen::MatrixXd Jn = chain.jacobian_space(q);
    Jn.bottomRows<3>() /= scale;  // lengths in units of the arm's size
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(Jn).singularValues();
    int r = 0;
    for (int i = 0; i < sv.size(); ++i) r += sv[i] > 1e-9 * sv[0];
    rank = std::max(rank, r);
  }
  if (rank < 6)
    return "its joints give only " + std::to_string(rank) + " independent end-effector motions (the Jacobian's rank at "
           "every configuration tried; e.g. coaxial or redundant axes), so a pose has no isolated solutions";
  if (n != 6) return "inverse kinematics here is for 6-joint chains; this one has " + std::to_string(n);
  if (!general_why.empty() && general_why.find("two or more prismatic") != std::string::npos)
    return "it has more than one prismatic joint (" + types_of(chain, 0, 6) + ") and no closed-form family (axes "
           "4, 5, 6 meeting, or axes 2, 3, 4 parallel); the general elimination takes at most one";
  return general_why;
}

}  // namespace

ClosedFormIK::ClosedFormIK(const Chain& chain, double tol) : chain_(chain), class_(classify(chain, tol)) {
  if (class_.family == Family::None) {
    std::string why;
    if (chain.dof() == 6) {
      // a chain with a prismatic joint has a single grouping with it as the root, nearly degenerate
      // near a family: within kNearSlideTol of one, that family's closed form on the chain itself
      // (below) does better (measured on the Stanford arm calibrated by 1e-8 … 1e-4 against 1e-3 …
      // 1e-1, where the elimination does); within kNearSlideBand both (the elimination's roots
      // cluster at the folds, θ2 near 0 or π on the Stanford arm, and it misses ~1 pose in 1 000)
      const bool slide = std::find(chain.joint_types().begin(), chain.joint_types().end(), JointType::Prismatic) !=
                         chain.joint_types().end();
      const bool near_slide = slide && tol < kNearSlideTol && classify(chain, kNearSlideTol).family != Family::None;
      if (!near_slide) try {
          general_ = std::make_shared<const General6R>(chain);
        } catch (const std::invalid_argument& e) {
          why = e.what();
        }
      // Should every grouping of the elimination be degenerate while a family holds nearly (to
      // kNearFamilyTol), that family's closed form on this very chain, every branch
      // Newton-polished on its fk, is the solver. With a prismatic joint, and for a 6R near a
      // spherical-wrist family whose elimination needs the eigenvalues (as a PUMA calibrated by
      // ≤ 1e-4: 57–59 µs per pose against ~20), it is tried first, the elimination where it is in
      // doubt (near the family's singularities, see near_family_starts).
      // The family at the smallest tolerance that has one (the closest classification: e.g. an
      // oblique wrist stays oblique), but kNearSlideBand for a prismatic chain beside the
      // elimination (its defect then measures how far the chain is from the family's orthogonal
      // wrist: the doubt thresholds and starts scale with it; measured on the Stanford arm
      // calibrated by 1e-2, 10 of 20 000 poses were lost with the closer, oblique, family)
      double near_tol = 0.0;
      Family near_family = Family::None;
      for (const double t : {kNearSlideTol, kNearFamilyTol, kNearSlideBand})
        if (near_family == Family::None && tol < t && (t == kNearSlideBand) == (slide && general_ != nullptr))
          near_tol = t, near_family = classify(chain, t).family;
      const bool eigen_only = general_ && general_->method() == General6RMethod::Eigenvalues &&
                              near_family == Family::SphericalWrist;
      if ((!general_ || slide || eigen_only) && near_family != Family::None) {
        try {
          near_ = std::make_shared<const ClosedFormIK>(chain, near_tol);
        } catch (const std::invalid_argument&) {
        }
      }
      if (general_ || near_) {
        max_branches_ = 16;
        scale_ = geometry(chain).scale;  // (a prismatic joint's limits are checked relative to it)
        for (int i = 0; i < 6; ++i) ax_[i].type = chain.joint_types()[i];
        return;
      }
    }
    throw std::invalid_argument("no inverse kinematics for this chain: " + not_solvable_reason(chain, why));
  }
  if (class_.reversed) {  // solve T⁻¹ for the reversed chain
    reversed_ = std::make_shared<const ClosedFormIK>(reversed_chain(chain), tol);
    return;
  }
  const Geometry g = geometry(chain);
  scale_ = g.scale;
  for (int i = 0; i < 6; ++i) ax_[i] = g.ax[i];
  home_inv_ = lie::inverse_se3(chain.home());
  home_inv_.topRightCorner<3, 1>() /= scale_;

  if (class_.family == Family::SphericalWrist) {
    double dist;
    wrist_centre_ = meeting_point(ax_ + 3, 3, &dist);
    // Joints 1–3 must move the wrist centre in three independent directions (else, e.g. with three
    // parallel revolute axes, a pose has a continuum of solutions): the 3×3 Jacobian of the centre
    // must be regular at some configuration.
    double best = 0.0;
    std::uint64_t state = 0x9E3779B97F4A7C15ull;
    for (int trial = 0; trial < 4 && best < 1e-9; ++trial) {
      Eigen::VectorXd q(6);
      for (int j = 0; j < 6; ++j) {
        const double u = lcg_uniform(state);
        q[j] = (ax_[j].type == JointType::Revolute) ? M_PI * u : 0.5 * scale_ * u;
      }
      Mat4 F;
      const Jacobian J = chain.jacobian_space(q, F);
      const Vec3 c = (F * (home_inv_ * Vec4(wrist_centre_.x(), wrist_centre_.y(), wrist_centre_.z(), 1.0 / scale_)))
                         .head<3>() * scale_;
      Mat3 Jc;
      for (int i = 0; i < 3; ++i) Jc.col(i) = J.col(i).tail<3>() + Vec3(J.col(i).head<3>()).cross(c);
      const Vec3 sv = Eigen::JacobiSVD<Mat3>(Jc).singularValues();
      best = std::max(best, sv[2] / std::max(sv[0], 1e-300));
    }
    if (best < 1e-9) {
      throw std::invalid_argument("degenerate positioning: joints 1-3 move the wrist centre in fewer than three "
                                  "independent directions (e.g. three parallel revolute axes), so a pose has a "
                                  "continuum of solutions");
    }
    const Axis& j2 = ax_[1];
    if (j2.type == JointType::Revolute) {
      r2_ = (ax_[2].type == JointType::Revolute) ? nearest_point(j2, ax_[2]) : j2.r;
    } else {
      e_dir_[0] = perpendicular(j2.a);
      e_dir_[1] = j2.a.cross(e_dir_[0]);
    }
    // invariants of joint 2 along joint 3's orbit of the wrist centre
    const Orbit o = orbit(ax_[2], wrist_centre_);
    centre_orbit_ = {o.type, o.o0, o.o1, o.o2};
    Poly3 f[2];
    joint2_invariants(j2, r2_, e_dir_, o, f);
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 3; ++j) f_[k][j] = f[k].c[j];
    const double n0 = std::hypot(f_[0][1], f_[0][2]), n1 = std::hypot(f_[1][1], f_[1][2]);
    const double det = f_[0][1] * f_[1][2] - f_[0][2] * f_[1][1];
    u_row_ = (n0 >= n1) ? 0 : 1;
    if (std::max(n0, n1) <= tol) {
      throw std::invalid_argument("degenerate positioning: the wrist centre does not move with joints 2 and 3");
    }
    if (std::abs(det) <= tol * n0 * n1 || std::min(n0, n1) <= tol) {
      u_free_ = true;  // mu·f does not depend on q3
      const int m = (n0 >= n1) ? 0 : 1, o2 = 1 - m;
      const double nm = (m == 0) ? n0 : n1;
      mu_[o2] = 1.0;
      mu_[m] = -(f_[o2][1] * f_[m][1] + f_[o2][2] * f_[m][2]) / (nm * nm);
    }
    oblique_wrist_ = class_.name.rfind("oblique", 0) == 0;
    defect_ = oblique_wrist_ ? dist : std::max({dist, std::abs(ax_[3].a.dot(ax_[4].a)), std::abs(ax_[4].a.dot(ax_[5].a))});
    reach_tol_ = std::max(1e-9, 100.0 * defect_);
    // wrist frame W: z = a4, y = a5, and a6 = Ry(β) z (orthogonal wrist)
    const Vec3 z = ax_[3].a, y = (ax_[4].a - ax_[4].a.dot(z) * z).normalized(), x = y.cross(z);
    Mat3 W;
    W << x, y, z;
    beta_ = detail::atan2(ax_[5].a.dot(x), ax_[5].a.dot(z));
    const Vec4 qW = lie::quat_from_matrix(W);
    wrist_conj_ = lie::quat_conj(qW);
    wrist_beta_ = lie::quat_mul(qW, Vec4(std::cos(0.5 * beta_), 0.0, std::sin(0.5 * beta_), 0.0));
    home_conj_ = lie::quat_conj(lie::quat_from_matrix(chain.home().topLeftCorner<3, 3>()));
  } else {
    const Vec3 n = ax_[1].a, a5 = ax_[4].a, a6 = ax_[5].a;
    p6_ = nearest_point(ax_[5], ax_[4]);
    // the UR subproblems when axes 5 and 6 meet up to rounding; the quartic (exact for any distance)
    // when they only do so to the classification's tolerance
    intersect56_ = line_distance(ax_[4], ax_[5]) <= 1e-13;
    defect_ = std::max(n.cross(ax_[2].a).norm(), n.cross(ax_[3].a).norm());
    reach_tol_ = std::max(1e-9, 10.0 * defect_);
    e_dir_[0] = perpendicular(n);
    if (intersect56_) {
      const double a5n = detail::atan2(a5.cross(n).norm(), a5.dot(n)), a56 = detail::atan2(a5.cross(a6).norm(), a5.dot(a6));
      const double h = std::sin(0.5 * (a5n - a56));
      hav_offset_ = h * h;
      hav_scale_ = std::sin(a5n) * std::sin(a56);
      const double t50 = rotation_angle(a5, a6, n);
      q50_ = {t50, std::cos(t50), std::sin(t50)};
    } else {
      // n·exp(q5 S5) p6 and n·R5 a6 in (1, cos q5, sin q5); their (cos, sin) block is regular,
      // |det| = |n × a5|² sin α56 times the distance of axes 5 and 6 (p6: the foot of their common
      // perpendicular on axis 6)
      const Orbit o5 = orbit(ax_[4], p6_), v5 = orbit(Axis{JointType::Revolute, a5, Vec3::Zero()}, a6);
      const Orbit* o[2] = {&o5, &v5};
      for (int k = 0; k < 2; ++k) eq5_[k][0] = n.dot(o[k]->o0), eq5_[k][1] = n.dot(o[k]->o1), eq5_[k][2] = n.dot(o[k]->o2);
      for (double sign : {1.0, -1.0}) {  // the q5 that turn a6 onto ±n, where the geometry allows
        const double t = rotation_angle(a5, a6, sign * n);
        const Vec3 r = v5.at(revolute(t));
        if ((r - sign * n).norm() <= 1e-12) align_sign_[nalign_] = sign, align_q5_[nalign_++] = t;
      }
    }
  }
}

int ClosedFormIK::max_solutions(bool limits, bool all_copies) const noexcept {
  if (reversed_) return reversed_->max_solutions(limits, all_copies);
  long long n = max_branches_;
  if (limits && all_copies)
    for (int i = 0; i < 6; ++i) n *= copies(i);
  return static_cast<int>(std::min<long long>(n, 1 << 30));
}

int ClosedFormIK::copies(int j) const noexcept {
  const double range = chain_.upper()[j] - chain_.lower()[j];
  if (ax_[j].type != JointType::Revolute || !(range < kMaxCopies * kTwoPi)) return 1;
  return static_cast<int>(std::floor(range / kTwoPi)) + 1;
}

int ClosedFormIK::wrist_oblique(const Mat3& R, const double* q_ref, const Raw& pos, Raw* raw) const {
  // R = R4 R5 R6 about axes a4, a5, a6 through the wrist centre. R6 fixes a6, so z = R5 a6 = R4ᵀ R a6
  // (subproblem 2): a5·z = a5·a6, a4·z = a4·v (v = R a6), |z| = 1 → z = α a4 + β a5 ± γ a4 × a5.
  const Vec3 a4 = ax_[3].a, a5 = ax_[4].a, a6 = ax_[5].a, v = R * a6, n = a4.cross(a5);
  const double k = a4.dot(a5), den = 1.0 - k * k;
  const double al = (a4.dot(v) - k * a5.dot(a6)) / den, be = (a5.dot(a6) - k * a4.dot(v)) / den;
  double g2 = (1.0 - al * al - be * be - 2.0 * al * be * k) / n.squaredNorm();
  if (g2 < -1e-9) return 0;
  const bool tangent = g2 <= 1e-14;  // one (double) root: send it through the fk refinement
  g2 = std::max(g2, 0.0);
  int m = 0;
  for (double sg : {1.0, -1.0}) {
    if (tangent && sg < 0) break;
    const Vec3 z = al * a4 + be * a5 + sg * std::sqrt(g2) * n;
    Raw& r = raw[m++];
    r = pos;
    const double t5 = rotation_angle(a5, a6, z);
    const bool singular = (z - a4.dot(z) * a4).norm() <= 1e-13;  // z ∥ a4: only θ4 ± θ6 counts
    const double t4 = singular ? (q_ref ? q_ref[3] : 0.0) : rotation_angle(a4, z, v);
    const Mat3 R6 = (lie::exp_so3(t4 * a4) * lie::exp_so3(t5 * a5)).transpose() * R;
    const Vec3 x = perpendicular(a6);
    r.q[3] = t4, r.q[4] = t5, r.q[5] = rotation_angle(a6, x, R6 * x);
    if (singular) r.flags |= kWristSingular;
    if (tangent) r.residual += 1.0;
  }
  return m;
}

int ClosedFormIK::wrist(const Vec4* q, const Raw* pos, int m, const double* q_ref, Raw* raw) const {
  // Aydın–Kucuk eqs. (42)–(44): in the wrist frame, q = q(Wᵀ R456 W Ry(β)) = q(Rz(θ4) Ry(b) Rz(θ6)),
  // b = θ5 + β, is [c(b/2) c((θ4+θ6)/2), −s(b/2) s((θ4−θ6)/2), s(b/2) c((θ4−θ6)/2), c(b/2) s((θ4+θ6)/2)].
  // So θ4 and θ6 are the arguments of (q0 + i q3)(q2 ∓ i q1) (in (−π, π] directly), b/2 that of
  // cb + i sb. The m ≤ 2 positioning branches are done together: their atan2 calls go in pairs.
  double cb[2], sb[2], b[2], t4[2], t6[2];
  for (int i = 0; i < m; ++i) {
    cb[i] = std::sqrt(q[i][0] * q[i][0] + q[i][3] * q[i][3]), sb[i] = std::sqrt(q[i][1] * q[i][1] + q[i][2] * q[i][2]);
    const double re4 = q[i][0] * q[i][2] + q[i][3] * q[i][1], im4 = q[i][3] * q[i][2] - q[i][0] * q[i][1];
    const double re6 = q[i][0] * q[i][2] - q[i][3] * q[i][1], im6 = q[i][3] * q[i][2] + q[i][0] * q[i][1];
    const double ys[2] = {im4, im6}, xs[2] = {re4, re6};
    double th[2];
    detail::atan2_pair(ys, xs, th);
    t4[i] = th[0], t6[i] = th[1];
  }
  if (m == 2) {
    detail::atan2_pair(sb, cb, b);
  } else {
    b[0] = detail::atan2(sb[0], cb[0]);
  }
  const double ref4 = q_ref ? q_ref[3] : 0.0;
  int n = 0;
  auto put = [&](int i, double a4, double bb, double a6, std::uint8_t fl) {
    raw[n] = pos[i];
    raw[n].q[3] = a4;
    raw[n].q[4] = bb - beta_;
    raw[n].q[5] = a6;
    raw[n++].flags |= fl;
  };
  for (int i = 0; i < m; ++i) {
    b[i] *= 2.0;
    if (sb[i] <= 1e-13) {  // b = 0: only θ4 + θ6 is determined
      put(i, ref4, b[i], 2.0 * detail::atan2(q[i][3], q[i][0]) - ref4, kWristSingular);
    } else if (cb[i] <= 1e-13) {  // b = π: only θ4 − θ6 is determined
      put(i, ref4, b[i], ref4 - 2.0 * detail::atan2(-q[i][1], q[i][2]), kWristSingular);
    } else {
      put(i, t4[i], b[i], t6[i], 0);
      put(i, t4[i] - std::copysign(M_PI, t4[i]), -b[i], t6[i] - std::copysign(M_PI, t6[i]), 0);  // the flip, +π
    }
  }
  return n;
}

Vec3 ClosedFormIK::wrist_centre_of(const Mat4& T) const {
  // c = T M⁻¹ p0 (home_inv_ holds M⁻¹ with scaled translation)
  return T.topLeftCorner<3, 3>() * (home_inv_.topLeftCorner<3, 3>() * wrist_centre_ + home_inv_.topRightCorner<3, 1>()) +
         T.topRightCorner<3, 1>() / scale_;
}

int ClosedFormIK::solve_spherical(const Mat4& T, const double* q_ref, Raw* raw) const {
  const Vec3 centre = wrist_centre_of(T);
  const Axis& j1 = ax_[0];
  const Axis& j2 = ax_[1];
  const Axis& j3 = ax_[2];
  const Orbit oy = orbit(j1, centre);
  Poly3 g[2];
  joint2_invariants(j2, r2_, e_dir_, oy, g);
  Poly3 f[2];
  for (int k = 0; k < 2; ++k) f[k] = {{f_[k][0], f_[k][1], f_[k][2]}};
  const Var ref_w = (j1.type == JointType::Revolute) ? revolute(q_ref ? -q_ref[0] : 0.0)
                                                     : Var{q_ref ? -q_ref[0] / scale_ : 0.0, 1.0, 0.0};
  const int ku = u_row_;

  Var us[4], ws[4];
  std::uint8_t fl[4] = {0, 0, 0, 0};
  int npos = 0;
  auto u_from_w = [&](const Var& w, int k, std::uint8_t flag) {  // f_k(u) = g_k(w)
    const Poly3 e{{f[k].c[0] - g[k].at(j1.type, w), f[k].c[1], f[k].c[2]}};
    Var r[2];
    const int nr = solve_poly3(j3.type, e, r, reach_tol_);
    for (int i = 0; i < nr && npos < 4; ++i) us[npos] = r[i], ws[npos] = w, fl[npos++] = flag;
  };
  constexpr double tol = 1e-9;
  if (u_free_) {
    const Poly3 e{{mu_[0] * (g[0].c[0] - f[0].c[0]) + mu_[1] * (g[1].c[0] - f[1].c[0]),
                   mu_[0] * g[0].c[1] + mu_[1] * g[1].c[1], mu_[0] * g[0].c[2] + mu_[1] * g[1].c[2]}};
    if (e.c[1] * e.c[1] + e.c[2] * e.c[2] <= tol * tol) {
      if (std::abs(e.c[0]) <= 1e-7) u_from_w(ref_w, ku, kPositionSingular);
    } else {
      Var w[2];
      const int nw = solve_poly3(j1.type, e, w, reach_tol_);
      for (int i = 0; i < nw; ++i) u_from_w(w[i], ku, 0);
    }
  } else {
    const double n0 = std::sqrt(g[0].c[1] * g[0].c[1] + g[0].c[2] * g[0].c[2]);
    const double n1 = std::sqrt(g[1].c[1] * g[1].c[1] + g[1].c[2] * g[1].c[2]);
    const double D = g[0].c[1] * g[1].c[2] - g[0].c[2] * g[1].c[1];
    if (std::max(n0, n1) <= tol) {
      u_from_w(ref_w, ku, kPositionSingular);
    } else if (std::abs(D) <= tol * n0 * n1 || std::min(n0, n1) <= tol) {
      const int m = (n0 >= n1) ? 0 : 1, o = 1 - m;
      const double nm = (m == 0) ? n0 : n1;
      const double lam = -(g[o].c[1] * g[m].c[1] + g[o].c[2] * g[m].c[2]) / (nm * nm);
      const Poly3 e{{f[o].c[0] - g[o].c[0] + lam * (f[m].c[0] - g[m].c[0]), f[o].c[1] + lam * f[m].c[1],
                     f[o].c[2] + lam * f[m].c[2]}};
      Var u[2];
      const int nu = solve_poly3(j3.type, e, u, reach_tol_);
      for (int i = 0; i < nu; ++i) {
        const Poly3 ew{{g[m].c[0] - f[m].at(j3.type, u[i]), g[m].c[1], g[m].c[2]}};
        Var w[2];
        const int nw = solve_poly3(j1.type, ew, w, reach_tol_);
        for (int k = 0; k < nw && npos < 4; ++k) us[npos] = u[i], ws[npos] = w[k], fl[npos++] = 0;
      }
    } else {
      // Pieper's quartic: G φ(w) = h(u) → φ = N(u)/D; R: φ1² + φ2² = 1, P: φ2 = φ1².
      Poly3 h[2];
      for (int k = 0; k < 2; ++k) h[k] = {{f[k].c[0] - g[k].c[0], f[k].c[1], f[k].c[2]}};
      Poly3 N1, N2;
      for (int j = 0; j < 3; ++j) {
        N1.c[j] = g[1].c[2] * h[0].c[j] - g[0].c[2] * h[1].c[j];
        N2.c[j] = g[0].c[1] * h[1].c[j] - g[1].c[1] * h[0].c[j];
      }
      const bool w_rev = j1.type == JointType::Revolute;
      // the constraint on φ = N/D as a polynomial in u's basis (mul: the product in that basis,
      // whose first three coefficients are the Poly3 ones): R: N1² + N2² − D², P: N1² − D N2
      auto constraint = [&](auto&& mul, double* t) {
        mul(N1, N1, t, 1.0);
        if (w_rev) {
          mul(N2, N2, t, 1.0);
          t[0] -= D * D;
        } else {
          for (int j = 0; j < 3; ++j) t[j] -= D * N2.c[j];
        }
      };
      Var roots[4];
      int nr = 0;
      if (j3.type == JointType::Revolute) {
        double t[5] = {0, 0, 0, 0, 0};
        constraint(add_trig_product, t);
        nr = trig_quartic_roots(t, roots);
      } else {
        auto mul = [](const Poly3& p, const Poly3& q, double* t, double s) {
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) t[i + j] += s * p.c[i] * q.c[j];
        };
        double t[5] = {0, 0, 0, 0, 0};
        constraint(mul, t);
        double r[4];
        bool clustered[4];
        nr = poly::real_roots(t, 4, r, 1e-6, clustered);
        for (int k = 0; k < nr; ++k) roots[k] = {r[k], 1.0, 0.0, clustered[k]};
      }
      for (int k = 0; k < nr && npos < 4; ++k) {
        const Var& u = roots[k];
        const double p1 = N1.at(j3.type, u) / D, p2 = N2.at(j3.type, u) / D;
        us[npos] = u;
        if (w_rev) {
          const double nn = std::sqrt(p1 * p1 + p2 * p2);
          ws[npos] = {detail::atan2(p2, p1), p1 / nn, p2 / nn};
        } else {
          ws[npos] = {p1, 1.0, 0.0};
        }
        fl[npos++] = 0;
      }
    }
  }

  // The wrist rotation by quaternion-vector algebra (Aydın–Kucuk eq. 15): q456 = q123* q_T q_M*.
  const Vec4 qTM = lie::quat_mul(lie::quat_from_matrix(T.topLeftCorner<3, 3>()), home_conj_);
  // the orthogonal wrist takes W* q456 Ry(β) = (q123 W)* (q_T q_M* Ry(β)), W = wrist_conj_*
  const Vec4 right = oblique_wrist_ ? qTM : lie::quat_mul(qTM, wrist_beta_);
  const Vec4 wc = oblique_wrist_ ? Vec4(1.0, 0.0, 0.0, 0.0) : lie::quat_conj(wrist_conj_);
  const Orbit ox{centre_orbit_.type, centre_orbit_.o0, centre_orbit_.o1, centre_orbit_.o2};
  // Branches in pairs, so that their atan2 calls (θ2, the wrist) go in pairs.
  int nraw = 0;
  Vec3 y = Vec3::Zero();  // the orbit point and quaternion of joint 1, shared by branches with the same w
  Vec4 q1 = Vec4::Zero();
  for (int i0 = 0; i0 < npos; i0 += 2) {
    const int m = std::min(2, npos - i0);
    Raw p[2]{};
    Vec4 q456[2];
    double c2[2], s2[2];
    for (int h = 0; h < m; ++h) {
      const int i = i0 + h;
      if (i == 0 || ws[i].q != ws[i - 1].q) y = oy.at(ws[i]);  // branches come in pairs sharing w
      const Vec3 x = ox.at(us[i]);
      p[h].flags = fl[i];
      p[h].q[2] = us[i].q;
      p[h].q[0] = -ws[i].q;
      if (j2.type == JointType::Revolute) {
        // subproblem 1 about axis 2, with the invariants' mismatch as the residual
        const Vec3 xr = x - j2.r, yr = y - j2.r;
        const double hx = j2.a.dot(xr), hy = j2.a.dot(yr);
        const Vec3 xp = xr - hx * j2.a, yp = yr - hy * j2.a;
        c2[h] = xp.dot(yp), s2[h] = j2.a.dot(xp.cross(yp));
        p[h].residual = std::abs(hx - hy) + std::abs(xp.norm() - yp.norm()) + tangent_penalty({us[i], ws[i]});
      } else {
        const Vec3 d = y - x;
        p[h].q[1] = j2.a.dot(d);
        p[h].residual = (d - p[h].q[1] * j2.a).norm() + tangent_penalty({us[i], ws[i]});
      }
    }
    if (j2.type == JointType::Revolute) {
      double t2[2];
      if (m == 2) {
        detail::atan2_pair(s2, c2, t2);
      } else {
        t2[0] = detail::atan2(s2[0], c2[0]);
      }
      for (int h = 0; h < m; ++h) p[h].q[1] = t2[h];
    }
    for (int h = 0; h < m; ++h) {
      const int i = i0 + h;
      Var v2{p[h].q[1], 1.0, 0.0};
      if (j2.type == JointType::Revolute) {
        const double nn = std::sqrt(c2[h] * c2[h] + s2[h] * s2[h]);
        v2.c = c2[h] / nn, v2.s = s2[h] / nn;
      }
      if (i == 0 || ws[i].q != ws[i - 1].q) q1 = joint_quat(j1, {-ws[i].q, ws[i].c, -ws[i].s});
      const Vec4 q3w = oblique_wrist_ ? joint_quat(j3, us[i]) : lie::quat_mul(joint_quat(j3, us[i]), wc);
      const Vec4 q123w = lie::quat_mul(lie::quat_mul(q1, joint_quat(j2, v2)), q3w);
      for (int k = 0; k < 3; ++k)
        if (ax_[k].type == JointType::Prismatic) p[h].q[k] *= scale_;
      q456[h] = lie::quat_mul(lie::quat_conj(q123w), right);
    }
    if (oblique_wrist_) {
      for (int h = 0; h < m; ++h) nraw += wrist_oblique(lie::quat_to_matrix(q456[h]), q_ref, p[h], raw + nraw);
    } else {
      nraw += wrist(q456, p, m, q_ref, raw + nraw);
    }
  }
  return nraw;
}

int ClosedFormIK::solve_parallel(const Mat4& T, const double* q_ref, Raw* raw) const {
  // Axes 2, 3, 4 parallel to n: their rotations keep n-components of points and fix n itself. With
  // P = T M⁻¹ p6 (p6 on axis 6, nearest to axis 5) and X = R_T R_Mᵀ, w = −q1:
  //   n·exp(w S1) P = n·exp(q5 S5) p6   (position along n)
  //   n·Rot(a1, w) X a6 = n·R5 a6       (the angle between n and axis 6)
  // On a UR arm p6 is on axis 5 as well: the first gives q1 alone (subproblem 4), the second then
  // q5. Otherwise both are linear in (cos, sin) of w and of q5, (c5, s5) = B⁻¹(e(w) − β0), and
  // c5² + s5² = 1 is a quartic in w. Then q6 by subproblem 1, θ2 + θ3 + θ4 from the rotation, and
  // the planar joints 2, 3 by subproblems 3 and 1.
  const Axis &j1 = ax_[0], &j2 = ax_[1], &j3 = ax_[2], &j4 = ax_[3], &j5 = ax_[4], &j6 = ax_[5];
  const Vec3 n = j2.a;
  const double s3 = (j3.a.dot(n) > 0.0) ? 1.0 : -1.0, s4 = (j4.a.dot(n) > 0.0) ? 1.0 : -1.0;
  const Mat3 X = T.topLeftCorner<3, 3>() * chain_.home().topLeftCorner<3, 3>().transpose();  // R_T R_Mᵀ
  const Vec3 pG = T.topLeftCorner<3, 3>() * home_inv_.topRightCorner<3, 1>() + T.topRightCorner<3, 1>() / scale_;
  auto G = [&](const Vec3& p) { return Vec3(X * p + pG); };  // T M⁻¹ on normalized points
  auto neg = [](const Var& v) { return Var{-v.q, v.c, -v.s, v.tangent}; };
  const Vec3 xa = X * j6.a;
  const Orbit o1 = orbit(j1, G(p6_));  // exp(w S1) P
  const Poly3 e1{{n.dot(o1.o0), n.dot(o1.o1), n.dot(o1.o2)}};
  const Var ref_w = revolute(q_ref ? -q_ref[0] : 0.0);

  Pair pairs[kMaxPairs];
  int npair = 0;
  if (intersect56_) {
    const Poly3 e{{e1.c[0] - n.dot(p6_), e1.c[1], e1.c[2]}};
    Var w1[2];
    int n1;
    std::uint8_t flag1 = 0;
    if (e.c[1] * e.c[1] + e.c[2] * e.c[2] <= 1e-24) {  // p6 on axis 1: q1 free
      if (std::abs(e.c[0]) > 1e-7) return 0;
      w1[0] = ref_w, n1 = 1, flag1 = kPositionSingular;
    } else {
      n1 = solve_poly3(JointType::Revolute, e, w1, reach_tol_);
    }
    for (int a = 0; a < n1; ++a) {
      // q5 (subproblem 4 in haversine form, accurate near the wrist singularity): the angle γ between
      // n and R5(q5) a6 equals the one between v6 = Xᵀ R1 n and a6, and on the cone of R5 a6 about a5
      // hav γ = hav(α5n − α56) + sin α5n sin α56 hav(q5 − q50).
      const Vec3 m = rotate(j1.a, neg(w1[a]), n);  // R1 n; γ is also the angle between it and X a6
      const double sn = m.cross(xa).norm(), cs = m.dot(xa);
      const double hav_g = (cs > 0.0) ? sn * sn / (2.0 * (1.0 + cs)) : 0.5 * (1.0 - cs);  // sin²(γ/2)
      const double havd = (hav_g - hav_offset_) / hav_scale_;
      if (!(havd >= -1e-12 && havd <= 1.0 + 1e-12)) continue;
      // q5 = q50 ± D with sin²(D/2) = havd
      const double h = std::clamp(havd, 0.0, 1.0), cD = 1.0 - 2.0 * h, sD = 2.0 * std::sqrt(h * (1.0 - h));
      for (double sign : {1.0, -1.0}) {
        if (sign < 0.0 && sD <= 1e-15) break;
        const double c = q50_.c * cD - sign * q50_.s * sD, s = q50_.s * cD + sign * q50_.c * sD;
        pairs[npair++] = {w1[a], {detail::atan2(s, c), c, s}, std::abs(e.at(JointType::Revolute, w1[a])) +
                                                                tangent_penalty({w1[a]}), flag1};
      }
    }
  } else {
    npair = skew_pairs(j1.a, n, xa, e1, eq5_, j5.a.cross(n).norm(), align_q5_, align_sign_, nalign_, ref_w, pairs);
    if (npair == 0) return 0;
  }

  const Vec3& eperp = e_dir_[0];  // a unit vector ⊥ n
  // With axes 4 and 6 aligned, θ4 is free but for the planar reach: the point x = exp(θ4 S4) x5
  // must lie at a distance ρ from axis 3 with |D − ℓ| ≤ ρ ≤ D + ℓ (ℓ: axes 2–3, D: target–axis 2).
  // Keep the preferred θ4 when it is feasible, else take the nearest feasible one.
  auto feasible_theta4 = [&](double preferred, const Vec3& x5, const Vec3& target) {
    const Orbit o4 = orbit(j4, x5);
    const Vec3 e0 = o4.o0 - j3.r - n.dot(o4.o0 - j3.r) * n;
    const Poly3 rho2{{e0.dot(e0) + o4.o1.dot(o4.o1), 2 * e0.dot(o4.o1), 2 * e0.dot(o4.o2)}};
    const Vec3 l = j3.r - j2.r - n.dot(j3.r - j2.r) * n, t = target - j2.r - n.dot(target - j2.r) * n;
    const double ell = l.norm(), D = t.norm(), lo = (D - ell) * (D - ell), hi = (D + ell) * (D + ell);
    const double r = rho2.at(JointType::Revolute, revolute(preferred));
    if (r >= lo - 1e-12 && r <= hi + 1e-12) return preferred;
    double best = preferred, best_d = 1e300;
    for (double bound : {lo, hi}) {
      Var th[2];
      const int k = solve_poly3(JointType::Revolute, Poly3{{rho2.c[0] - bound, rho2.c[1], rho2.c[2]}}, th, reach_tol_);
      for (int i = 0; i < k; ++i) {
        const double dd = std::abs(wrap_pi(th[i].q - preferred));
        if (dd < best_d) best_d = dd, best = th[i].q;
      }
    }
    return best;
  };
  int nraw = 0;
  for (int a = 0; a < npair; ++a) {
    const Var q1 = neg(pairs[a].w), q5 = pairs[a].q5;
    const std::uint8_t flag1 = pairs[a].flags;
    double res5 = pairs[a].residual;
    // planar joints 2, 3: exp(q2 S2) exp(q3 S3) x = target, distances to axis 2 in the plane ⊥ n
    auto planar = [&](const Vec3& x, const Vec3& target, auto&& emit) {
      const Orbit o3 = orbit(j3, x);
      const Vec3 d = o3.o0 - j2.r - n.dot(o3.o0 - j2.r) * n;
      const Vec3 dp = target - j2.r - n.dot(target - j2.r) * n;
      const Poly3 e3{{d.dot(d) + o3.o1.dot(o3.o1) - dp.dot(dp), 2 * d.dot(o3.o1), 2 * d.dot(o3.o2)}};
      Var q3s[2];
      const int n3 = solve_poly3(JointType::Revolute, e3, q3s, reach_tol_);
      for (int c = 0; c < n3; ++c) {
        const Vec3 x3 = o3.at(q3s[c]) - j2.r;
        const Vec3 xp = x3 - n.dot(x3) * n;
        const Var q2 = unit_angle(xp.dot(dp), n.dot(xp.cross(dp)));
        emit(q2.q, q3s[c].q, std::max(res5, std::abs(xp.norm() - dp.norm())) + tangent_penalty({q3s[c]}));
      }
    };
    auto put = [&](double q2, double q3, double q4, double q6, double res, std::uint8_t flags) {
      Raw& r = raw[nraw++];
      r.flags = flags;
      r.q[0] = q1.q, r.q[1] = q2, r.q[2] = q3, r.q[3] = q4, r.q[4] = q5.q, r.q[5] = q6;
      r.residual = res;
    };
    // q6: R6 (Xᵀ R1 n) = R5ᵀ n (subproblem 1)
    const Vec3 v6 = X.transpose() * rotate(j1.a, q1, n), w6 = rotate(j5.a, neg(q5), n);
    const Vec3 v6p = v6 - v6.dot(j6.a) * j6.a, w6p = w6 - w6.dot(j6.a) * j6.a;
    if (v6p.norm() <= 1e-12 || w6p.norm() <= 1e-12) {
      // axes 4 and 6 aligned (R5 a6 = σ n): θ4 from q_ref (else the nearest feasible); the planar
      // chain carries x5 = exp(q5 S5) p6 (fixed by joint 6) to exp(−q1 S1) P, and
      // R1ᵀ X R5ᵀ = Rot(n, θ2 + s3 θ3 + s4 θ4 + σ θ6)
      const Vec3 target = o1.at(pairs[a].w);
      const Vec3 x5 = intersect56_ ? p6_ : orbit(j5, p6_).at(q5);
      const double t4 = feasible_theta4(q_ref ? q_ref[3] : 0.0, x5, target);
      const double sigma = (n.dot(rotate(j5.a, q5, j6.a)) > 0.0) ? 1.0 : -1.0;
      const Vec3 re = rotate(j1.a, neg(q1), X * rotate(j5.a, neg(q5), eperp));
      const double phi = detail::atan2(n.dot(eperp.cross(re)), eperp.dot(re));
      planar(orbit(j4, x5).at(revolute(t4)), target, [&](double q2, double q3, double res) {
        put(q2, q3, t4, sigma * (phi - q2 - s3 * q3 - s4 * t4), res, flag1 | kWristSingular);
      });
      continue;
    }
    res5 = std::max(res5, std::abs(v6p.norm() - w6p.norm()));  // the q6 match (subproblem 1)
    const Var q6 = unit_angle(v6p.dot(w6p), j6.a.dot(v6p.cross(w6p)));
    // θ2 + s3 θ3 + s4 θ4: the rotation R1ᵀ X R6ᵀ R5ᵀ about n
    const Vec3 r234e = rotate(j1.a, neg(q1), X * rotate(j6.a, neg(q6), rotate(j5.a, neg(q5), eperp)));
    const double t234 = detail::atan2(n.dot(eperp.cross(r234e)), eperp.dot(r234e));
    // exp(q2 S2) exp(q3 S3) r4 = exp(−q1 S1) G exp(−q6 S6) exp(−q5 S5) r4 (subproblems 3, 1)
    const Vec3 p4 = orbit(j1, G(orbit(j6, orbit(j5, j4.r).at(neg(q5))).at(neg(q6)))).at(neg(q1));
    planar(j4.r, p4, [&](double q2, double q3, double res) {
      put(q2, q3, s4 * (t234 - q2 - s3 * q3), q6.q, res, flag1);
    });
  }
  return nraw;
}

bool ClosedFormIK::near_family_starts(const Mat4& T, Raw* raw, int& nraw, int capacity, bool singular_starts) const {
  const int n0 = nraw;
  bool doubt = defect_ > kNearFamilyTol;  // a family this far off (kNearSlideBand): the elimination always
  // a double root of the family's closed form (a fold: the pose on the boundary of a branch's
  // reach, residual ≥ 1) stands for two solutions of the chain, or none, within ~√defect of it;
  // Newton from the fold point itself meets a nearly singular J
  for (int i = 0; i < n0; ++i)
    if (raw[i].residual >= 1.0 && !(raw[i].flags & (kWristSingular | kPositionSingular))) {
      doubt = true;
      if (nraw + 2 > capacity) continue;
      double s[12];
      const int k = detail::fold_starts(chain_, T, raw[i].q, scale_, s);
      for (int j = 0; j < k; ++j, ++nraw) raw[nraw] = raw[i], std::copy(s + 6 * j, s + 6 * j + 6, raw[nraw].q);
    }
  if (class_.family != Family::SphericalWrist) return doubt;
  // Near the family's singular sets the chain's solutions move by ~defect / σ_min from the
  // family's, so Newton from these may miss some when σ_min is below ~√defect: the wrist
  // (axes 4 and 6 nearly parallel) or the wrist centre's 3 × 3 Jacobian in joints 1–3 (its
  // determinant over its largest squared column, lengths in units of the reach).
  // Where the elimination solves the poses in doubt, that is all; else (the only solver) more starts.
  // A nearly singular wrist (axes 4 and 6 within 20 defect, at most 0.02, of parallel): only θ4 ±
  // θ6 is well determined by the family's wrist, θ4 itself moved by up to ~defect / sin θ5 on the
  // chain: starts with θ4 turned by kπ/4 (and θ6 back, keeping the sum or difference), the other
  // joints first fitted with θ4 held (a regular least-squares problem there). A nearly singular
  // wrist centre (the same measure for the 3 × 3 Jacobian, e.g. the centre near axis 1 or 2: a
  // free joint for the family): starts turned by kπ/4 along its null vector n, the joint with the
  // largest share of n held for the fit.
  const double near_singular = std::sqrt(defect_), start_below = singular_starts ? std::min(20.0 * defect_, 0.02) : -1.0;
  auto add_starts = [&](int i, const double* dq, int held) {
    doubt = doubt || nraw + 7 > capacity;
    for (int k = 1; k < 8 && nraw < capacity; ++k, ++nraw) {
      raw[nraw] = raw[i];
      for (int j = 0; j < 6; ++j) raw[nraw].q[j] += k * M_PI / 4.0 * dq[j];
      raw[nraw].flags &= ~(kWristSingular | kPositionSingular), raw[nraw].residual = 1.0;
      detail::refine_on_fk(chain_, T, raw[nraw].q, held, scale_, 4, 1.0);
    }
  };
  const Vec3 c = scale_ * wrist_centre_of(T);
  for (int i = 0, n1 = nraw; i < n1; ++i) {
    const Jacobian J = chain_.jacobian_space(Eigen::Map<const Eigen::Matrix<double, 6, 1>>(raw[i].q));
    const Vec3 a4 = J.col(3).head<3>(), a6 = J.col(5).head<3>();
    Mat3 Jc;
    for (int j = 0; j < 3; ++j) {
      const Vec3 w = J.col(j).head<3>();
      Jc.col(j) = (Vec3(J.col(j).tail<3>()) + w.cross(c)) / (w.squaredNorm() > 0.0 ? scale_ : 1.0);
    }
    const double big = std::max({Jc.col(0).squaredNorm(), Jc.col(1).squaredNorm(), Jc.col(2).squaredNorm()});
    const double wrist = a4.cross(a6).norm(), centre = std::abs(Jc.determinant()) / big;
    doubt = doubt || wrist < near_singular || centre < near_singular;
    if (wrist <= start_below) {
      const double sign = a4.dot(a6) > 0.0 ? 1.0 : -1.0, dq[6] = {0, 0, 0, 1, 0, -sign};
      add_starts(i, dq, 3);
    }
    if (centre <= start_below) {
      Vec3 n = Vec3::Zero();  // the rows' largest cross product
      for (int a = 0; a < 3; ++a) {
        const Vec3 m = Vec3(Jc.row(a)).cross(Vec3(Jc.row((a + 1) % 3)));
        if (m.squaredNorm() > n.squaredNorm()) n = m;
      }
      if (!(n.squaredNorm() > 0.0)) continue;
      n.normalize();
      int held = 0;
      double dq[6] = {0, 0, 0, 0, 0, 0};
      for (int j = 0; j < 3; ++j) {
        dq[j] = n[j] * (ax_[j].type == JointType::Revolute ? 1.0 : scale_);
        if (std::abs(n[j]) > std::abs(n[held])) held = j;
      }
      add_starts(i, dq, held);
    }
  }
  return doubt;
}

bool ClosedFormIK::verify_and_refine(const Mat4& T, double* q, int fixed) const {
  // a family that holds only approximately (a tolerance beyond 1e-6) leaves candidates further off
  return defect_ > 1e-6 ? detail::refine_on_fk(chain_, T, q, fixed, scale_, 20, 0.3)
                        : detail::refine_on_fk(chain_, T, q, fixed, scale_, 6, 1e-3);
}

namespace {

/// Sorts rows (6 each, with their flags and free intervals when given) by distance to q_ref, ties in order:
/// O(k log k), the permutation in a stack buffer for up to 256 rows (the heap beyond).
void sort_rows(double* out, std::uint8_t* flags, double* free_interval, int k, const double* q_ref) {
  constexpr int kStack = 256, F = ClosedFormIK::kFreePerRow;
  std::pair<double, int> few[kStack];
  std::vector<std::pair<double, int>> many;
  std::pair<double, int>* key = few;
  if (k > kStack) many.resize(k), key = many.data();
  for (int r = 0; r < k; ++r) {
    double s = 0.0;
    for (int j = 0; j < 6; ++j) s += (out[6 * r + j] - q_ref[j]) * (out[6 * r + j] - q_ref[j]);
    key[r] = {s, r};
  }
  std::sort(key, key + k);  // ties by row index: the order found (std::stable_sort would allocate)
  // apply the permutation in place, cycle by cycle (row r receives row key[r].second)
  auto move = [&](int to, int from) {
    std::copy(out + 6 * from, out + 6 * from + 6, out + 6 * to);
    if (flags) flags[to] = flags[from];
    if (free_interval) std::copy(free_interval + F * from, free_interval + F * from + F, free_interval + F * to);
  };
  for (int start = 0; start < k; ++start) {
    if (key[start].second < 0) continue;
    double row[6], fi[F] = {};
    const std::uint8_t fl = flags ? flags[start] : 0;
    std::copy(out + 6 * start, out + 6 * start + 6, row);
    if (free_interval) std::copy(free_interval + F * start, free_interval + F * start + F, fi);
    int r = start;
    while (true) {
      const int from = key[r].second;
      key[r].second = -1;
      if (from == start) {
        std::copy(row, row + 6, out + 6 * r);
        if (flags) flags[r] = fl;
        if (free_interval) std::copy(fi, fi + F, free_interval + F * r);
        break;
      }
      move(r, from);
      r = from;
    }
  }
}

/// The δ (mod 2π) with q + s δ inside [lo, hi] for some 2π copy: the arc [a, a + len] (len ≥ 2π: all δ).
struct Arc {
  double a, len;
};

Arc arc_of(double q, double s, double lo, double hi) noexcept {
  if (!(hi - lo < kTwoPi)) return {0.0, HUGE_VAL};
  return s > 0.0 ? Arc{lo - q, hi - lo} : Arc{q - hi, hi - lo};
}

/// The pieces (≤ 2) of the intersection of two arcs, as [lo, hi] ranges of δ (lo in A's turn).
int intersect_arcs(const Arc& A, const Arc& B, double (*piece)[2]) noexcept {
  if (!(A.len < kTwoPi) || !(B.len < kTwoPi)) {
    const Arc& C = A.len < kTwoPi ? A : B;
    piece[0][0] = C.a, piece[0][1] = C.a + std::min(C.len, HUGE_VAL);
    return 1;
  }
  const double b = B.a - A.a - kTwoPi * std::floor((B.a - A.a) / kTwoPi);  // in [0, 2π)
  int n = 0;
  for (const double start : {b - kTwoPi, b}) {
    const double lo = std::max(0.0, start), hi = std::min(A.len, start + B.len);
    if (lo <= hi) piece[n][0] = A.a + lo, piece[n][1] = A.a + hi, ++n;
  }
  return n;
}

}  // namespace

bool ClosedFormIK::wrist_within_limits(const Mat4& T, double* q, bool keep, double* sigma_out) const {
  // At a singular wrist the current axes of joints 4 and 6 are one line, S4 = σ S6, so
  // q + δ (e4 − σ e6) is a motion of the arm that keeps the pose (e^{δ S4} e^{−σδ S6} = I, and S6
  // stays put under the rotation about its own line). δ is chosen so that joints 4 and 6 are both
  // inside their limits: δ = 0 when it is so (keep: θ4 came from q_ref), else the nearest such δ;
  // without q_ref the middle of the feasible arc. *sigma_out gets σ (left 0 when only nearly singular).
  const Eigen::Map<const Eigen::Matrix<double, 6, 1>> qv(q);
  const Jacobian J = chain_.jacobian_space(qv);
  const Vec3 w4 = J.col(3).head<3>(), w6 = J.col(5).head<3>();
  const double sigma = w4.dot(w6) > 0.0 ? 1.0 : -1.0;
  if ((w4 - sigma * w6).norm() > 1e-9 || (J.col(3).tail<3>() - sigma * J.col(5).tail<3>()).norm() > 1e-9 * scale_)
    return true;  // only nearly singular: the representative as it is (its joints are not free)
  *sigma_out = sigma;
  const Arc a4 = arc_of(q[3], 1.0, chain_.lower()[3], chain_.upper()[3]);
  const Arc a6 = arc_of(q[5], -sigma, chain_.lower()[5], chain_.upper()[5]);
  double piece[2][2];
  const int np = intersect_arcs(a4, a6, piece);
  if (np == 0) return false;
  if (!(a4.len < kTwoPi) && !(a6.len < kTwoPi)) return true;  // no limit binds: θ4 as chosen
  double delta = 0.0, best = HUGE_VAL;
  for (int k = 0; k < np; ++k) {
    // the piece's δ nearest 0 (mod 2π), or its middle
    const double lo = piece[k][0], hi = piece[k][1];
    double d, cost;
    if (keep) {
      cost = HUGE_VAL, d = 0.0;
      for (double m = std::floor(lo / kTwoPi); m <= std::floor(lo / kTwoPi) + 1.0; m += 1.0) {
        const double z = kTwoPi * m, c = std::clamp(z, lo, hi);  // 0's copy z, or the end nearest it
        if (std::abs(c - z) < cost) cost = std::abs(c - z), d = c;
      }
    } else {
      d = 0.5 * (lo + hi);
      cost = -(hi - lo);  // the longest piece
    }
    if (cost < best) best = cost, delta = d;
  }
  double moved[6];
  std::copy(q, q + 6, moved);
  moved[3] += delta, moved[5] -= sigma * delta;
  if (!detail::refine_on_fk(chain_, T, moved, 3, scale_, 3, 1e-6)) return true;  // rounding aside, exact
  std::copy(moved, moved + 6, q);
  return true;
}

namespace {

/// The lowest 2π copy of the angle q at or above lo − eps.
double first_copy_above(double q, double lo, double eps) { return q + kTwoPi * std::ceil((lo - eps - q) / kTwoPi); }

}  // namespace

bool ClosedFormIK::joint_inside(int j, double q) const noexcept {
  const double lo = chain_.lower()[j], hi = chain_.upper()[j];
  if (chain_.joint_types()[j] != JointType::Revolute) return q >= lo - 1e-12 * scale_ && q <= hi + 1e-12 * scale_;
  return !(hi - lo < kTwoPi) || first_copy_above(q, lo, 1e-12) <= hi + 1e-12;
}

bool ClosedFormIK::inside_limits(const double* q, std::uint8_t flags) const {
  for (int j = 0; j < 6; ++j)
    if (!((flags & kWristSingular) && (j == 3 || j == 5)) && !joint_inside(j, q[j])) return false;
  if (!(flags & kWristSingular)) return true;
  double piece[2][2];  // θ4 and θ6 move together (see wrist_within_limits): either sign of σ
  for (double sigma : {1.0, -1.0})
    if (intersect_arcs(arc_of(q[3], 1.0, chain_.lower()[3], chain_.upper()[3]),
                       arc_of(q[5], -sigma, chain_.lower()[5], chain_.upper()[5]), piece) > 0)
      return true;
  return false;
}

void ClosedFormIK::position_within_limits(const Mat4& T, int i, const double* q_free, Raw* raw) const {
  // The wrist centre on joint 1's axis: q1 is free (the other joints follow it), and the solver
  // took q_ref's (else 0). The branch is re-solved on a 5° grid of q1 and the feasible arcs' ends
  // bisected; where the row has a joint outside the limits (or, without q_ref, joint 1 is limited)
  // q1 is moved: nearest q_ref's, else to the middle of the widest arc. free1 gets the arc of the
  // row's q1, as offsets from it.
  if (ax_[0].type != JointType::Revolute) return;
  double ref[6] = {0, 0, 0, 0, 0, 0};
  if (q_free) std::copy(q_free, q_free + 6, ref);
  // the branch at another q1: the position-singular row nearest raw[i] in joints 2 and 3 (which
  // place the wrist centre, fixed along the self-motion), then in joint 5 (the wrist flip); the
  // count of rows may differ (at a singular θ5 the two flips are one row)
  auto gap = [&](const Raw& a, int j) {
    const double d = std::abs(a.q[j] - raw[i].q[j]);
    return ax_[j].type == JointType::Revolute ? std::abs(wrap_pi(d)) : d / scale_;
  };
  auto row_at = [&](double q1, Raw* r) {
    ref[0] = q1;
    Raw tmp[2 * kMaxBranches];
    const int k = (class_.family == Family::SphericalWrist) ? solve_spherical(T, ref, tmp) : solve_parallel(T, ref, tmp);
    int pick = -1;
    double best = HUGE_VAL;
    for (int m = 0; m < k; ++m) {
      if (!(tmp[m].flags & kPositionSingular)) continue;
      const double d = 1e3 * (gap(tmp[m], 1) + gap(tmp[m], 2)) + gap(tmp[m], 4);
      if (d < best) best = d, pick = m;
    }
    if (pick < 0) return false;
    *r = tmp[pick];
    return inside_limits(r->q, r->flags);
  };
  Raw r;
  constexpr int N = 72;
  auto at = [&](int k) { return -M_PI + kTwoPi * k / N; };
  bool ok[N];
  int first_bad = -1, feasible = 0;
  for (int k = 0; k < N; ++k) {
    ok[k] = row_at(at(k), &r);
    feasible += ok[k];
    if (!ok[k] && first_bad < 0) first_bad = k;
  }
  const double range1 = chain_.upper()[0] - chain_.lower()[0];
  const bool keep = inside_limits(raw[i].q, raw[i].flags) && (q_free || !std::isfinite(range1) || range1 >= kTwoPi);
  if (first_bad < 0) {  // feasible all round: q1 as chosen
    raw[i].free1[0] = -HUGE_VAL, raw[i].free1[1] = HUGE_VAL;
    return;
  }
  if (feasible == 0) {  // none on the grid: q1 as chosen if inside (limits narrower than 5°), else dropped
    if (keep) raw[i].free1[0] = raw[i].free1[1] = 0.0;
    return;
  }
  auto edge = [&](double good, double bad) {  // bisection on feasibility
    for (int it = 0; it < 14; ++it) {
      const double mid = 0.5 * (good + bad);
      (row_at(mid, &r) ? good : bad) = mid;
    }
    return good;
  };
  const double target = q_free ? q_free[0] : 0.0, q1 = raw[i].q[0];
  double best_q1 = 0.0, best_cost = HUGE_VAL, best_lo = NAN, best_hi = NAN;
  bool found = false;
  for (int k = first_bad + 1; k <= first_bad + N; ++k) {  // the runs of feasible grid points, round the circle
    if (!ok[k % N] || ok[(k - 1) % N]) continue;
    int e = k;
    while (ok[(e + 1) % N] && e + 1 < k + N) ++e;
    const double lo = edge(at(k % N) + kTwoPi * (k / N), at(k % N) + kTwoPi * (k / N) - kTwoPi / N);
    const double hi = edge(at(e % N) + kTwoPi * (e / N), at(e % N) + kTwoPi * (e / N) + kTwoPi / N);
    if (keep) {  // the arc that holds the row's q1 (in some turn)
      const double t = q1 + kTwoPi * std::round((0.5 * (lo + hi) - q1) / kTwoPi);
      if (t >= lo - 1e-9 && t <= hi + 1e-9) raw[i].free1[0] = lo - t, raw[i].free1[1] = hi - t;
      continue;
    }
    double q, cost;
    if (q_free) {
      const double t = target + kTwoPi * std::round((0.5 * (lo + hi) - target) / kTwoPi);
      q = std::clamp(t, lo, hi), cost = std::abs(q - t);
    } else {
      q = 0.5 * (lo + hi), cost = -(hi - lo);
    }
    if (cost < best_cost && row_at(q, &r)) best_cost = cost, best_q1 = q, best_lo = lo, best_hi = hi, found = true;
  }
  if (keep) {
    if (std::isnan(raw[i].free1[0])) raw[i].free1[0] = raw[i].free1[1] = 0.0;  // q1 in a pocket between grid points
    return;
  }
  if (found && row_at(best_q1, &r)) {
    raw[i] = r;
    raw[i].free1[0] = best_lo - r.q[0], raw[i].free1[1] = best_hi - r.q[0];
  }
}

int ClosedFormIK::solve(const Mat4& T, double* out, int capacity, const SolveOptions& opt, std::uint8_t* flags,
                        double* free_interval) const {
  return solve_impl(T, out, capacity, opt, flags, free_interval, nullptr);
}

int ClosedFormIK::solve_impl(const Mat4& T, double* out, int capacity, const SolveOptions& opt, std::uint8_t* flags,
                             double* free_interval, bool* doubt) const {
  if (!T.allFinite()) return 0;
  if (reversed_) {
    double ref[6];
    SolveOptions o = opt;
    if (opt.q_ref) {
      std::reverse_copy(opt.q_ref, opt.q_ref + 6, ref);
      o.q_ref = ref;
    }
    const int k = reversed_->solve_impl(lie::inverse_se3(T), out, capacity, o, flags, free_interval, doubt);
    for (int r = 0; r < std::min(k, capacity); ++r) std::reverse(out + 6 * r, out + 6 * r + 6);
    return k;
  }
  // the three-parallel quartic may add near-duplicates near its singularity, a near family starts (near_family_starts)
  constexpr int kRaw = 8 * kMaxBranches;
  Raw raw[kRaw];
  int nraw = 0, first_near = kRaw;  // raw[first_near …] from the near family's closed form
  int n_family = 0;                  // raw[… n_family) the family's own branches (then starts)
  if (general_ || near_) {  // verified already (Newton-polished on fk to 1e-10)
    // with both, the near family's closed form, and the elimination where that is in doubt (near
    // the family's singularities, where the chain's solutions move far from the family's)
    double qn[6 * kMaxBranches];
    std::uint8_t fn[kMaxBranches];
    bool near_doubt = true;
    int kn = 0;
    if (near_) {
      SolveOptions o;
      o.limits = false, o.q_ref = opt.q_ref;
      near_doubt = false;
      kn = std::min(near_->solve_impl(T, qn, kMaxBranches, o, fn, nullptr, general_ ? &near_doubt : nullptr), kMaxBranches);
      near_doubt = near_doubt || kn == 0;  // (the pose beyond the family's reach, not the chain's?)
    }
    if (general_ && near_doubt) {
      double q[6 * kMaxBranches];
      nraw = std::min(general_->solve(T, q, kMaxBranches), kMaxBranches);
      for (int i = 0; i < nraw; ++i) {
        std::copy(q + 6 * i, q + 6 * i + 6, raw[i].q);
        raw[i].flags = 0, raw[i].residual = 0.0;
      }
    }
    first_near = nraw;
    for (int i = 0; i < kn; ++i, ++nraw) {
      std::copy(qn + 6 * i, qn + 6 * i + 6, raw[nraw].q);
      raw[nraw].flags = fn[i], raw[nraw].residual = 0.0;  // polished already
    }
  } else {
    // free angles (singular poses) start from q_ref's, wrapped: an angle of 1e10 rad keeps no digits
    double ref[6];
    if (opt.q_ref)
      for (int j = 0; j < 6; ++j) ref[j] = ax_[j].type == JointType::Revolute ? wrap_pi(opt.q_ref[j]) : opt.q_ref[j];
    const double* q_free = opt.q_ref ? ref : nullptr;
    nraw = (class_.family == Family::SphericalWrist) ? solve_spherical(T, q_free, raw) : solve_parallel(T, q_free, raw);
    if (opt.limits)
      for (int i = 0; i < nraw; ++i)
        if (raw[i].flags & kPositionSingular) position_within_limits(T, i, q_free, raw);
    // (the starts at singular sets also beside the elimination for a prismatic chain: its single
    // grouping misses poses there too)
    const bool slide = std::any_of(ax_, ax_ + 6, [](const Axis& a) { return a.type == JointType::Prismatic; });
    n_family = nraw;
    if (defect_ > 1e-10 && near_family_starts(T, raw, nraw, kRaw, !doubt || slide) && doubt) *doubt = true;
  }
  const int n = 6;
  int count = 0;
  double kept[kMaxBranches][6];
  bool kept_loose[kMaxBranches];
  int nkept = 0;
  for (int i = 0; i < nraw; ++i) {
    double* q = raw[i].q;
    for (int j = 0; j < n; ++j)  // the solvers' angles are mostly in range already
      if (ax_[j].type == JointType::Revolute && !(q[j] > -M_PI && q[j] <= M_PI)) q[j] = wrap_pi(q[j]);
    constexpr std::uint8_t kSingular = kWristSingular | kPositionSingular;
    // refined on the full forward kinematics, or dropped (singular representatives are checked always)
    if (raw[i].residual + defect_ > 1e-13 || (raw[i].flags & kSingular)) {
      // a wrist-singular branch keeps θ4; if no solution has that θ4 (the pose is only nearly
      // singular), all joints move
      double q0[6];
      std::copy(q, q + n, q0);
      const bool held = (raw[i].flags & kWristSingular) && verify_and_refine(T, q, 3);
      if (!held) {
        std::copy(q0, q0 + n, q);
        if (!verify_and_refine(T, q, -1)) {
          if (doubt && defect_ > 1e-10) *doubt = true;  // a near family's branch lost on the chain
          continue;
        }
      }
      for (int j = 0; j < n; ++j)
        if (ax_[j].type == JointType::Revolute) q[j] = wrap_pi(q[j]);
    }
    // Closer solutions are one. A branch from a double (or clustered) root converges only linearly
    // under Newton (the Jacobian is singular there), so its copies are merged within 1e-5.
    // (and the near family's closed-form branches: copies within 1e-5, as at a nearly singular wrist)
    const bool loose = raw[i].residual >= 1.0 || i >= first_near;
    bool dup = false;
    for (int k = 0; k < nkept && !dup; ++k) {
      const double tol = (loose || kept_loose[k]) ? 1e-5 : 1e-7;
      dup = true;
      for (int j = 0; j < n && dup; ++j) {
        double dj = std::abs(q[j] - kept[k][j]);  // both in (−π, π] for revolute joints
        if (ax_[j].type == JointType::Revolute) dj = std::min(dj, kTwoPi - dj);
        else dj /= scale_;
        dup = dj <= tol;
      }
    }
    // two of a near family's own branches on one solution of the chain: one may be lost
    if (dup && doubt && defect_ > 1e-10 && i < n_family) *doubt = true;
    if (dup || nkept == max_branches_) continue;
    if (!std::all_of(q, q + n, [](double v) { return std::isfinite(v); })) continue;  // (a pose beyond overflow)
    kept_loose[nkept] = loose;
    std::copy(q, q + n, kept[nkept++]);
    // the free angle's interval (−∞, ∞ without limits); at a singular wrist inside the limits
    double sigma = 0.0;  // S4 = σ S6 at a singular wrist (0: only nearly singular, θ4 not free)
    if (opt.limits && (raw[i].flags & kWristSingular) && !wrist_within_limits(T, q, opt.q_ref != nullptr, &sigma))
      continue;  // no representative of the branch has every joint inside its limits
    // θ4's range along the self-motion (θ4 + δ, θ6 − σδ) of the row as written: inside joint 4's
    // limits with θ6 inside joint 6's (the whole line without limits)
    auto put_free = [&](int row, double q1, double q4, double q6) {
      if (!free_interval) return;
      double* f = free_interval + kFreePerRow * row;
      f[2] = f[3] = NAN;  // q1's range: offsets from the row's q1 (moved with the copy), inside joint 1's limits
      if (raw[i].flags & kPositionSingular) {
        if (!opt.limits) {
          f[2] = -HUGE_VAL, f[3] = HUGE_VAL;
        } else if (!std::isnan(raw[i].free1[0])) {
          f[2] = std::max(q1 + raw[i].free1[0], chain_.lower()[0]), f[3] = std::min(q1 + raw[i].free1[1], chain_.upper()[0]);
        }
      }
      double lo = NAN, hi = NAN;
      if (raw[i].flags & kWristSingular) {
        lo = hi = q4;
        if (!opt.limits) {
          lo = -HUGE_VAL, hi = HUGE_VAL;
        } else if (sigma != 0.0) {
          const double l4 = chain_.lower()[3], h4 = chain_.upper()[3], l6 = chain_.lower()[5], h6 = chain_.upper()[5];
          lo = std::max(l4, sigma > 0.0 ? q4 + q6 - h6 : q4 + l6 - q6);
          hi = std::min(h4, sigma > 0.0 ? q4 + q6 - l6 : q4 + h6 - q6);
        }
      }
      f[0] = lo, f[1] = hi;
    };
    if (!opt.limits) {
      if (count < capacity) {
        std::copy(q, q + n, out + count * n);
        if (flags) flags[count] = raw[i].flags;
        put_free(count, q[0], q[3], q[5]);
      }
      ++count;
      continue;
    }
    // joint limits: every 2π copy of each revolute angle inside [lower, upper]
    double cand[6][kMaxCopies];
    int ncand[6];
    bool ok = true;
    for (int j = 0; j < n && ok; ++j) {
      const double lo = chain_.lower()[j], hi = chain_.upper()[j], eps = 1e-12;
      ncand[j] = 0;
      if (ax_[j].type == JointType::Revolute) {
        // every 2π copy inside [lo, hi]; with one bound (or a range of kMaxCopies turns or more),
        // the copy in the turn next to the finite bound, with none the angle in (−π, π]
        const int k = copies(j);
        if (k > 1 || (std::isfinite(lo) && std::isfinite(hi))) {
          double v = first_copy_above(q[j], lo, eps);
          for (; v <= hi + eps && ncand[j] < k; v += kTwoPi) cand[j][ncand[j]++] = std::clamp(v, lo, hi);
        } else if (std::isfinite(lo)) {
          cand[j][ncand[j]++] = first_copy_above(q[j], lo, eps);
        } else if (std::isfinite(hi)) {
          cand[j][ncand[j]++] = -first_copy_above(-q[j], -hi, eps);  // the highest copy at or below hi
        } else {
          cand[j][ncand[j]++] = q[j];
        }
      } else if (q[j] >= lo - 1e-12 * scale_ && q[j] <= hi + 1e-12 * scale_) {
        cand[j][ncand[j]++] = std::clamp(q[j], lo, hi);
      }
      ok = ncand[j] > 0;
      if (ok && !opt.all_copies && ncand[j] > 1) {  // the copy nearest q_ref, else the middle of the limits
        const double target = opt.q_ref ? opt.q_ref[j] : 0.5 * (lo + hi);
        int best = 0;
        for (int c = 1; c < ncand[j]; ++c)
          if (std::abs(cand[j][c] - target) < std::abs(cand[j][best] - target)) best = c;
        cand[j][0] = cand[j][best], ncand[j] = 1;
      }
    }
    if (!ok) continue;
    int idx[6] = {0, 0, 0, 0, 0, 0};
    while (true) {
      if (count < capacity) {
        for (int j = 0; j < n; ++j) out[count * n + j] = cand[j][idx[j]];
        if (flags) flags[count] = raw[i].flags;
        put_free(count, cand[0][idx[0]], cand[3][idx[3]], cand[5][idx[5]]);
      }
      ++count;
      int j = n - 1;
      while (j >= 0 && ++idx[j] == ncand[j]) idx[j--] = 0;
      if (j < 0) break;
    }
  }
  const int written = std::min(count, capacity);
  if (opt.q_ref && written > 1) sort_rows(out, flags, free_interval, written, opt.q_ref);
  // the cap: without q_ref the first rows found; with it the nearest, once every row fits (else the
  // total tells the caller the room the sorted rows need)
  if (opt.max_solutions > 0 && (count <= capacity || !opt.q_ref)) count = std::min(count, opt.max_solutions);
  return count;
}

}  // namespace screwkit::ik
