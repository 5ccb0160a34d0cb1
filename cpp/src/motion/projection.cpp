#include "screwkit/motion/projection.hpp"

#include "../format.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "screwkit/lie/se3.hpp"
#include "screwkit/lie/so3.hpp"

namespace screwkit::motion {

namespace {

/// The r-th derivative of the B-spline N_{i,p} on the knots u at t (0/0 terms dropped).
double bspline(const std::vector<double>& u, int i, int p, int r, double t) {
  if (p == 0) {
    if (r > 0) return 0.0;
    const bool last = u[i + 1] == u.back() && t == u.back();
    return (u[i] <= t && (t < u[i + 1] || last) && u[i] < u[i + 1]) ? 1.0 : 0.0;
  }
  const double da = u[i + p] - u[i], db = u[i + p + 1] - u[i + 1];
  if (r == 0) {
    const double A = da > 0 ? (t - u[i]) / da * bspline(u, i, p - 1, 0, t) : 0.0;
    const double B = db > 0 ? (u[i + p + 1] - t) / db * bspline(u, i + 1, p - 1, 0, t) : 0.0;
    return A + B;
  }
  const double A = da > 0 ? bspline(u, i, p - 1, r - 1, t) / da : 0.0;
  const double B = db > 0 ? bspline(u, i + 1, p - 1, r - 1, t) / db : 0.0;
  return p * (A - B);
}

double binomial(int n, int k) {
  double b = 1.0;
  for (int j = 1; j <= k; ++j) b = b * (n - k + j) / j;
  return b;
}

/// Bernstein B_{i,N}(t) (0 outside 0 ≤ i ≤ N).
double bernstein(int i, int N, double t) {
  if (i < 0 || i > N || N < 0) return 0.0;
  return binomial(N, i) * std::pow(t, i) * std::pow(1.0 - t, N - i);
}

Mat3 skew(const Vec3& w) { return lie::hat3(w); }

}  // namespace

void basis_functions(Basis basis, int n, double t, std::vector<double> (&f)[3]) {
  for (auto& v : f) v.assign(n, 0.0);
  if (basis == Basis::Bernstein) {
    const int N = n - 1;
    for (int i = 0; i < n; ++i) {
      f[0][i] = bernstein(i, N, t);
      f[1][i] = N * (bernstein(i - 1, N - 1, t) - bernstein(i, N - 1, t));
      f[2][i] = N * (N - 1) * (bernstein(i - 2, N - 2, t) - 2.0 * bernstein(i - 1, N - 2, t) + bernstein(i, N - 2, t));
    }
  } else if (basis == Basis::BSpline) {
    std::vector<double> u(n + 4);  // clamped uniform knots: 0,0,0,0, 1/(n−3), …, 1,1,1,1
    for (int k = 0; k < n + 4; ++k) u[k] = std::clamp(static_cast<double>(k - 3) / (n - 3), 0.0, 1.0);
    for (int i = 0; i < n; ++i)
      for (int r = 0; r < 3; ++r) f[r][i] = bspline(u, i, 3, r, t);
  } else {  // Lagrange on i / (n − 1): the product's derivatives by the product rule
    for (int i = 0; i < n; ++i) {
      double p = 1.0, d = 0.0, dd = 0.0;  // running product and its derivatives
      for (int j = 0; j < n; ++j) {
        if (j == i) continue;
        const double den = static_cast<double>(i - j) / (n - 1), a = (t - static_cast<double>(j) / (n - 1)) / den,
                     da = 1.0 / den;
        dd = dd * a + 2.0 * d * da, d = d * a + p * da, p *= a;
      }
      f[0][i] = p, f[1][i] = d, f[2][i] = dd;
    }
  }
}

ProjectedMotion::ProjectedMotion(std::vector<Mat4> poses, Basis basis, const Mat3& W, const Vec3& c)
    : poses_(std::move(poses)), basis_(basis), W_(W), c_(c) {
  const std::size_t n = poses_.size();
  if (n < 2 || (basis == Basis::BSpline && n < 4))
    throw std::invalid_argument("ProjectedMotion: at least 2 poses (4 for cubic B-splines)");
  for (std::size_t i = 0; i < n; ++i)
    if (!poses_[i].allFinite() || !lie::is_rigid(poses_[i], 1e-9))
      throw std::invalid_argument("ProjectedMotion: pose " + std::to_string(i) + " is not a finite rigid transform");
  if (!W.allFinite() || (W - W.transpose()).cwiseAbs().maxCoeff() > 1e-12 * (1.0 + W.cwiseAbs().maxCoeff()))
    throw std::invalid_argument("ProjectedMotion: W must be symmetric and finite");
  const Eigen::SelfAdjointEigenSolver<Mat3> es(W);
  if (!(es.eigenvalues()[0] > 1e-12 * es.eigenvalues()[2]))
    throw std::invalid_argument("ProjectedMotion: W must be positive definite (for body points: not coplanar)");
}

ProjectedMotion::ProjectedMotion(std::vector<Mat4> poses, Basis basis, const Mat3& W)
    : ProjectedMotion(std::move(poses), basis, W, Vec3::Zero()) {}

ProjectedMotion ProjectedMotion::from_points(std::vector<Mat4> poses, Basis basis, const std::vector<Vec3>& points) {
  if (points.size() < 4) throw std::invalid_argument("ProjectedMotion: at least 4 body points");
  Vec3 c = Vec3::Zero();
  for (const Vec3& a : points) {
    if (!a.allFinite()) throw std::invalid_argument("ProjectedMotion: body points must be finite");
    c += a;
  }
  c /= static_cast<double>(points.size());
  Mat3 W = Mat3::Zero();
  for (const Vec3& a : points) W += (a - c) * (a - c).transpose();
  return ProjectedMotion(std::move(poses), basis, W, c);
}

MotionSample ProjectedMotion::sample(double t) const {
  if (!(t >= 0.0 && t <= 1.0)) throw std::invalid_argument("ProjectedMotion: t = " + detail::num(t) + " is outside [0, 1]");
  std::vector<double> f[3];
  basis_functions(basis_, static_cast<int>(poses_.size()), t, f);
  Mat3 M[3] = {Mat3::Zero(), Mat3::Zero(), Mat3::Zero()};
  Vec3 T[3] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  for (std::size_t i = 0; i < poses_.size(); ++i)
    for (int r = 0; r < 3; ++r) M[r] += f[r][i] * poses_[i].topLeftCorner<3, 3>(), T[r] += f[r][i] * poses_[i].topRightCorner<3, 1>();
  const Mat3 A = M[0] * W_, dA = M[1] * W_, ddA = M[2] * W_;
  if (!(A.determinant() > 0.0))
    throw std::invalid_argument("ProjectedMotion: det M W ≤ 0 at t = " + detail::num(t) +
                                " (the affine interpolant has no nearby rotation)");
  // polar decomposition A = R S from the SVD A = U Σ Vᵀ: R = U Vᵀ, S = V Σ Vᵀ
  const Eigen::JacobiSVD<Mat3> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Mat3 R = svd.matrixU() * svd.matrixV().transpose();
  const Mat3 S = svd.matrixV() * svd.singularValues().asDiagonal() * svd.matrixV().transpose();
  // ((tr S) I − S) ω_b = vee(RᵀȦ − ȦᵀR); differentiated once more for ω̇_b (Ṙ = R Ω, Ṡ = RᵀȦ − Ω S)
  const Mat3 Kinv = ((S.trace() * Mat3::Identity()) - S).inverse();
  const Mat3 X = R.transpose() * dA;
  const Vec3 wb = Kinv * lie::vee3(X - X.transpose());
  const Mat3 Om = skew(wb), dR = R * Om, dS = X - Om * S;
  const Mat3 dX = dR.transpose() * dA + R.transpose() * ddA;
  const Vec3 dwb = Kinv * (lie::vee3(dX - dX.transpose()) - (dS.trace() * Mat3::Identity() - dS) * wb);
  const Mat3 ddR = R * (Om * Om + skew(dwb));
  // d = T + (M − R) c and its derivatives
  const Vec3 d = T[0] + (M[0] - R) * c_, dd = T[1] + (M[1] - dR) * c_, ddd = T[2] + (M[2] - ddR) * c_;
  CurveJet j{d, dd, ddd, Vec3::Zero(), Vec3::Zero()};
  return screw_sample(R, j, R * wb, R * dwb);
}

}  // namespace screwkit::motion
