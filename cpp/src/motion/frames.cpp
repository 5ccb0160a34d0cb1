#include "screwkit/motion/frames.hpp"

#include "../format.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace screwkit::motion {

MotionSample screw_sample(const Mat3& R, const CurveJet& j, const Vec3& w, const Vec3& w_dot) noexcept {
  MotionSample out;
  out.g.setIdentity();
  out.g.topLeftCorner<3, 3>() = R;
  out.g.topRightCorner<3, 1>() = j.p;
  out.q << w, j.d1 - w.cross(j.p);
  out.q_dot << w_dot, j.d2 - w_dot.cross(j.p) - w.cross(j.d1);
  return out;
}

MotionSample FrenetMotion::sample(double t) const {
  const double t0 = curve_.t_begin(), t1 = curve_.t_end();
  if (!(t >= t0 - 1e-9 * (t1 - t0) && t <= t1 + 1e-9 * (t1 - t0)))
    throw std::invalid_argument("FrenetMotion: t = " + detail::num(t) + " is outside the curve's [" + detail::num(t0) +
                                ", " + detail::num(t1) + "]");
  const CurveJet j = curve_.jet(t);
  const Vec3 B = j.d1.cross(j.d2), dB = j.d1.cross(j.d3);  // ṗ × p̈ and its derivative
  const double v = j.d1.norm(), nB = B.norm();
  if (!(nB > 1e-9 * v * j.d2.norm()))
    throw std::invalid_argument("FrenetMotion: the Frenet frame is undefined at t = " + detail::num(t) +
                                " (curvature 0: ṗ and p̈ parallel; the Bishop frame is defined there)");
  const Vec3 tt = j.d1 / v, b = B / nB, n = b.cross(tt);
  const double kappa = nB / (v * v * v), tau = B.dot(j.d3) / (nB * nB);
  // derivatives in the parameter: v̇ = ṗ·p̈ / v, |B|˙ = B·Ḃ / |B|, τ̇ from τ = B·p⃛ / |B|²
  const double dv = j.d1.dot(j.d2) / v, dnB = B.dot(dB) / nB;
  const double dkappa = dnB / (v * v * v) - 3.0 * kappa * dv / v;
  const double dtau = (dB.dot(j.d3) + B.dot(j.d4)) / (nB * nB) - 2.0 * tau * dnB / nB;
  Mat3 R;
  R << tt, n, b;
  return screw_sample(R, j, v * tau * tt + v * kappa * b, (dv * tau + v * dtau) * tt + (dv * kappa + v * dkappa) * b);
}

namespace {

/// t, ṫ, ẗ of the unit tangent t = ṗ / v (v̇ = t·p̈, v̈ = ṫ·p̈ + t·p⃛).
void tangent_jet(const CurveJet& j, double s, Vec3& t, Vec3& dt, Vec3& ddt) {
  const double v = j.d1.norm();
  if (!(v > 0.0)) throw std::invalid_argument("BishopMotion: the curve is not regular (ṗ = 0) at t = " + detail::num(s));
  t = j.d1 / v;
  const double dv = t.dot(j.d2);
  dt = (j.d2 - dv * t) / v;
  const double ddv = dt.dot(j.d2) + t.dot(j.d3);
  ddt = (j.d3 - ddv * t - 2.0 * dv * dt) / v;
}

/// n made perpendicular to t and unit.
Vec3 transverse(const Vec3& n, const Vec3& t) { return (n - n.dot(t) * t).normalized(); }

}  // namespace

Vec3 default_normal(const Curve& curve, double t) {
  const CurveJet j = curve.jet(t);
  const Vec3 B = j.d1.cross(j.d2);
  Vec3 tt, dt, ddt;
  tangent_jet(j, t, tt, dt, ddt);
  if (B.norm() > 1e-9 * j.d1.norm() * j.d2.norm()) return B.normalized().cross(tt);
  return transverse(std::abs(tt.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY(), tt);
}

Vec3 BishopMotion::step(double s, const Vec3& n, double h) const {
  auto f = [&](double x, const Vec3& m) {
    Vec3 t, dt, ddt;
    tangent_jet(curve_.jet(x), x, t, dt, ddt);
    return Vec3(-dt.dot(m) * t);
  };
  const Vec3 k1 = f(s, n), k2 = f(s + 0.5 * h, n + 0.5 * h * k1), k3 = f(s + 0.5 * h, n + 0.5 * h * k2),
             k4 = f(s + h, n + h * k3);
  return n + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

BishopMotion::BishopMotion(const Curve& curve, const Vec3& normal0, double tol) : curve_(curve) {
  if (!normal0.allFinite()) throw std::invalid_argument("BishopMotion: the initial normal must be finite");
  if (!(tol > 0.0) || !std::isfinite(tol)) throw std::invalid_argument("BishopMotion: tol must be positive and finite");
  tol = std::max(tol, 1e-14);  // below round-off the step control cannot succeed
  const double t0 = curve.t_begin(), t1 = curve.t_end();
  if (!(t0 < t1)) throw std::invalid_argument("BishopMotion: the curve's range is empty (t_begin ≥ t_end)");
  Vec3 tt, dt, ddt;
  tangent_jet(curve.jet(t0), t0, tt, dt, ddt);
  const Vec3 n0 = normal0 - normal0.dot(tt) * tt;
  if (!(n0.norm() > 1e-9 * normal0.norm()))
    throw std::invalid_argument("BishopMotion: the initial normal is parallel to the tangent");
  knots_.push_back(t0), normals_.push_back(n0.normalized());
  double s = t0, h = (t1 - t0) / 64.0;
  Vec3 n = normals_.back();
  while (s < t1) {
    h = std::min(h, t1 - s);
    const Vec3 full = step(s, n, h), half = step(s + 0.5 * h, step(s, n, 0.5 * h), 0.5 * h);
    const double err = (full - half).norm();
    if (knots_.size() > 10'000'000) throw std::invalid_argument("BishopMotion: more than 10^7 steps (tol too small?)");
    if (err <= tol || h <= 1e-12 * (t1 - t0)) {
      s = (h == t1 - s) ? t1 : s + h;
      tangent_jet(curve.jet(s), s, tt, dt, ddt);
      n = transverse(half, tt);
      knots_.push_back(s), normals_.push_back(n);
    }
    h = std::max(h * std::clamp(0.9 * std::pow(tol / std::max(err, 1e-300), 0.2), 0.2, 2.0), 1e-12 * (t1 - t0));
  }
}

MotionSample BishopMotion::sample(double t) const {
  const double t0 = knots_.front(), t1 = knots_.back();
  if (!(t >= t0 - 1e-9 * (t1 - t0) && t <= t1 + 1e-9 * (t1 - t0)))
    throw std::invalid_argument("BishopMotion: t = " + detail::num(t) + " is outside the curve's [" +
                                detail::num(t0) + ", " + detail::num(t1) + "]");
  // from the knot before t
  const auto it = std::upper_bound(knots_.begin() + 1, knots_.end() - 1, t);
  const std::size_t k = static_cast<std::size_t>(it - knots_.begin()) - 1;
  const CurveJet j = curve_.jet(t);
  Vec3 tt, dt, ddt;
  tangent_jet(j, t, tt, dt, ddt);
  const Vec3 n1 = transverse(t == knots_[k] ? normals_[k] : step(knots_[k], normals_[k], t - knots_[k]), tt);
  Mat3 R;
  R << tt, n1, tt.cross(n1);
  return screw_sample(R, j, tt.cross(dt), tt.cross(ddt));
}

}  // namespace screwkit::motion
