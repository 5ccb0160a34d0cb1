#include "screwkit/ik/general_6r.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "../lie/atan2.hpp"
#include "newton.hpp"
#include "screwkit/lie/se3.hpp"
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

/// l, p (third and fourth columns), p·p, p·l, p × l, (p·p) l − 2 (p·l) p.
Vec14 quantities(const Mat4& M) {
  const Vec3 l = M.block<3, 1>(0, 2), p = M.block<3, 1>(0, 3);
  const double pp = p.dot(p), pl = p.dot(l);
  Vec14 q;
  q << l, p, pp, pl, p.cross(l), pp * l - 2.0 * pl * p;
  return q;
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

General6R::General6R(const Chain& chain) : chain_(chain) {
  if (chain.dof() != 6) throw std::invalid_argument("General6R: the chain must have 6 joints");
  for (const JointType t : chain.joint_types())
    if (t != JointType::Revolute) throw std::invalid_argument("General6R: every joint must be revolute (6R)");
  // joint frames at home: z along the axis, origin on it; e^{θ S_i} = F_i Rz(θ) F_i⁻¹
  Mat4 F[6];
  for (int i = 0; i < 6; ++i) {
    const Vec3 w = chain.screws_home()[i].head<3>(), v = chain.screws_home()[i].tail<3>();
    const Vec3 r = w.cross(v);  // the point of the axis nearest the origin (|w| = 1)
    Vec3 x = (std::abs(w.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(w).normalized();
    F[i] = Mat4::Identity();
    F[i].block<3, 1>(0, 0) = x, F[i].block<3, 1>(0, 1) = w.cross(x), F[i].block<3, 1>(0, 2) = w;
    F[i].block<3, 1>(0, 3) = r;
  }
  G_[0] = F[0];
  for (int i = 1; i < 6; ++i) G_[i] = lie::inverse_se3(F[i - 1]) * F[i];
  G_[6] = lie::inverse_se3(F[5]) * chain.home();
  double reach = 0.0;
  for (int i = 1; i < 7; ++i) reach += G_[i].block<3, 1>(0, 3).norm();
  scale_ = std::max(reach, 1e-9);
  // fixed offsets (irrational multiples of π): solutions at θ' = π, where a half-angle tangent is
  // infinite, are then unlikely
  offset_[0] = 0.5 * (std::sqrt(5.0) - 1.0), offset_[1] = std::sqrt(2.0) - 1.0, offset_[2] = 0.5 * std::sqrt(3.0) - 0.2;
  // left side: Rz(θ3) G4 Rz(θ4) G5 Rz(θ5) G6 on the 64-point grid of (θ3', θ4', θ5'), fitted in the
  // basis (1, c3', s3') ⊗ X45(θ4', θ5')
  Eigen::Matrix<double, 64, 27> B;
  Eigen::Matrix<double, 64, 14> Y;
  auto shifted = [](double c, double s, double off, double& co, double& so) {
    co = c * std::cos(off) - s * std::sin(off), so = s * std::cos(off) + c * std::sin(off);
  };
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b)
      for (int e = 0; e < 4; ++e) {
        const int row = 16 * a + 4 * b + e;
        const Vec9 x = products(kGridC[b], kGridS[b], kGridC[e], kGridS[e]);
        B.row(row) << x.transpose(), kGridC[a] * x.transpose(), kGridS[a] * x.transpose();
        double c3, s3, c4, s4, c5, s5;
        shifted(kGridC[a], kGridS[a], offset_[0], c3, s3);
        shifted(kGridC[b], kGridS[b], offset_[1], c4, s4);
        shifted(kGridC[e], kGridS[e], offset_[2], c5, s5);
        Y.row(row) = quantities(rz(c3, s3) * G_[3] * rz(c4, s4) * G_[4] * rz(c5, s5) * G_[5]).transpose();
      }
  left_ = (fit_operator(B) * Y).transpose();
  // Self-check: for special geometry (intersecting or parallel axes, as in Pieper and UR arms) B
  // loses rank or the pencil is singular and the elimination finds nothing; three fixed test poses
  // must give back the angles that made them.
  const double probes[3][6] = {{0.3, -0.7, 1.1, 0.4, -1.3, 0.9}, {-2.1, 0.5, -0.4, 2.6, 0.8, -1.7}, {1.4, 2.2, -2.8, -0.9, 2.0, 0.2}};
  for (const auto& probe : probes) {
    const Eigen::Map<const Eigen::Matrix<double, 6, 1>> q(probe);
    double sols[16 * 6];
    int k = 0;
    try {
      k = solve(chain.fk(q), sols, 16);
    } catch (const std::runtime_error&) {
      k = 0;
    }
    bool found = false;
    for (int s = 0; s < std::min(k, 16) && !found; ++s) {
      double d = 0.0;
      for (int j = 0; j < 6; ++j) d = std::max(d, std::abs(std::remainder(sols[6 * s + j] - q[j], kTwoPi)));
      found = d <= 1e-6;
    }
    if (!found)
      throw std::invalid_argument(
          "General6R: the elimination is degenerate for this geometry (special axes, e.g. intersecting or parallel "
          "ones: it failed its self-check); solve such chains in closed form (ik.solve)");
  }
}

int General6R::solve(const Mat4& T, double* out, int capacity) const {
  // right side G3⁻¹ Rz(−θ2) G2⁻¹ Rz(−θ1) G1⁻¹ T G7⁻¹ on the 16-point (θ1, θ2) grid, fitted in X12, 1
  const Mat4 Tp = lie::inverse_se3(G_[0]) * T * lie::inverse_se3(G_[6]);
  const Mat4 G2i = lie::inverse_se3(G_[1]), G3i = lie::inverse_se3(G_[2]);
  Eigen::Matrix<double, 16, 14> Y;
  for (int a = 0; a < 4; ++a) {
    const Mat4 U = G2i * rz(kGridC[a], -kGridS[a]) * Tp;
    for (int b = 0; b < 4; ++b) Y.row(4 * a + b) = quantities(G3i * rz(kGridC[b], -kGridS[b]) * U).transpose();
  }
  const Eigen::Matrix<double, 14, 9> Q = (right_fit() * Y).transpose();
  if (!Q.allFinite()) return 0;  // a pose so far away that p·p overflows: unreachable
  Eigen::Matrix<double, 14, 9> A0 = left_.leftCols<9>();
  A0.col(8) -= Q.col(8);
  const Eigen::Matrix<double, 14, 9> A1 = left_.middleCols<9>(9), A2 = left_.rightCols<9>();
  const Eigen::Matrix<double, 14, 8> B = Q.leftCols<8>();
  const Eigen::HouseholderQR<Eigen::Matrix<double, 14, 8>> qr(B);
  const Eigen::Matrix<double, 14, 14> Qfull = qr.householderQ();
  const Eigen::Matrix<double, 6, 14> N = Qfull.rightCols<6>().transpose();  // N B = 0
  static const Eigen::Matrix<double, 9, 9> K = half_angle_map();
  const Eigen::Matrix<double, 6, 9> S0 = N * A0, S1 = N * A1, S2 = N * A2;
  const Eigen::Matrix<double, 6, 9> C[3] = {(S0 + S1) * K, 2.0 * S2 * K, (S0 - S1) * K};
  using Mat12 = Eigen::Matrix<double, 12, 12>;
  Mat12 M[3];
  for (int k = 0; k < 3; ++k) {
    M[k].setZero();
    M[k].block<6, 9>(0, 0) = C[k];
    M[k].block<6, 9>(6, 3) = C[k];  // the same equations times x4
  }
  // Real x3 with M(x3) m = 0, and m. With M2 well conditioned: the eigenvalues alone of the 24 × 24
  // companion matrix of M2⁻¹ M(x) (fixed size, no allocation), then m as the null vector of M(x3)
  // from its full-pivoting LU; otherwise (x3 near infinity, a singular M2) the QZ pencil.
  int nroots = 0;
  double roots[24];
  Eigen::Matrix<double, 12, 24> nulls;
  const Eigen::PartialPivLU<Mat12> lu2(M[2]);
  if (lu2.rcond() > 1e-9) {
    Eigen::Matrix<double, 24, 24> Cm = Eigen::Matrix<double, 24, 24>::Zero();
    Cm.topRightCorner<12, 12>().setIdentity();
    Cm.bottomLeftCorner<12, 12>() = -lu2.solve(M[0]);
    Cm.bottomRightCorner<12, 12>() = -lu2.solve(M[1]);
    const Eigen::EigenSolver<Eigen::Matrix<double, 24, 24>> es(Cm, false);
    if (es.info() != Eigen::Success) throw std::runtime_error("General6R: the eigenvalue iteration did not converge");
    for (int k = 0; k < 24; ++k) {
      const std::complex<double> x = es.eigenvalues()[k];
      if (std::abs(x.imag()) > 1e-6 * (1.0 + std::abs(x))) continue;
      const Eigen::FullPivLU<Mat12> lu(M[0] + x.real() * M[1] + x.real() * x.real() * M[2]);
      const Mat12 U = lu.matrixLU().triangularView<Eigen::Upper>();
      // U z = 0 with the last free unknowns set (the pivots are decreasing: U11 ≈ 0, and U10 ≈ 0
      // too when two solutions share θ3, a two-dimensional null space)
      const bool two = std::abs(U(10, 10)) <= 1e-7 * std::abs(U(0, 0));
      Eigen::Matrix<double, 12, 1> z[2];
      for (int b = 0; b < (two ? 2 : 1); ++b) {
        z[b].setZero();
        z[b][11 - b] = 1.0;
        for (int i = two ? 9 : 10; i >= 0; --i)
          z[b][i] = -U.row(i).segment(i + 1, 11 - i).dot(z[b].segment(i + 1, 11 - i)) / U(i, i);
        z[b] = lu.permutationQ() * z[b];
      }
      if (!two) {
        roots[nroots] = x.real();
        nulls.col(nroots++) = z[0];
        continue;
      }
      // the null vectors of the two solutions are the combinations α z0 + β z1 with the monomial
      // structure m_{3i+j} m_{3(i+1)+j+1} = m_{3i+j+1} m_{3(i+1)+j}: a quadratic in α : β (the
      // best-scaled of these six relations)
      double best[3] = {0, 0, 0}, size = -1.0;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 2; ++j) {
          const int a = 3 * i + j, bb = 3 * (i + 1) + j + 1, c = 3 * i + j + 1, e = 3 * (i + 1) + j;
          const double q2 = z[0][a] * z[0][bb] - z[0][c] * z[0][e];
          const double q1 = z[0][a] * z[1][bb] + z[1][a] * z[0][bb] - z[0][c] * z[1][e] - z[1][c] * z[0][e];
          const double q0 = z[1][a] * z[1][bb] - z[1][c] * z[1][e];
          const double sz = std::abs(q2) + std::abs(q1) + std::abs(q0);
          if (sz > size) size = sz, best[0] = q0, best[1] = q1, best[2] = q2;
        }
      double t[2];  // α/β (β = 1), or β/α = 0 when the quadratic's leading coefficient vanishes
      const int nt = poly::real_roots(best, 2, t);
      for (int r = 0; r < nt && nroots < 24; ++r) {
        roots[nroots] = x.real();
        nulls.col(nroots++) = (t[r] * z[0] + z[1]).normalized();
      }
    }
  } else {
    const poly::MatrixPolynomialEigen eig = poly::matrix_polynomial_eigen({M[0], M[1], M[2]});
    for (int k = 0; k < eig.values.size() && nroots < 24; ++k) {
      const std::complex<double> x = eig.values[k];
      if (std::abs(x.imag()) > 1e-6 * (1.0 + std::abs(x))) continue;
      Eigen::VectorXcd v = eig.vectors.col(k);
      int big = 0;
      v.cwiseAbs().maxCoeff(&big);
      roots[nroots] = x.real();
      nulls.col(nroots++) = (v / v[big]).real();
    }
  }

  double found[16][6];
  int count = 0;
  for (int k = 0; k < nroots; ++k) {
    const double x3 = roots[k];
    const Eigen::Matrix<double, 12, 1> m = nulls.col(k);  // m_{3i+j} ∝ x4^i x5^j
    // x4 = m_{3(i+1)+j} / m_{3i+j} and x5 = m_{3i+j+1} / m_{3i+j} from the pair of largest norm,
    // as the half angle atan2(numerator, denominator): x = ∞ (θ' = π) is then no special case
    int d4 = 0, d5 = 0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (std::hypot(m[3 * i + j + 3], m[3 * i + j]) > std::hypot(m[d4 + 3], m[d4])) d4 = 3 * i + j;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 2; ++j)
        if (std::hypot(m[3 * i + j + 1], m[3 * i + j]) > std::hypot(m[d5 + 1], m[d5])) d5 = 3 * i + j;
    double q[6];
    q[2] = 2.0 * std::atan(x3) + offset_[0];
    q[3] = 2.0 * std::atan2(m[d4 + 3], m[d4]) + offset_[1];
    q[4] = 2.0 * std::atan2(m[d5 + 1], m[d5]) + offset_[2];
    const double u3 = q[2] - offset_[0], u4 = q[3] - offset_[1], u5 = q[4] - offset_[2];
    const Vec9 x45 = products(std::cos(u4), std::sin(u4), std::cos(u5), std::sin(u5));
    const Vec14 rhs = (A0 + std::cos(u3) * A1 + std::sin(u3) * A2) * x45;
    const Eigen::Matrix<double, 8, 1> x12 = qr.solve(rhs);
    q[0] = detail::atan2(x12[4], x12[5]);
    q[1] = detail::atan2(x12[6], x12[7]);
    q[5] = 0.0;
    Eigen::Map<Eigen::Matrix<double, 6, 1>> qv(q);
    const Mat4 R6 = G_[6] * lie::inverse_se3(chain_.fk(qv)) * T * lie::inverse_se3(G_[6]);  // Rz(θ6)
    q[5] = detail::atan2(R6(1, 0), R6(0, 0));
    if (!detail::refine_on_fk(chain_, T, q, -1, scale_, 8, 1e-2)) continue;  // kept at 1e-10
    for (double& a : q) a = std::remainder(a, kTwoPi);
    bool dup = false;
    for (int s = 0; s < count && !dup; ++s) {
      double dist = 0.0;
      for (int j = 0; j < 6; ++j) {
        const double dj = std::abs(q[j] - found[s][j]);
        dist = std::max(dist, std::min(dj, kTwoPi - dj));
      }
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
