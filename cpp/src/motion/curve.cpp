#include "screwkit/motion/curve.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "screwkit/lie/se3.hpp"

namespace screwkit::motion {

FrenetScalars frenet_scalars(const CurveJet& j) noexcept {
  const Vec3 b = j.d1.cross(j.d2);
  const double v = j.d1.norm(), bb = b.squaredNorm();
  if (!(std::sqrt(bb) > 1e-9 * v * j.d2.norm())) return {v, 0.0, 0.0};  // straight (to rounding): κ = 0, τ undefined
  return {v, std::sqrt(bb) / (v * v * v), b.dot(j.d3) / bb};
}

namespace {

void check_breaks(const std::vector<double>& b, const char* what) {
  for (double x : b)
    if (!std::isfinite(x)) throw std::invalid_argument(std::string(what) + " must be finite");
  for (std::size_t k = 1; k < b.size(); ++k)
    if (!(b[k] > b[k - 1])) throw std::invalid_argument(std::string(what) + " must be strictly increasing");
}

}  // namespace

PiecewisePolynomial::PiecewisePolynomial(std::vector<double> breaks, std::vector<Coeffs> coeffs)
    : breaks_(std::move(breaks)), coeffs_(std::move(coeffs)) {
  if (breaks_.size() < 2) throw std::invalid_argument("PiecewisePolynomial: at least 2 breaks (one piece)");
  check_breaks(breaks_, "PiecewisePolynomial: breaks");
  if (coeffs_.size() + 1 != breaks_.size())
    throw std::invalid_argument("PiecewisePolynomial: one coefficient block per piece (breaks − 1 of them)");
  for (const Coeffs& c : coeffs_)
    if (c.cols() < 1 || !c.allFinite())
      throw std::invalid_argument("PiecewisePolynomial: coefficient blocks must be 3 × (degree + 1), finite");
}

CurveJet PiecewisePolynomial::jet(double t) const noexcept {
  // the piece whose interval holds t (the end pieces extended)
  const auto it = std::upper_bound(breaks_.begin() + 1, breaks_.end() - 1, t);
  const std::size_t k = static_cast<std::size_t>(it - breaks_.begin()) - 1;
  const Coeffs& c = coeffs_[k];
  const double s = t - breaks_[k];
  // Horner for p and its derivatives: p^(r)(s) = Σ_{i ≥ r} i!/(i − r)! c_i s^{i − r}
  CurveJet j{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  Vec3* out[5] = {&j.p, &j.d1, &j.d2, &j.d3, &j.d4};
  const int n = static_cast<int>(c.cols());
  for (int r = 0; r < 5; ++r)
    for (int i = n - 1; i >= r; --i) {
      double f = 1.0;
      for (int m = 0; m < r; ++m) f *= i - m;
      *out[r] = *out[r] * s + f * c.col(i);
    }
  return j;
}

PiecewisePolynomial cubic_spline(const std::vector<double>& t, const std::vector<Vec3>& points, SplineEnd end,
                                 const Vec3& d_begin, const Vec3& d_end) {
  const std::size_t m = points.size();
  if (m < 2 || t.size() != m) throw std::invalid_argument("cubic_spline: at least 2 points, one parameter per point");
  check_breaks(t, "cubic_spline: parameters");
  for (const Vec3& p : points)
    if (!p.allFinite()) throw std::invalid_argument("cubic_spline: points must be finite");
  if (end == SplineEnd::Clamped && !(d_begin.allFinite() && d_end.allFinite()))
    throw std::invalid_argument("cubic_spline: end tangents must be finite");
  // second derivatives M_i at the knots: h_{i−1} M_{i−1} + 2 (h_{i−1} + h_i) M_i + h_i M_{i+1} =
  // 6 (Δ_i − Δ_{i−1}), Δ_i = (p_{i+1} − p_i) / h_i; natural: M_0 = M_{m−1} = 0; clamped:
  // 2 h_0 M_0 + h_0 M_1 = 6 (Δ_0 − ṗ_0) and h M_{m−2} + 2 h M_{m−1} = 6 (ṗ_end − Δ_{m−2})
  std::vector<double> h(m - 1), a(m, 0.0), b(m, 1.0), c(m, 0.0);
  std::vector<Vec3> delta(m - 1), rhs(m, Vec3::Zero());
  for (std::size_t i = 0; i + 1 < m; ++i) h[i] = t[i + 1] - t[i], delta[i] = (points[i + 1] - points[i]) / h[i];
  for (std::size_t i = 1; i + 1 < m; ++i) {
    a[i] = h[i - 1], b[i] = 2.0 * (h[i - 1] + h[i]), c[i] = h[i];
    rhs[i] = 6.0 * (delta[i] - delta[i - 1]);
  }
  if (end == SplineEnd::Clamped) {
    b[0] = 2.0 * h[0], c[0] = h[0], rhs[0] = 6.0 * (delta[0] - d_begin);
    a[m - 1] = h[m - 2], b[m - 1] = 2.0 * h[m - 2], rhs[m - 1] = 6.0 * (d_end - delta[m - 2]);
  }
  for (std::size_t i = 1; i < m; ++i) {  // Thomas: forward elimination, then back substitution
    const double w = a[i] / b[i - 1];
    b[i] -= w * c[i - 1], rhs[i] -= w * rhs[i - 1];
  }
  std::vector<Vec3> M(m);
  M[m - 1] = rhs[m - 1] / b[m - 1];
  for (std::size_t i = m - 1; i-- > 0;) M[i] = (rhs[i] - c[i] * M[i + 1]) / b[i];
  std::vector<PiecewisePolynomial::Coeffs> coeffs;
  for (std::size_t i = 0; i + 1 < m; ++i) {
    PiecewisePolynomial::Coeffs k(3, 4);
    k.col(0) = points[i];
    k.col(1) = delta[i] - h[i] * (2.0 * M[i] + M[i + 1]) / 6.0;
    k.col(2) = M[i] / 2.0;
    k.col(3) = (M[i + 1] - M[i]) / (6.0 * h[i]);
    coeffs.push_back(k);
  }
  return PiecewisePolynomial(t, std::move(coeffs));
}

Helix::Helix(double radius, double pitch, double t_begin, double t_end, const Mat4& frame)
    : r_(radius), h_(pitch), t0_(t_begin), t1_(t_end), frame_(frame) {
  if (!frame.allFinite() || !lie::is_rigid(frame)) throw std::invalid_argument("Helix: the frame must be a rigid transform");
  if (!(radius > 0.0) || !std::isfinite(radius)) throw std::invalid_argument("Helix: the radius must be positive and finite");
  if (!std::isfinite(pitch)) throw std::invalid_argument("Helix: the pitch must be finite");
  if (!(t_begin < t_end) || !std::isfinite(t_begin) || !std::isfinite(t_end))
    throw std::invalid_argument("Helix: t_begin < t_end, finite");
}

CurveJet Helix::jet(double t) const noexcept {
  const double c = std::cos(t), s = std::sin(t);
  const Mat3 R = frame_.topLeftCorner<3, 3>();
  return {R * Vec3(r_ * c, r_ * s, h_ * t) + frame_.topRightCorner<3, 1>(), R * Vec3(-r_ * s, r_ * c, h_),
          R * Vec3(-r_ * c, -r_ * s, 0.0), R * Vec3(r_ * s, -r_ * c, 0.0), R * Vec3(r_ * c, r_ * s, 0.0)};
}

}  // namespace screwkit::motion
