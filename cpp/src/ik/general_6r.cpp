#include "screwkit/ik/general_6r.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <array>
#include <complex>
#include <cmath>
#include <stdexcept>
#include <tuple>

#include "../lie/atan2.hpp"
#include "newton.hpp"
#include "screwkit/ik/closed_form.hpp"
#include "screwkit/lie/se3.hpp"
#include "screwkit/lie/so3.hpp"
#include "screwkit/poly/elimination.hpp"
#include "screwkit/poly/roots.hpp"

namespace screwkit::ik {

namespace {

using Vec14 = Eigen::Matrix<double, 14, 1>;
using Vec9 = Eigen::Matrix<double, 9, 1>;
constexpr double kTwoPi = 2.0 * M_PI;
// the sampling grid: angles k π/2 with exact cosines and sines
constexpr double kGridC[4] = {1.0, 0.0, -1.0, 0.0}, kGridS[4] = {0.0, 1.0, 0.0, -1.0};

Mat4 rz(double c, double s) {
  Mat4 R = Mat4::Identity();
  R(0, 0) = c, R(0, 1) = -s, R(1, 0) = s, R(1, 1) = c;
  return R;
}

using Cols34 = Eigen::Matrix<double, 4, 2>;  // the third and fourth columns of a pose: (l, 0), (p, 1)

/// l, p, p·p, p·l, p × l, (p·p) l − 2 (p·l) p.
Vec14 quantities(const Cols34& M) {
  const Vec3 l = M.block<3, 1>(0, 0), p = M.block<3, 1>(0, 1);
  const double pp = p.dot(p), pl = p.dot(l);
  Vec14 q;
  q << l, p, pp, pl, p.cross(l), pp * l - 2.0 * pl * p;
  return q;
}

/// Rz(θ) X: rows 1 and 2 rotated.
Cols34 rz_times(double c, double s, const Cols34& X) {
  Cols34 Y = X;
  Y.row(0) = c * X.row(0) - s * X.row(1), Y.row(1) = s * X.row(0) + c * X.row(1);
  return Y;
}

/// (sa sb, sa cb, ca sb, ca cb, sa, ca, sb, cb, 1).
Vec9 products(double ca, double sa, double cb, double sb) {
  Vec9 x;
  x << sa * sb, sa * cb, ca * sb, ca * cb, sa, ca, sb, cb, 1.0;
  return x;
}

/// K with X45 (1 + x4²)(1 + x5²) = K m, m_{3i+j} = x4^i x5^j (s = 2x/(1 + x²), c = (1 − x²)/(1 + x²)).
Eigen::Matrix<double, 9, 9> half_angle_map() {
  const double s[3] = {0, 2, 0}, c[3] = {1, 0, -1}, one[3] = {1, 0, 1};
  const double* rows[9][2] = {{s, s}, {s, c}, {c, s}, {c, c}, {s, one}, {c, one}, {one, s}, {one, c}, {one, one}};
  Eigen::Matrix<double, 9, 9> K = Eigen::Matrix<double, 9, 9>::Zero();
  for (int r = 0; r < 9; ++r)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) K(r, 3 * i + j) += rows[r][0][i] * rows[r][1][j];
  return K;
}

/// Least-squares fit operator of a design matrix with orthogonal columns on the grid: (BᵀB)⁻¹Bᵀ.
template <int Rows, int Cols>
Eigen::Matrix<double, Cols, Rows> fit_operator(const Eigen::Matrix<double, Rows, Cols>& B) {
  return (B.transpose() * B).ldlt().solve(B.transpose());
}

/// The 16-sample (θ1, θ2) design of the right side.
const Eigen::Matrix<double, 9, 16>& right_fit() {
  static const Eigen::Matrix<double, 9, 16> F = [] {
    Eigen::Matrix<double, 16, 9> B;
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) B.row(4 * a + b) = products(kGridC[a], kGridS[a], kGridC[b], kGridS[b]).transpose();
    return fit_operator(B);
  }();
  return F;
}

}  // namespace

namespace {

/// The chain's prismatic joint (−1: none); throws unless it has 6 joints, at most one prismatic.
int require_6r(const Chain& chain) {
  if (chain.dof() != 6) throw std::invalid_argument("General6R: the chain must have 6 joints");
  int prismatic = -1;
  for (int i = 0; i < 6; ++i)
    if (chain.joint_types()[i] != JointType::Revolute) {
      if (prismatic >= 0)
        throw std::invalid_argument("General6R: every joint but one must be revolute (6R, or 5R and 1P); this "
                                    "chain has two or more prismatic joints");
      prismatic = i;
    }
  return prismatic;
}

/// The k-th point of a Weyl sequence on the 6-torus, coordinate j in [0, 1): frac(k √p_j), p_j the
/// j-th prime (equidistributed, deterministic).
double weyl(int k, int j) {
  static const double alpha[6] = {std::sqrt(2.0), std::sqrt(3.0), std::sqrt(5.0), std::sqrt(7.0), std::sqrt(11.0), std::sqrt(13.0)};
  const double x = k * alpha[j];
  return x - std::floor(x);
}

/// Joint frames at home: z along the axis, origin on it; e^{θ S_i} = F_i Rz(θ) F_i⁻¹ (a prismatic
/// joint: e^{d S_i} = F_i Tz(d) F_i⁻¹, z along its direction, the origin where the previous joint's
/// is, or the next's: any point would do).
void joint_frames(const Chain& chain, Mat4* F) {
  for (int i = 0; i < 6; ++i) {
    const bool slide = chain.joint_types()[i] != JointType::Revolute;
    const Vec3 w = slide ? Vec3(chain.screws_home()[i].tail<3>()) : Vec3(chain.screws_home()[i].head<3>());
    const Vec3 v = chain.screws_home()[i].tail<3>();
    const int near = i > 0 ? i - 1 : 1;  // (never both prismatic: require_6r)
    const Vec3 r = slide ? Vec3(chain.screws_home()[near].head<3>().cross(chain.screws_home()[near].tail<3>()))
                         : Vec3(w.cross(v));  // the point of the axis nearest the origin (|w| = 1)
    Vec3 x = (std::abs(w.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(w).normalized();
    F[i] = Mat4::Identity();
    F[i].block<3, 1>(0, 0) = x, F[i].block<3, 1>(0, 1) = w.cross(x), F[i].block<3, 1>(0, 2) = w;
    F[i].block<3, 1>(0, 3) = r;
  }
}

}  // namespace

General6R::General6R(const Chain& chain, General6RMethod method)
    : chain_(chain), prismatic_(require_6r(chain)), method_(method) {
  eigenvalues_for_a_prismatic_root();
  // (1) the self-check on every grouping (with a prismatic joint: those that make it θ3, the root);
  // the candidates are the regular ones, of those without a shared θ3 if any, and of those the
  // accurate ones if any
  Probe quality[kVariants];
  for (int i = 0; i < kVariants; ++i) {
    int roles[6];
    variant_at(i).roles(roles);
    if (prismatic_ < 0 || roles[2] == prismatic_) quality[i] = setup(variant_at(i));
    else quality[i].regular = false;
  }
  auto rank = [](const Probe& p) { return p.regular ? (p.shared && !p.square ? 2 : 0) + (p.accurate() ? 0 : 1) : 4; };
  int top = 4;
  for (const Probe& p : quality) top = std::min(top, rank(p));
  if (top == 4)
    throw std::invalid_argument(
        prismatic_ < 0 ? "General6R: the elimination is degenerate for every grouping of the joints (it failed its "
                         "self-check with each joint eliminated in turn): the chain is not a regular 6R (e.g. coaxial "
                         "or degenerate axes)"
                       : "General6R: the grouping of the joints that has the prismatic joint as its root θ3 fails "
                         "its self-check");
  // (2) the candidates on a survey of kSurvey poses (q of a Weyl sequence, spread over the torus):
  // the one that misses the fewest generating q, then the one whose determinant resolves the most
  // poses (a pose redone by the eigenvalues costs ~3 solves; clusters of close roots, as near
  // symmetric geometries, make the share vary from 0 to 100% between groupings), then the most
  // accurate. A candidate is dropped as soon as it does worse than the best so far.
  constexpr int kSurvey = 16;
  int best = -1;
  for (int i = 0; i < kVariants; ++i) {
    if (rank(quality[i]) != top) continue;
    fit(variant_at(i), quality[i].square);
    Probe& p = quality[i];
    for (int k = 0; k < kSurvey; ++k) {
      double q[6];
      for (int j = 0; j < 6; ++j) q[j] = M_PI * (2.0 * weyl(k + 1, j) - 1.0);
      probe(q, p);
      if (best >= 0 && (p.missed > quality[best].missed ||
                        (p.missed == quality[best].missed && p.redone > quality[best].redone)))
        break;
    }
    const auto key = [](const Probe& x) { return std::make_tuple(x.missed, x.redone, x.raw_error); };
    if (p.poses == 3 + kSurvey && (best < 0 || key(p) < key(quality[best]))) best = i;
  }
  // with a prismatic joint only one grouping can serve (it is the root); one that misses more than
  // 2 of its survey's poses is nearly degenerate (a few misses alone may be poses at a fold)
  if (prismatic_ >= 0 && quality[best].missed > 2)
    throw std::invalid_argument("General6R: the grouping with the prismatic joint as its root misses poses of its "
                                "survey (nearly degenerate, as near a closed-form family)");
  fit(variant_at(best), quality[best].square);
  // (3) the determinant, unless it could not resolve three in four of the poses (then trying it first
  // costs more than it saves: measured 86 against 58 µs per pose on a PUMA 560 calibrated by 1e-6)
  if (method_ == General6RMethod::Auto)
    method_ = 4 * quality[best].redone > 3 * quality[best].poses ? General6RMethod::Eigenvalues
                                                                 : General6RMethod::Determinant;
}

General6R::General6R(const Chain& chain, const General6RVariant& variant, General6RMethod method)
    : chain_(chain), prismatic_(require_6r(chain)), method_(method) {
  if (!(variant.first == 0 || variant.first == 4 || variant.first == 5))
    throw std::invalid_argument("General6R: the variant's first joint must be 0, 4 or 5");
  if (prismatic_ >= 0) {
    int roles[6];
    variant.roles(roles);
    if (roles[2] != prismatic_)
      throw std::invalid_argument("General6R: the prismatic joint must be the grouping's root θ3");
  }
  eigenvalues_for_a_prismatic_root();
  if (!setup(variant).regular)
    throw std::invalid_argument("General6R: the elimination is degenerate for this grouping of the joints (it "
                                "failed its self-check)");
  if (method_ == General6RMethod::Auto) method_ = General6RMethod::Determinant;
}

void General6R::eigenvalues_for_a_prismatic_root() {
  if (prismatic_ < 0) return;
  if (method_ == General6RMethod::Determinant)
    throw std::invalid_argument("General6R: with a prismatic joint the method is the eigenvalues (det M(d) is "
                                "a polynomial in the joint's displacement, not a trigonometric one)");
  method_ = General6RMethod::Eigenvalues;
}

bool General6R::Probe::accurate() const noexcept {
  // near a grouping that is degenerate on a nearby arm (a calibrated arm near a closed-form family)
  // the candidates drift, by 1e-8 … 1e-3 as measured, and near-singular poses lose solutions
  return raw_error <= 1e-9;
}

void General6R::fit(const General6RVariant& variant, bool square) {
  variant_ = variant, square_ = square;
  variant.roles(role_);
  Mat4 F[6];
  joint_frames(chain_, F);
  double reach = 0.0;  // of the chain itself, for every grouping
  for (int i = 1; i < 6; ++i) reach += (F[i].topRightCorner<3, 1>() - F[i - 1].topRightCorner<3, 1>()).norm();
  reach += (chain_.home().topRightCorner<3, 1>() - F[5].topRightCorner<3, 1>()).norm();
  scale_ = std::max(reach, 1e-9);
  const Chain loop = variant.reversed ? reversed_chain(chain_) : chain_;
  if (variant.reversed) joint_frames(loop, F);
  // the loop's links K_j = F_j⁻¹ F_{j+1} (j < 5) and K_5 = G7 T⁻¹ G1 (G1 = F_0, G7 = F_5⁻¹ M),
  // translations in units of the reach (the elimination's 14 quantities mix lengths to the first,
  // second and third powers: in other units M would be nearly singular at every θ)
  Mat4 K[5];
  for (int j = 0; j < 5; ++j) K[j] = lie::inverse_se3(F[j]) * F[j + 1];
  Mat4 G0 = F[0], G6 = lie::inverse_se3(F[5]) * loop.home();
  for (Mat4* G : {&K[0], &K[1], &K[2], &K[3], &K[4], &G0, &G6}) G->topRightCorner<3, 1>() /= scale_;
  for (int j = 0; j < 5; ++j) Kinv_[j] = lie::inverse_se3(K[j]);
  G0inv_ = lie::inverse_se3(G0), G6inv_ = lie::inverse_se3(G6);
  const int a = variant.first;
  slot_[0] = (a + 1) % 6, slot_[1] = a, slot_[2] = (a + 5) % 6;
  const Mat4 &L0 = K[(a + 2) % 6], &L1 = K[(a + 3) % 6], &L2 = K[(a + 4) % 6];
  // fixed offsets (irrational multiples of π): solutions at θ' = π, where a half-angle tangent is
  // infinite, are then unlikely (a prismatic root: none)
  offset_[0] = prismatic_ >= 0 ? 0.0 : 0.5 * (std::sqrt(5.0) - 1.0), offset_[1] = std::sqrt(2.0) - 1.0,
  offset_[2] = 0.5 * std::sqrt(3.0) - 0.2;
  for (int i = 0; i < 3; ++i) offset_cos_[i] = std::cos(offset_[i]), offset_sin_[i] = std::sin(offset_[i]);
  // left side: Rz(θ3) L0 Rz(θ4) L1 Rz(θ5) L2 on the 64-point grid of (θ3', θ4', θ5'), fitted in the
  // basis (1, c3', s3') ⊗ X45(θ4', θ5'); a prismatic root: Tz(d3) L0 …, in (1, d3, d3²) ⊗ X45 (d3
  // in units of the reach; the 14 quantities are at most quadratic in it), d3 = ±1, ±1/3
  Eigen::Matrix<double, 64, 27> B;
  Eigen::Matrix<double, 64, 14> Y;
  auto shifted = [](double c, double s, double off, double& co, double& so) {
    co = c * std::cos(off) - s * std::sin(off), so = s * std::cos(off) + c * std::sin(off);
  };
  for (int ia = 0; ia < 4; ++ia)
    for (int b = 0; b < 4; ++b)
      for (int e = 0; e < 4; ++e) {
        const int row = 16 * ia + 4 * b + e;
        const Vec9 x = products(kGridC[b], kGridS[b], kGridC[e], kGridS[e]);
        double c3, s3, c4, s4, c5, s5;
        shifted(kGridC[b], kGridS[b], offset_[1], c4, s4);
        shifted(kGridC[e], kGridS[e], offset_[2], c5, s5);
        Mat4 R3;
        if (prismatic_ >= 0) {
          const double d = -1.0 + 2.0 * ia / 3.0;
          B.row(row) << x.transpose(), d * x.transpose(), d * d * x.transpose();
          R3 = Mat4::Identity(), R3(2, 3) = d;
        } else {
          B.row(row) << x.transpose(), kGridC[ia] * x.transpose(), kGridS[ia] * x.transpose();
          shifted(kGridC[ia], kGridS[ia], offset_[0], c3, s3);
          R3 = rz(c3, s3);
        }
        const Cols34 X = (R3 * L0 * rz(c4, s4) * L1 * rz(c5, s5) * L2).rightCols<2>();
        Y.row(row) = quantities(X).transpose();
      }
  left_ = (fit_operator(B) * Y).transpose();
  const Eigen::Matrix<double, 9, 9> Kh = half_angle_map();
  for (int k = 0; k < 3; ++k) leftK_.middleCols<9>(9 * k) = left_.middleCols<9>(9 * k) * Kh;
  // Self-check: for special geometry (intersecting or parallel axes, as in Pieper and UR arms) B
  // may lose rank or the pencil be singular, and the elimination then finds nothing; three fixed
  // test poses must give back the angles that made them.
}

General6R::Probe General6R::setup(const General6RVariant& variant) {
  fit(variant);
  Probe quality = self_check();
  if (quality.regular && quality.shared) {  // (the pass above may have lost a partner)
    square_ = true;
    Probe as_square = self_check();
    if (as_square.regular && !as_square.unpaired) quality = as_square, quality.square = true;
    square_ = quality.square;
  }
  return quality;
}

General6R::Probe General6R::self_check() {
  const double probes[3][6] = {{0.3, -0.7, 1.1, 0.4, -1.3, 0.9}, {-2.1, 0.5, -0.4, 2.6, 0.8, -1.7}, {1.4, 2.2, -2.8, -0.9, 2.0, 0.2}};
  Probe quality;
  for (const auto& q : probes)
    if (!probe(q, quality)) {
      quality.regular = false;
      return quality;
    }
  return quality;
}

double General6R::gap(int j, double a, double b) const noexcept {
  if (j == prismatic_) return std::abs(a - b) / scale_;
  double d = std::abs(a - b);  // (angles in [−π, π] mostly: no remainder then)
  if (d > kTwoPi) d = std::abs(std::remainder(d, kTwoPi));
  return std::min(d, kTwoPi - d);
}

bool General6R::probe(const double* q_in, Probe& quality) const {
  // angles in (−π, π]; a prismatic joint's displacement: that times a third of the reach
  double q[6];
  for (int j = 0; j < 6; ++j) q[j] = j == prismatic_ ? q_in[j] * scale_ / 3.0 : q_in[j];
  const Eigen::Map<const Eigen::Matrix<double, 6, 1>> qv(q);
  double sols[16 * 6];
  int k = 0;
  try {
    k = std::min(solve_impl(chain_.fk(qv), sols, 16, &quality), 16);
  } catch (const std::runtime_error&) {
    k = 0;
  }
  ++quality.poses;
  bool found = false;
  for (int s = 0; s < k && !found; ++s) {
    double d = 0.0;
    for (int j = 0; j < 6; ++j) d = std::max(d, gap(j, sols[6 * s + j], q[j]));
    found = d <= 1e-6;
  }
  if (!found) ++quality.missed;
  // solutions sharing the determinant's angle θ3 (a symmetry of the geometry, e.g. wrist flips
  // that keep joint 5): double roots, where the null vectors are the least reliable, unless every
  // solution shares it (then det M is a square: square_)
  for (int s = 0; s < k; ++s) {
    bool paired = false;
    for (int t = 0; t < k; ++t)
      if (t != s && gap(role_[2], sols[6 * s + role_[2]], sols[6 * t + role_[2]]) <= 1e-8) paired = true;
    quality.shared = quality.shared || paired, quality.unpaired = quality.unpaired || !paired;
  }
  return found;
}

namespace {

using Mat12 = Eigen::Matrix<double, 12, 12>;
using Vec12 = Eigen::Matrix<double, 12, 1>;
using Coeffs = Eigen::Matrix<double, 6, 9, Eigen::RowMajor>;

/// The 12 × 12 matrix of the 6 equations C m9 = 0 and the same times x4, in m_{3i+j} = x4^i x5^j.
Mat12 lift(const Coeffs& C) {
  Mat12 M = Mat12::Zero();
  M.block<6, 9>(0, 0) = C;
  M.block<6, 9>(6, 3) = C;
  return M;
}

/// The row orders of a Reduced (rows are never moved) and their permutations' sign.
struct PivotOrder {
  int r0[6] = {0, 1, 2, 3, 4, 5}, r3[6] = {0, 1, 2, 3, 4, 5}, rS[6] = {0, 1, 2, 3, 4, 5};
  double sign = 1.0;
};

/// M(θ) = lift(C) reduced: with m = (u0, w, u3) (u0 = m0…2, w = m3…8, u3 = m9…11), the first six
/// equations Ca u0 + [Cb Cc] w = 0 and the second six [Ca Cb] w + Cc u3 = 0 (C = [Ca Cb Cc], 6 × 3
/// blocks). Elimination of u0 from the first and of u3 from the second (the LU of M with columns
/// ordered u0, u3, w, skipping its zero blocks) leaves 3 + 3 equations S w = 0, and det M = ±
/// det U0 · det U3 · det S with one sign for all θ. Threshold pivoting (as in sparse LU codes): the
/// row in turn in a given order (the previous factorisation's, at a nearby θ) is the pivot unless
/// another is more than 10 times as large. Multipliers stay ≤ 10 (partial pivoting: ≤ 1); the
/// determinants differ from partial pivoting's by ≤ 7e-14 of the largest (measured on 768
/// poses of 3 arms), and the pivot choices, mostly kept, become predictable: 40% faster.
/// Row-major arrays, full-width row operations right of the pivot column (the eliminated columns
/// are never read again).
struct Reduced {
  double g0[6][9], g3[6][9];  // [Ca | Cb Cc] and [Cc | Ca Cb]: pivot rows become [U | T]
  double S[6][6];             // the reduced equations: U above the diagonal, L's multipliers below
  double inv0[3], inv3[3], invS[6];  // the pivots' reciprocals (a zero pivot taken as 1e-30)
  PivotOrder order;
  double det;

  /// Threshold pivoting at step k (see above): else the largest; the order's sign flips with a swap.
  template <int W>
  static void pivot(const double (*m)[W], int* r, int k, double& sign) {
    double big = 0.0;
    for (int i = k + 1; i < 6; ++i) big = std::max(big, std::abs(m[r[i]][k]));
    if (std::abs(m[r[k]][k]) >= 0.1 * big) return;
    int piv = k + 1;
    for (int i = k + 2; i < 6; ++i)
      if (std::abs(m[r[i]][k]) > std::abs(m[r[piv]][k])) piv = i;
    std::swap(r[k], r[piv]), sign = -sign;
  }

  /// Eliminates the first three columns; returns the pivots' product.
  static double eliminate3(double (&g)[6][9], int (&r)[6], double& sign, double (&inv_pivot)[3]) {
    double d = 1.0;
#pragma GCC unroll 3
    for (int k = 0; k < 3; ++k) {
      pivot(g, r, k, sign);
      double pk[9];  // a copy: the compiler then knows that the row updates leave it alone
      for (int j = 0; j < 9; ++j) pk[j] = g[r[k]][j];
      d *= pk[k];
      inv_pivot[k] = 1e30;
      if (pk[k] == 0.0) continue;
      const double inv = inv_pivot[k] = 1.0 / pk[k];
      for (int i = k + 1; i < 6; ++i) {
        double* gi = g[r[i]];
        const double f = gi[k] * inv;
        for (int j = k + 1; j < 9; ++j) gi[j] -= f * pk[j];
      }
    }
    return d;
  }

  /// C = C0 + c C1 + s C2 (row-major 6 × 9 coefficient blocks), rows tried in the order `hint`.
  Reduced(const Coeffs* C, double c, double s, const PivotOrder& hint = PivotOrder()) : order(hint) {
    const double *c0 = C[0].data(), *c1 = C[1].data(), *c2 = C[2].data();
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 9; ++j) {
        g0[i][j] = c0[9 * i + j] + c * c1[9 * i + j] + s * c2[9 * i + j];
        const int jj = j < 3 ? j + 6 : j - 3;
        g3[i][j] = c0[9 * i + jj] + c * c1[9 * i + jj] + s * c2[9 * i + jj];
      }
    const int *r0 = order.r0, *r3 = order.r3, *rS = order.rS;
    double d = eliminate3(g0, order.r0, order.sign, inv0) * eliminate3(g3, order.r3, order.sign, inv3);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 6; ++j) S[i][j] = g0[r0[i + 3]][j + 3], S[i + 3][j] = g3[r3[i + 3]][j + 3];
#pragma GCC unroll 6
    for (int k = 0; k < 6; ++k) {
      pivot(S, order.rS, k, order.sign);
      double pk[6];
      for (int j = 0; j < 6; ++j) pk[j] = S[rS[k]][j];
      d *= pk[k];
      const double inv = pk[k] != 0.0 ? 1.0 / pk[k] : 0.0;
      invS[k] = pk[k] != 0.0 ? inv : 1e30;
      for (int i = k + 1; i < 6; ++i) {
        double* si = S[rS[i]];
        const double f = si[k] * inv;
        for (int j = k + 1; j < 6; ++j) si[j] -= f * pk[j];
        si[k] = f;
      }
    }
    det = order.sign * d;
  }

  /// m from S⁻¹ b (inverse iteration: the null vector when M is singular), then u0 = −U0⁻¹ T0 w
  /// and u3 likewise.
  Vec12 null_vector(const double* b) const {
    double w[6];
    for (int k = 0; k < 6; ++k) {  // L y = P b
      double t = b[order.rS[k]];
      for (int j = 0; j < k; ++j) t -= S[order.rS[k]][j] * w[j];
      w[k] = t;
    }
    for (int k = 5; k >= 0; --k) {
      const double* sk = S[order.rS[k]];
      for (int j = k + 1; j < 6; ++j) w[k] -= sk[j] * w[j];
      w[k] *= invS[k];
    }
    return completed(w);
  }

  /// Where M's null space is two-dimensional (two solutions sharing θ3): two orthonormal vectors
  /// spanning it, completed as in null_vector from the complement of S's row space (the LU above
  /// does not reveal a rank deficiency of two: one direction swamps the other). The row space: 4
  /// rows orthonormalised by Gram–Schmidt, each step taking the largest remainder (as a
  /// column-pivoted QR of Sᵀ); its complement: the two largest remainders of the unit vectors.
  void null_space2(Vec12& z0, Vec12& z1) const {
    using Vec6 = Eigen::Matrix<double, 6, 1>;
    Vec6 rows[6], basis[6];  // S's rows (the pivot rows' right parts, which S's LU leaves alone)
    for (int i = 0; i < 3; ++i)
      rows[i] = Eigen::Map<const Vec6>(g0[order.r0[i + 3]] + 3), rows[i + 3] = Eigen::Map<const Vec6>(g3[order.r3[i + 3]] + 3);
    auto extend = [&](Vec6* pool, int n, int& nb) {  // the largest remainder of the pool, into the basis
      int best = 0;
      for (int i = 1; i < n; ++i)
        if (pool[i].squaredNorm() > pool[best].squaredNorm()) best = i;
      const Vec6 b = pool[best].normalized();
      basis[nb++] = b;
      for (int i = 0; i < n; ++i) pool[i] -= pool[i].dot(b) * b;
    };
    int nb = 0;
    for (int k = 0; k < 4; ++k) extend(rows, 6, nb);
    Vec6 units[6];
    for (int i = 0; i < 6; ++i) {
      units[i] = Vec6::Unit(i);
      for (int k = 0; k < 4; ++k) units[i] -= units[i].dot(basis[k]) * basis[k];
    }
    extend(units, 6, nb), extend(units, 6, nb);
    z0 = completed(basis[4].data()).normalized();
    z1 = completed(basis[5].data());
    z1 = (z1 - z1.dot(z0) * z0).normalized();
  }

  /// m = (u0, w, u3) from w: u0 = −U0⁻¹ T0 w and u3 likewise.
  Vec12 completed(const double* w) const {
    Vec12 m;
    for (int j = 0; j < 6; ++j) m[3 + j] = w[j];
    for (int side = 0; side < 2; ++side) {
      const double(&g)[6][9] = side == 0 ? g0 : g3;
      const int* r = side == 0 ? order.r0 : order.r3;
      const double* inv = side == 0 ? inv0 : inv3;
      double u[3];
      for (int k = 2; k >= 0; --k) {
        const double* gk = g[r[k]];
        double t = 0.0;
        for (int j = 0; j < 6; ++j) t -= gk[3 + j] * w[j];
        for (int j = k + 1; j < 3; ++j) t -= gk[j] * u[j];
        u[k] = t * inv[k];
      }
      for (int k = 0; k < 3; ++k) m[side == 0 ? k : 9 + k] = u[k];
    }
    return m;
  }
};

/// max over the six relations m_{3i+j} m_{3(i+1)+j+1} = m_{3i+j+1} m_{3(i+1)+j} of a monomial
/// vector, relative to |z|²: zero for a null vector of M of the form x4^i x5^j.
double structure_residual(const Vec12& z) {
  double r = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 2; ++j) {
      const int a = 3 * i + j, b = 3 * (i + 1) + j + 1, c = 3 * i + j + 1, e = 3 * (i + 1) + j;
      r = std::max(r, std::abs(z[a] * z[b] - z[c] * z[e]));
    }
  return r / z.squaredNorm();
}

/// The half-angle tangents of a monomial vector m_{3i+j} ∝ x4^i x5^j as ratios x4 = n4 / e4 (m_{3(i+1)+j}
/// / m_{3i+j}) and x5 = n5 / e5 (m_{3i+j+1} / m_{3i+j}), each from the pair of largest norm: x = ∞
/// (θ' = π) is then no special case.
void half_angle_ratios(const Vec12& m, double& n4, double& e4, double& n5, double& e5) {
  auto norm2 = [&](int a) { return m[a] * m[a]; };
  int d4 = 0, d5 = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (norm2(3 * i + j + 3) + norm2(3 * i + j) > norm2(d4 + 3) + norm2(d4)) d4 = 3 * i + j;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 2; ++j)
      if (norm2(3 * i + j + 1) + norm2(3 * i + j) > norm2(d5 + 1) + norm2(d5)) d5 = 3 * i + j;
  n4 = m[d4 + 3], e4 = m[d4], n5 = m[d5 + 1], e5 = m[d5];
}

/// |z − m̂| for unit z and the unit monomial vector m̂ ∝ (e4^{3−i} n4^i e5^{2−j} n5^j) of z's own
/// ratios (sign matched): zero for a monomial vector, whatever the sizes of its entries (the
/// relations of structure_residual are relative to |z|², blind to entries far below the largest).
double monomial_distance(const Vec12& z) {
  double n4, e4, n5, e5;
  half_angle_ratios(z, n4, e4, n5, e5);
  const double h4 = std::sqrt(n4 * n4 + e4 * e4), h5 = std::sqrt(n5 * n5 + e5 * e5);  // (z is a unit vector)
  if (!(h4 > 0.0) || !(h5 > 0.0)) return 2.0;
  n4 /= h4, e4 /= h4, n5 /= h5, e5 /= h5;
  const double u[4] = {e4 * e4 * e4, e4 * e4 * n4, e4 * n4 * n4, n4 * n4 * n4}, v[3] = {e5 * e5, e5 * n5, n5 * n5};
  Vec12 m;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) m[3 * i + j] = u[i] * v[j];
  m.normalize();
  return std::min((z - m).norm(), (z + m).norm());
}

/// a + 2πk in [−π, π].
double wrap_angle(double a) {
  if (std::abs(a) > M_PI) a -= kTwoPi * std::round(a / kTwoPi);
  return a;
}

constexpr int kDetSamples = 17;  // det M(θ) is a trigonometric polynomial of degree 8 (see solve)

}  // namespace

namespace {

/// q with det M(θ) = ± q(θ)² (General6R::square_), q(θ) = qa[0] + Σ_{k ≤ 4} qa[k] cos kθ + qb[k]
/// sin kθ, from det M's 17 samples v (at θ_j = 2π j / 17) and coefficients a, b: Gauss–Newton on
/// the samples from the square root of the leading coefficients (in z = e^{iθ}, z⁸ det M = ± Q(z)²
/// with Q = z⁴ q: Q's top five coefficients from det M's top five). False unless it fits the
/// samples to 1e-9 of the largest.
bool square_root(const double* v, const double* a, const double* b, double* qa, double* qb) {
  using Basis = Eigen::Matrix<double, kDetSamples, 9>;  // (1, cos θ, sin θ, …, cos 4θ, sin 4θ) at θ_j
  static const Basis basis = [] {
    Basis B;
    for (int j = 0; j < kDetSamples; ++j) {
      B(j, 0) = 1.0;
      for (int k = 1; k <= 4; ++k)
        B(j, 2 * k - 1) = std::cos(kTwoPi * j * k / kDetSamples), B(j, 2 * k) = std::sin(kTwoPi * j * k / kDetSamples);
    }
    return B;
  }();
  const Eigen::Map<const Eigen::Matrix<double, kDetSamples, 1>> samples(v);
  const double big = samples.cwiseAbs().maxCoeff();
  if (!(big > 0.0)) return false;
  int jmax;
  samples.cwiseAbs().maxCoeff(&jmax);
  const double sign = samples[jmax] > 0.0 ? 1.0 : -1.0;
  // z⁸ det M = Σ P_m z^m, P_{8+k} = (a_k − i b_k) / 2; Q_8² = ± P_16, 2 Q_8 Q_7 = ± P_15, …
  using Cx = std::complex<double>;
  Cx P[5], Q[5];  // P[i] = P_{16−i}, Q[i] = Q_{8−i}
  for (int i = 0; i < 5; ++i) P[i] = 0.5 * sign * Cx(a[8 - i], -b[8 - i]);
  Q[0] = std::sqrt(P[0]);
  if (!(std::abs(Q[0]) > 0.0)) return false;
  for (int i = 1; i < 5; ++i) {
    Cx sum = P[i];
    for (int j = 1; j < i; ++j) sum -= Q[j] * Q[i - j];
    Q[i] = sum / (2.0 * Q[0]);
  }
  // q's coefficients: Q_{4+k} = (qa_k − i qb_k) / 2, Q_4 = qa_0
  Eigen::Matrix<double, 9, 1> x;
  x[0] = Q[4].real();
  for (int k = 1; k <= 4; ++k) x[2 * k - 1] = 2.0 * Q[4 - k].real(), x[2 * k] = -2.0 * Q[4 - k].imag();
  Eigen::Matrix<double, kDetSamples, 1> r;
  for (int it = 0; it < 6; ++it) {
    const Eigen::Matrix<double, kDetSamples, 1> qv = basis * x;
    r = sign * qv.cwiseAbs2() - samples;
    if (r.cwiseAbs().maxCoeff() <= 1e-12 * big) break;
    const Basis J = (2.0 * sign * qv).asDiagonal() * basis;
    x -= J.householderQr().solve(r);
  }
  r = sign * (basis * x).cwiseAbs2() - samples;
  if (!(r.cwiseAbs().maxCoeff() <= 1e-9 * big)) return false;
  qa[0] = x[0], qb[0] = 0.0;
  for (int k = 1; k <= 4; ++k) qa[k] = x[2 * k - 1], qb[k] = x[2 * k];
  return true;
}

/// θ3' with det M(θ3') = 0 from the determinant: det M(θ) = det M(x3) / (1 + x3²)^12 and det M(x3)
/// has the factor (1 + x3²)^4 (Raghavan–Roth), so det M(θ) is a trigonometric polynomial of degree
/// 8, interpolated exactly from 17 equispaced values and solved on the circle (no half-angle
/// singularity at θ3' = π). `square`: det M = ± q² (General6R::square_), its roots are q's (by
/// square_root), all double.
/// `unresolved`: the polynomial cannot tell its roots apart somewhere (|det| within its rounding of
/// zero over an interval, as in root clusters): the eigenvalues decide.
int determinant_roots(const Coeffs* C, bool square, double* th, bool* dbl, bool* unresolved) {
  static const auto grid = [] {
    std::array<double, 2 * kDetSamples> g{};
    for (int j = 0; j < kDetSamples; ++j)
      g[j] = std::cos(kTwoPi * j / kDetSamples), g[kDetSamples + j] = std::sin(kTwoPi * j / kDetSamples);
    return g;
  }();
  double v[kDetSamples];
  PivotOrder order;  // each sample's row order is the next one's hint
  for (int j = 0; j < kDetSamples; ++j) {
    const Reduced R(C, grid[j], grid[kDetSamples + j], order);
    v[j] = R.det, order = R.order;
  }
  double a[9], b[9];
  for (int k = 0; k <= 8; ++k) {
    double sa = 0.0, sb = 0.0;
    for (int j = 0; j < kDetSamples; ++j) {
      const int m = (j * k) % kDetSamples;
      sa += v[j] * grid[m], sb += v[j] * grid[kDetSamples + m];
    }
    a[k] = (k == 0 ? 1.0 : 2.0) * sa / kDetSamples, b[k] = 2.0 * sb / kDetSamples;
  }
  // the samples are LU determinants: relative errors up to ~1e-13 of the largest (measured)
  if (!square) return poly::trig_real_roots(a, b, 8, th, 1e-6, dbl, unresolved, 1e-12);
  double qa[5], qb[5];
  if (!square_root(v, a, b, qa, qb)) {
    *unresolved = true;
    return 0;
  }
  const int n = poly::trig_real_roots(qa, qb, 4, th, 1e-6, nullptr, unresolved, 1e-12);
  std::fill(dbl, dbl + n, true);
  return n;
}

/// The real eigenvalues (imaginary part within 1e-6 (1 + |x|)) of the quadratic M0 + x M1 + x² M2
/// (12 × 12, lu2 = LU of M2): its 24 × 24 companion matrix (fixed size, no allocation).
int companion_real_eigenvalues(const Mat12* M, const Eigen::PartialPivLU<Mat12>& lu2, double* x) {
  Eigen::Matrix<double, 24, 24> Cm = Eigen::Matrix<double, 24, 24>::Zero();
  Cm.topRightCorner<12, 12>().setIdentity();
  Cm.bottomLeftCorner<12, 12>() = -lu2.solve(M[0]);
  Cm.bottomRightCorner<12, 12>() = -lu2.solve(M[1]);
  const Eigen::EigenSolver<Eigen::Matrix<double, 24, 24>> es(Cm, false);
  if (es.info() != Eigen::Success) throw std::runtime_error("General6R: the eigenvalue iteration did not converge");
  int n = 0;
  for (int k = 0; k < 24; ++k) {
    const std::complex<double> v = es.eigenvalues()[k];
    if (std::abs(v.imag()) <= 1e-6 * (1.0 + std::abs(v))) x[n++] = v.real();
  }
  return n;
}

/// The real eigenvalues (as in companion_real_eigenvalues) of M0 + x M1 + x² M2 by the QZ pencil,
/// at most 24; `infinite` gets whether it has infinite ones.
int qz_real_eigenvalues(const Mat12* M, double* x, bool* infinite) {
  const poly::MatrixPolynomialEigen eig = poly::matrix_polynomial_eigen({M[0], M[1], M[2]});
  int n = 0;
  for (int k = 0; k < eig.values.size() && n < 24; ++k) {
    const std::complex<double> v = eig.values[k];
    if (std::abs(v.imag()) <= 1e-6 * (1.0 + std::abs(v))) x[n++] = v.real();
  }
  *infinite = eig.infinite > 0;
  return n;
}

/// θ3' with det M(θ3') = 0 from the eigenvalues: M(x3) (1 + x3²) = M0 + x3 M1 + x3² M2 in the
/// half-angle tangent x3 = tan(θ3'/2); the eigenvalues of the 24 × 24 companion matrix of M2⁻¹ M(x)
/// (fixed size, no allocation), or with M2 ill-conditioned (a solution near θ3' = π) of the QZ
/// pencil, whose infinite eigenvalues are θ3' = π.
int eigenvalue_roots(const Coeffs* C, double* th) {
  int nth = 0;
  const Mat12 M[3] = {lift(C[0] + C[1]), lift(2.0 * C[2]), lift(C[0] - C[1])};
  const Eigen::PartialPivLU<Mat12> lu2(M[2]);
  if (lu2.rcond() > 1e-9) {
    double x[24];
    const int n = companion_real_eigenvalues(M, lu2, x);
    for (int k = 0; k < n; ++k) th[nth++] = 2.0 * std::atan(x[k]);
  } else {
    double x[24];
    bool infinite;
    const int n = qz_real_eigenvalues(M, x, &infinite);
    for (int k = 0; k < n; ++k) th[nth++] = 2.0 * std::atan(x[k]);
    if (infinite && nth < 24) th[nth++] = M_PI;
  }
  return nth;
}

/// A prismatic root: M(d) = C0 + d C1 + d² C2 (lifted) has a singular d² coefficient (only p·p and
/// the last 3 quantities are quadratic in d), so d = σ + 1/y: y² M(σ + 1/y) = y² M(σ) + y (M1 +
/// 2σ M2) + M2, whose leading coefficient M(σ) is regular for σ not a root (three fixed σ tried,
/// else the QZ pencil of M(d) itself); the companion's real eigenvalues y give d (y = 0: d
/// infinite, no solution).
int displacement_roots(const Coeffs* C, double* th) {
  const Mat12 A = lift(C[0]), B = lift(C[1]), Q = lift(C[2]);
  for (const double sigma : {0.3819660112501051, -0.7071067811865476, 1.3247179572447460}) {
    const Mat12 M[3] = {Q, B + 2.0 * sigma * Q, A + sigma * B + sigma * sigma * Q};
    const Eigen::PartialPivLU<Mat12> lu2(M[2]);
    if (!(lu2.rcond() > 1e-9)) continue;
    double y[24];
    const int n = companion_real_eigenvalues(M, lu2, y);
    int nth = 0;
    for (int k = 0; k < n; ++k)
      if (std::abs(y[k]) > 1e-12) th[nth++] = sigma + 1.0 / y[k];
    return nth;
  }
  // M(σ) singular at all three (det M(d) ≡ 0 within rounding: e.g. a pose far out of reach)
  const Mat12 M[3] = {A, B, Q};
  bool infinite;  // (d infinite: no solution)
  return qz_real_eigenvalues(M, th, &infinite);
}

}  // namespace

int General6R::solve(const Mat4& T, double* out, int capacity) const { return solve_impl(T, out, capacity, nullptr); }

int General6R::solve_impl(const Mat4& T, double* out, int capacity, Probe* probe) const {
  // right side A Rz(−θ2) B Rz(−θ1) C (for the first grouping G3⁻¹ Rz(−θ2) G2⁻¹ Rz(−θ1) G1⁻¹ T G7⁻¹)
  // on the 16-point (θ1, θ2) grid, fitted in X12, 1; the links in units of the reach, the pose's
  // link K6⁻¹ = G1⁻¹ T G7⁻¹ (T⁻¹ for the reversed loop)
  Mat4 Ts = variant_.reversed ? lie::inverse_se3(T) : T;
  Ts.topRightCorner<3, 1>() /= scale_;
  const Mat4 K5inv = G0inv_ * Ts * G6inv_;
  auto link = [&](int j) -> const Mat4& { return j == 5 ? K5inv : Kinv_[j]; };
  const Mat4 &A = link(slot_[0]), &Bl = link(slot_[1]), &Cl = link(slot_[2]);
  Eigen::Matrix<double, 16, 14> Y;
  for (int a = 0; a < 4; ++a) {
    const Cols34 U = Bl * rz_times(kGridC[a], -kGridS[a], Cl.rightCols<2>());
    for (int b = 0; b < 4; ++b) Y.row(4 * a + b) = quantities(A * rz_times(kGridC[b], -kGridS[b], U)).transpose();
  }
  const Eigen::Matrix<double, 14, 9> Q = right_fit().lazyProduct(Y).transpose();
  if (!Q.allFinite()) return 0;  // a pose so far away that p·p overflows: unreachable
  const Eigen::HouseholderQR<Eigen::Matrix<double, 14, 8>> qr(Q.leftCols<8>());
  // columns 5…14 of the QR's Q: the last 6 span the left null space (N B = 0); the LS solution's
  // entries 5…8 (s1, c1, s2, c2) are P y with P = R22⁻¹ Q[:, 5…8]ᵀ (R⁻¹ is upper triangular)
  Eigen::Matrix<double, 14, 10> Qc = Eigen::Matrix<double, 14, 10>::Zero();
  Qc.bottomRows<10>().setIdentity();
  Qc.applyOnTheLeft(qr.householderQ());
  const Eigen::Matrix<double, 6, 14> N = Qc.rightCols<6>().transpose();
  const Eigen::Matrix<double, 4, 14> P = qr.matrixQR().block<4, 4>(4, 4).triangularView<Eigen::Upper>().solve(
      Qc.leftCols<4>().transpose());
  // (s1, c1, s2, c2) = PA (1, c3', s3') ⊗ X45 with PA = P [A0 A1 A2], A = left_ with Q's constant
  // column moved to the left side
  Eigen::Matrix<double, 4, 27> PA = P.lazyProduct(left_);
  PA.col(8).noalias() -= P * Q.col(8);
  // 6 equations C(θ3') m9 = 0, C = C0 + cos θ3' C1 + sin θ3' C2, in the monomials m9 = x4^i x5^j
  // (i, j ≤ 2) of the half-angle tangents of θ4', θ5' (X45 (1 + x4²)(1 + x5²) = K m9, AK
  // precomputed, with Q's constant column moved left: A0 K = (left A0) K − Q8 K8); rows scaled to
  // unit size
  static const Eigen::Matrix<double, 9, 9> K = half_angle_map();
  Eigen::Matrix<double, 14, 9> A0K = leftK_.leftCols<9>();
  A0K.noalias() -= Q.col(8) * K.row(8);
  Coeffs C[3] = {N.lazyProduct(A0K), N.lazyProduct(leftK_.middleCols<9>(9)), N.lazyProduct(leftK_.rightCols<9>())};
  for (int r = 0; r < 6; ++r) {
    const double size = std::sqrt(C[0].row(r).squaredNorm() + C[1].row(r).squaredNorm() + C[2].row(r).squaredNorm());
    if (!(size > 0.0)) return 0;
    for (Coeffs& Ck : C) Ck.row(r) /= size;
  }

  // θ3' with det M(θ3') = 0 (M = lift(C), 12 × 12: the equations and the same times x4), and m as
  // the null vector of M(θ3'): inverse iteration on the reduced equations (a fixed right-hand
  // side). A null space of dimension two (two solutions sharing θ3, a double root of the
  // determinant) shows as a vector without the monomial structure; the two solutions' vectors are
  // then the combinations α z0 + z1 of that space that have it (Reduced::null_space2, quadratics in
  // α). A simple root of the determinant whose vector lacks the structure is inaccurate: the
  // eigenvalues decide then.
  static constexpr double rhs[6] = {0.3, 0.62, 0.94, 1.26, 1.58, 1.9};
  int nroots = 0;
  double roots[24], roots_c[24], roots_s[24];  // θ3' and its cosine and sine
  Eigen::Matrix<double, 12, 24> nulls;
  double th_det[24];  // the determinant's roots, for when the eigenvalue iteration fails
  bool dbl_det[24] = {};
  int nth_det = -1;
  for (bool eigen = method_ == General6RMethod::Eigenvalues;; eigen = true) {
    double th[24];
    bool dbl[24] = {};
    int nth;
    if (!eigen) {
      bool unresolved = false;
      nth = nth_det = determinant_roots(C, square_, th_det, dbl_det, &unresolved);
      if (unresolved) {
        if (probe) ++probe->redone;
        continue;
      }
      std::copy(th_det, th_det + nth, th), std::copy(dbl_det, dbl_det + nth, dbl);
    } else {
      try {
        nth = prismatic_ >= 0 ? displacement_roots(C, th) : eigenvalue_roots(C, th);
      } catch (const std::runtime_error&) {
        // the iteration did not converge (QZ, rarely: nearly degenerate pencils): the
        // determinant's roots if there are any, else no solution for this pose
        if (nth_det < 0) return 0;
        nth = nth_det;
        std::copy(th_det, th_det + nth, th), std::copy(dbl_det, dbl_det + nth, dbl);
      }
    }
    nroots = 0;
    bool retry = false;
    PivotOrder order;  // each root's row order is the next one's hint
    for (int k = 0; k < nth && nroots < 24 && !retry; ++k) {
      // (1, c3', s3') at the root; a prismatic root: (1, d3, d3²)
      const double ck = prismatic_ >= 0 ? th[k] : std::cos(th[k]), sk = prismatic_ >= 0 ? th[k] * th[k] : std::sin(th[k]);
      const Reduced R(C, ck, sk, order);
      order = R.order;
      auto keep = [&](const Vec12& z) {  // (a root may give several: each is kept while there is room)
        if (nroots == 24) return;
        roots[nroots] = th[k], roots_c[nroots] = ck, roots_s[nroots] = sk;
        nulls.col(nroots++) = z;
      };
      Vec12 z[2];
      auto single = [&] { return R.null_vector(rhs).normalized(); };  // (for a double root: a fallback)
      // the eigenvalues where det M is a square: each double root is two eigenvalues split by
      // rounding (or more, where q has a double root too), each taken as simple and as double
      const bool both = eigen && square_;
      if (!dbl[k] || both) {
        const Vec12 z0 = single();
        if (!z0.allFinite()) continue;
        if (structure_residual(z0) <= 1e-6) {
          keep(z0);
          if (!both) continue;
        } else if (!eigen) {
          retry = true;
          continue;
        }
      }
      // two solutions sharing θ3: in the null space's span, the combinations α z0 + z1 (or z0) with
      // the monomial structure; each of the six relations is a quadratic in α that both solve
      R.null_space2(z[0], z[1]);
      if (!z[0].allFinite() || !z[1].allFinite()) {
        if (single().allFinite()) keep(single());
        continue;
      }
      double rel[6][3], size[6];
      int by_size[6];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 2; ++j) {
          const int a = 3 * i + j, bb = 3 * (i + 1) + j + 1, c = 3 * i + j + 1, e = 3 * (i + 1) + j;
          double* q = rel[2 * i + j];
          q[2] = z[0][a] * z[0][bb] - z[0][c] * z[0][e];
          q[1] = z[0][a] * z[1][bb] + z[1][a] * z[0][bb] - z[0][c] * z[1][e] - z[1][c] * z[0][e];
          q[0] = z[1][a] * z[1][bb] - z[1][c] * z[1][e];
          size[2 * i + j] = std::abs(q[0]) + std::abs(q[1]) + std::abs(q[2]), by_size[2 * i + j] = 2 * i + j;
        }
      std::sort(by_size, by_size + 6, [&](int x, int y) { return size[x] > size[y]; });
      // the candidates (z0, and the relations' roots, the best-scaled relation first), nearest a
      // monomial vector first: the two nearest distinct ones are kept (Newton decides: near a
      // double root, as at two close roots of q, none is exact); the rest are not needed once two
      // are exact
      Vec12 cand[13];
      double dist[13];
      int nc = 0, pick[2], nk = 0;
      auto add = [&](const Vec12& v) { cand[nc] = v, dist[nc++] = monomial_distance(v); };
      auto select = [&] {  // whether both picks are exact
        nk = 0;
        for (int round = 0; round < 2; ++round) {
          int best = -1;
          for (int c = 0; c < nc; ++c)
            if (dist[c] <= 0.1 && (nk == 0 || std::abs(cand[c].dot(cand[pick[0]])) < 1.0 - 1e-6) &&
                (best < 0 || dist[c] < dist[best]))
              best = c;
          if (best < 0) break;
          pick[nk++] = best;
        }
        return nk == 2 && dist[pick[1]] <= 1e-9;
      };
      add(z[0]);  // α = ∞
      for (int r : by_size) {
        if (size[r] < 1e-6 * size[by_size[0]]) break;
        double t[2];
        const int nt = poly::real_roots(rel[r], 2, t);
        for (int i = 0; i < nt; ++i) add((t[i] * z[0] + z[1]).normalized());
        if (select()) break;
      }
      for (int i = 0; i < nk; ++i) keep(cand[pick[i]]);
      if (nk == 0 && single().allFinite()) keep(single());  // no monomial vector in the span: the inverse iteration's
    }
    if (!retry) break;
    if (probe) ++probe->redone;
  }

  double found[16][6];
  int count = 0;
  for (int k = 0; k < nroots; ++k) {
    // m_{3i+j} ∝ x4^i x5^j: the half angles as atan2(n, e); cos u = (e² − n²) / (e² + n²), sin u =
    // 2 n e / (e² + n²) for u = 2 atan2(n, e)
    double n4, e4, n5, e5;
    half_angle_ratios(nulls.col(k), n4, e4, n5, e5);
    const double r4 = n4 * n4 + e4 * e4, r5 = n5 * n5 + e5 * e5;
    // the angles, and their cosines and sines (fk and J_s then need no trigonometric calls)
    const double u3 = roots[k], c3 = roots_c[k], s3 = roots_s[k];
    const double c4 = (e4 * e4 - n4 * n4) / r4, s4 = 2.0 * n4 * e4 / r4, c5 = (e5 * e5 - n5 * n5) / r5,
                 s5 = 2.0 * n5 * e5 / r5;
    // the angles in their roles θ1 … θ6, and their cosines and sines (fk and J_s then need no
    // trigonometric calls), written to the chain's joints role_[k]
    double q[6], cq[6], sq[6];
    const int* jr = role_;
    auto shifted = [&](int role, double c, double s, int i) {
      cq[jr[role]] = c * offset_cos_[i] - s * offset_sin_[i], sq[jr[role]] = s * offset_cos_[i] + c * offset_sin_[i];
    };
    shifted(2, c3, s3, 0), shifted(3, c4, s4, 1), shifted(4, c5, s5, 2);
    q[jr[2]] = prismatic_ >= 0 ? u3 * scale_ : u3 + offset_[0], q[jr[3]] = 2.0 * detail::atan2(n4, e4) + offset_[1];
    q[jr[4]] = 2.0 * detail::atan2(n5, e5) + offset_[2];
    const Eigen::Matrix<double, 4, 1> x12 =
        (PA.leftCols<9>() + c3 * PA.middleCols<9>(9) + s3 * PA.rightCols<9>()) * products(c4, s4, c5, s5);
    const double h1 = std::sqrt(x12[0] * x12[0] + x12[1] * x12[1]), h2 = std::sqrt(x12[2] * x12[2] + x12[3] * x12[3]);
    if (!(h1 > 0.0) || !(h2 > 0.0)) continue;
    cq[jr[0]] = x12[1] / h1, sq[jr[0]] = x12[0] / h1, cq[jr[1]] = x12[3] / h2, sq[jr[1]] = x12[2] / h2;
    q[jr[0]] = detail::atan2(x12[0], x12[1]), q[jr[1]] = detail::atan2(x12[2], x12[3]);
    // the eliminated joint e: with F0 = fk(q | θe = 0), T F0⁻¹ = exp(θe S_e(q)), a rotation about the
    // current axis S_e(q) (column e of J_s(q), which does not depend on θe): the angle it turns a
    // vector x ⊥ that axis by
    const int e = jr[5];
    cq[e] = 1.0, sq[e] = 0.0, q[e] = 0.0;
    Jacobian J;
    Mat4 F0;
    if (prismatic_ >= 0) {  // (fk_cos_sin is for revolute joints)
      J = chain_.jacobian_space(Eigen::Map<const Eigen::Matrix<double, 6, 1>>(q), F0);
    } else {
      F0 = chain_.fk_cos_sin(cq, sq, &J);
    }
    const Vec3 w = J.col(e).head<3>();
    const Vec3 x = (std::abs(w.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(w).normalized();
    const Vec3 y = T.topLeftCorner<3, 3>() * (F0.topLeftCorner<3, 3>().transpose() * x);
    const double x6 = x.dot(y), y6 = w.dot(x.cross(y)), h6 = std::sqrt(x6 * x6 + y6 * y6);
    if (!(h6 > 0.0)) continue;
    cq[e] = x6 / h6, sq[e] = y6 / h6, q[e] = detail::atan2(y6, x6);
    // J_s(q) holds for the last joint eliminated (no column depends on θ6); else it is recomputed
    const detail::NewtonStart start{cq, sq, e == 5 ? &J : nullptr, nullptr};
    double error0 = 0.0;  // the candidate's pose error (position relative to the reach, rotation)
    if (probe) {
      const Mat4 F = prismatic_ >= 0 ? chain_.fk(Eigen::Map<const Eigen::Matrix<double, 6, 1>>(q)) : chain_.fk_cos_sin(cq, sq);
      const Vec3 dw = lie::vee3(T.topLeftCorner<3, 3>() * F.topLeftCorner<3, 3>().transpose());
      error0 = std::max((T.topRightCorner<3, 1>() - F.topRightCorner<3, 1>()).norm() / scale_, dw.norm());
    }
    if (!detail::refine_on_fk(chain_, T, q, -1, scale_, 8, 1e-2, prismatic_ >= 0 ? nullptr : &start))
      continue;  // kept at 1e-10
    if (probe) probe->raw_error = std::max(probe->raw_error, error0);
    for (int j = 0; j < 6; ++j)
      if (j != prismatic_) q[j] = wrap_angle(q[j]);
    bool dup = false;
    for (int s = 0; s < count && !dup; ++s) {
      double dist = 0.0;
      for (int j = 0; j < 6; ++j) dist = std::max(dist, gap(j, q[j], found[s][j]));
      dup = dist <= 1e-7;
    }
    if (dup || count == 16) continue;
    std::copy(q, q + 6, found[count]);
    if (count < capacity) std::copy(q, q + 6, out + 6 * count);
    ++count;
  }
  return count;
}

}  // namespace screwkit::ik
