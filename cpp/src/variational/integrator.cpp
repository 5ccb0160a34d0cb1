#include "screwkit/variational/integrator.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "../format.hpp"

namespace screwkit::variational {

namespace {

constexpr int kMaxStageUnknowns = 3 * kMaxDof;
// The Lobatto stage system (n·s unknowns, up to 72) lives on the heap, one allocation per step: on
// the stack it would take ~80 KB of the frame (threads with small stacks).
constexpr double kRounding = 16.0 * 2.220446049250313e-16;  // a Newton update this small (relative) is rounding
using StageVector = Eigen::VectorXd;
using StageMatrix = Eigen::MatrixXd;

}  // namespace

JointTorques::JointTorques(int n, const Eigen::VectorXd& damping) : n_(n), b_(damping) {
  if (n < 1 || n > kMaxDof) throw std::invalid_argument("JointTorques: 1 <= n <= " + std::to_string(kMaxDof));
  if (b_.size() == 0) b_ = Eigen::VectorXd::Zero(n);
  if (b_.size() != n || !b_.allFinite() || (b_.array() < 0.0).any())
    throw std::invalid_argument("JointTorques: damping must be n finite values >= 0");
}

void JointTorques::eval(const Eigen::Ref<const Eigen::VectorXd>&, const Eigen::Ref<const Eigen::VectorXd>& v,
                        const double* u, JointVector& f, JointMatrix* f_q, JointMatrix* f_v, ControlMatrix* f_u) const {
  f.resize(n_);
  for (int i = 0; i < n_; ++i) f[i] = (u ? u[i] : 0.0) - b_[i] * v[i];
  if (f_q) f_q->setZero(n_, n_);
  if (f_v) *f_v = JointMatrix((-b_).asDiagonal());
  if (f_u) *f_u = ControlMatrix::Identity(n_, n_);
}

void PolarThrust::eval(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>&,
                       const double* u, JointVector& f, JointMatrix* f_q, JointMatrix* f_v, ControlMatrix* f_u) const {
  const double uu = u ? u[0] : 0.0;
  f.resize(2);
  f << 0.0, q[0] * uu;
  if (f_q) *f_q = JointMatrix::Zero(2, 2), (*f_q)(1, 0) = uu;
  if (f_v) f_v->setZero(2, 2);
  if (f_u) *f_u = ControlMatrix::Zero(2, 1), (*f_u)(1, 0) = q[0];
}

VariationalIntegrator::VariationalIntegrator(const Lagrangian& lagrangian, double h, Scheme scheme, const Force* force,
                                             NewtonOptions options)
    : L_(lagrangian), force_(force), h_(h), scheme_(scheme), opt_(options) {
  if (!(h > 0.0 && std::isfinite(h))) throw std::invalid_argument("VariationalIntegrator: h must be finite and > 0");
  if (force && force->dof() != lagrangian.dof())
    throw std::invalid_argument("VariationalIntegrator: the force has " + std::to_string(force->dof()) +
                                " coordinates, the Lagrangian " + std::to_string(lagrangian.dof()));
  if (!(options.tol > 0.0 && options.tol < 1.0) || options.max_iterations < 1)
    throw std::invalid_argument("VariationalIntegrator: Newton tol in (0, 1) and max_iterations >= 1");
  switch (scheme) {
    case Scheme::Midpoint: nodes_ = {0.5}, weights_ = {1.0}; break;
    case Scheme::Trapezoid: nodes_ = {0.0, 1.0}, weights_ = {0.5, 0.5}; break;
    case Scheme::Lobatto2:
      s_ = 2, nodes_ = {0.0, 1.0}, weights_ = {0.5, 0.5};
      a_[1][0] = a_[1][1] = 0.5;                 // IIIA
      abar_[0][0] = abar_[1][0] = 0.5;           // IIIB
      break;
    case Scheme::Lobatto3: {
      s_ = 3, nodes_ = {0.0, 0.5, 1.0}, weights_ = {1.0 / 6, 2.0 / 3, 1.0 / 6};
      const double A[3][3] = {{0, 0, 0}, {5.0 / 24, 1.0 / 3, -1.0 / 24}, {1.0 / 6, 2.0 / 3, 1.0 / 6}};
      const double B[3][3] = {{1.0 / 6, -1.0 / 6, 0}, {1.0 / 6, 1.0 / 3, 0}, {1.0 / 6, 5.0 / 6, 0}};
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) a_[i][j] = A[i][j], abar_[i][j] = B[i][j];
      break;
    }
  }
  if (s_ * lagrangian.dof() > kMaxStageUnknowns) throw std::invalid_argument("VariationalIntegrator: too many stage unknowns");
}

void VariationalIntegrator::force(const JointVector& q, const JointVector& v, const double* u, JointVector& f,
                                  JointMatrix* fq, JointMatrix* fv) const {
  const int n = dof();
  if (!force_) {
    f.setZero(n);
    if (fq) fq->setZero(n, n);
    if (fv) fv->setZero(n, n);
    return;
  }
  force_->eval(q, v, u, f, fq, fv, nullptr);
}

int VariationalIntegrator::step(const Eigen::Ref<const Eigen::VectorXd>& q0, const Eigen::Ref<const Eigen::VectorXd>& p0,
                                const double* u, JointVector& q1, JointVector& p1, long index,
                                const JointVector* v_guess) const {
  const int n = dof();
  if (q0.size() != n || p0.size() != n)
    throw std::invalid_argument("VariationalIntegrator: q and p must have " + std::to_string(n) + " entries");
  if (!q0.allFinite() || !p0.allFinite())
    throw std::invalid_argument("VariationalIntegrator: q and p must be finite (step " + std::to_string(index) + ")");
  const JointVector v0 = v_guess ? *v_guess : L_.velocity(q0, p0);
  return s_ ? step_prk(q0, p0, u, q1, p1, index, v0) : step_dl(q0, p0, u, q1, p1, index, v0);
}

// Newton's method with the analytic Jacobian, evaluated at the first iterate and refreshed only
// when the residual falls by less than 4× per iteration (the Jacobian changes little over one step:
// the residual then still falls ~100× per iteration at a fraction of the cost).
//
// Midpoint and trapezoid from their discrete Lagrangians: Newton on q1 for p0 + D₁L_d + f⁻ = 0,
// then p1 = D₂L_d + f⁺, computed as p0 + (D₁L_d + D₂L_d) + f⁻ + f⁺ (equal at the solution): the
// change of p is then the exact discrete impulse, so the momentum of a cyclic coordinate changes by
// its summed discrete force (eq. 1.13) to rounding, whatever Newton's tolerance.
int VariationalIntegrator::step_dl(const Eigen::Ref<const Eigen::VectorXd>& q0, const Eigen::Ref<const Eigen::VectorXd>& p0,
                                   const double* u, JointVector& q1, JointVector& p1, long index, const JointVector& v0) const {
  const int n = dof(), m = controls();
  const double h = h_;
  const bool mid = scheme_ == Scheme::Midpoint;
  JointVector x = q0 + h * v0;  // q1
  LagrangianJet J0, J1;
  JointVector f0, f1, r;
  JointMatrix fq, fv;
  Eigen::PartialPivLU<JointMatrix> lu(n);
  const double* u1 = (u && !mid) ? u + m : nullptr;
  const double p_scale = p0.cwiseAbs().maxCoeff();
  bool at_rounding = false;  // the last update was at the rounding level of q1: r cannot get smaller
  bool jacobian = true;      // evaluate the Jacobian at this iterate
  double r_prev = INFINITY;
  for (int it = 0; it < opt_.max_iterations; ++it) {
    const JointVector v = (x - q0) / h;
    double scale = p_scale;
    if (mid) {
      const JointVector qm = 0.5 * (q0 + x);
      L_.eval(qm, v, J0, jacobian);
      force(qm, v, u, f0, jacobian ? &fq : nullptr, jacobian ? &fv : nullptr);
      r = p0 + 0.5 * h * (J0.Lq + f0) - J0.Lv;
      scale = std::max({scale, J0.Lv.cwiseAbs().maxCoeff(), 0.5 * h * J0.Lq.cwiseAbs().maxCoeff()});
    } else {
      L_.eval(q0, v, J0, jacobian);
      L_.eval(x, v, J1, jacobian);
      force(q0, v, u, f0, nullptr, jacobian ? &fv : nullptr);
      r = p0 + 0.5 * h * (J0.Lq + f0) - 0.5 * (J0.Lv + J1.Lv);
      scale = std::max({scale, J0.Lv.cwiseAbs().maxCoeff(), J1.Lv.cwiseAbs().maxCoeff(), 0.5 * h * J0.Lq.cwiseAbs().maxCoeff()});
    }
    const double rn = r.cwiseAbs().maxCoeff();
    if (!std::isfinite(rn) || !std::isfinite(scale)) break;
    if ((rn <= opt_.tol * scale && it > 0) || at_rounding) {
      q1 = x;
      if (mid) {
        p1 = p0 + h * (J0.Lq + f0);
      } else {
        force(x, v, u1, f1, nullptr, nullptr);
        p1 = p0 + 0.5 * h * (J0.Lq + f0 + J1.Lq + f1);
      }
      if (!q1.allFinite() || !p1.allFinite()) break;
      return it;
    }
    if (!jacobian && rn > 0.25 * r_prev) {  // slow: refresh the Jacobian at this iterate
      jacobian = true;
      continue;
    }
    if (jacobian) {
      if (mid) lu.compute(0.25 * h * (J0.Lqq + fq) + 0.5 * (J0.Lqv - J0.Lqv.transpose() + fv) - J0.Lvv / h);
      else lu.compute(0.5 * (J0.Lqv + fv) - (J0.Lvv + J1.Lvv) / (2.0 * h) - 0.5 * J1.Lqv.transpose());
      jacobian = false;
    }
    r_prev = rn;
    const JointVector dx = lu.solve(r);
    x -= dx;
    if (!x.allFinite()) break;
    at_rounding = dx.cwiseAbs().maxCoeff() <= kRounding * std::max(x.cwiseAbs().maxCoeff(), (x - q0).cwiseAbs().maxCoeff());
  }
  throw std::domain_error("VariationalIntegrator: Newton did not converge in step " + std::to_string(index) +
                          " (h = " + detail::num(h) + "; a smaller step, or a singular mass matrix?)");
}

// Lobatto IIIA–IIIB: unknown stage velocities V_i, Q_i = q0 + h Σ a_ij V_j, and
// R_i = L_v(Q_i, V_i) − p0 − h Σ ā_ij (L_q + f)(Q_j, V_j) = 0; q1 = q0 + h Σ b_j V_j,
// p1 = p0 + h Σ b_j (L_q + f)(Q_j, V_j).
int VariationalIntegrator::step_prk(const Eigen::Ref<const Eigen::VectorXd>& q0, const Eigen::Ref<const Eigen::VectorXd>& p0,
                                    const double* u, JointVector& q1, JointVector& p1, long index, const JointVector& v0) const {
  const int n = dof(), m = controls(), s = s_;
  const double h = h_;
  JointVector V[3], Q[3], F[3], G[3];  // G = L_q + f
  LagrangianJet J[3];
  JointMatrix fq[3], fv[3];
  for (int i = 0; i < s; ++i) V[i] = v0;
  StageVector R(n * s);
  StageMatrix D(n * s, n * s);
  Eigen::PartialPivLU<StageMatrix> lu(n * s);
  const double p_scale = p0.cwiseAbs().maxCoeff();
  bool at_rounding = false, jacobian = true;
  double r_prev = INFINITY;
  for (int it = 0; it < opt_.max_iterations; ++it) {
    double scale = p_scale;
    for (int i = 0; i < s; ++i) {
      Q[i] = q0;
      for (int j = 0; j < s; ++j)
        if (a_[i][j] != 0.0) Q[i] += h * a_[i][j] * V[j];
      L_.eval(Q[i], V[i], J[i], jacobian);
      force(Q[i], V[i], u ? u + i * m : nullptr, F[i], jacobian ? &fq[i] : nullptr, jacobian ? &fv[i] : nullptr);
      G[i] = J[i].Lq + F[i];
      scale = std::max({scale, J[i].Lv.cwiseAbs().maxCoeff(), h * G[i].cwiseAbs().maxCoeff()});
    }
    for (int i = 0; i < s; ++i) {
      JointVector Ri = J[i].Lv - p0;
      for (int j = 0; j < s; ++j) Ri -= h * abar_[i][j] * G[j];
      R.segment(i * n, n) = Ri;
    }
    const double rn = R.cwiseAbs().maxCoeff();
    if (!std::isfinite(rn) || !std::isfinite(scale)) break;
    if ((rn <= opt_.tol * scale && it > 0) || at_rounding) {
      q1 = q0, p1 = p0;
      for (int j = 0; j < s; ++j) q1 += h * weights_[j] * V[j], p1 += h * weights_[j] * G[j];
      if (!q1.allFinite() || !p1.allFinite()) break;
      return it;
    }
    if (!jacobian && rn > 0.25 * r_prev) {
      jacobian = true;
      continue;
    }
    if (jacobian) {
      for (int i = 0; i < s; ++i)
        for (int k = 0; k < s; ++k) {
          JointMatrix B = h * a_[i][k] * J[i].Lqv.transpose();
          if (i == k) B += J[i].Lvv;
          for (int j = 0; j < s; ++j) {
            if (abar_[i][j] == 0.0) continue;
            JointMatrix dG = h * a_[j][k] * (J[j].Lqq + fq[j]);
            if (j == k) dG += J[j].Lqv + fv[j];
            B -= h * abar_[i][j] * dG;
          }
          D.block(i * n, k * n, n, n) = B;
        }
      lu.compute(D);
      jacobian = false;
    }
    r_prev = rn;
    const StageVector dV = lu.solve(R);
    double v_size = q0.cwiseAbs().maxCoeff() / h;  // what moves Q is known to the rounding of q over h
    for (int i = 0; i < s; ++i) V[i] -= dV.segment(i * n, n), v_size = std::max(v_size, V[i].cwiseAbs().maxCoeff());
    if (!dV.allFinite()) break;
    at_rounding = dV.cwiseAbs().maxCoeff() <= kRounding * v_size;
  }
  throw std::domain_error("VariationalIntegrator: Newton did not converge in step " + std::to_string(index) +
                          " (h = " + detail::num(h) + "; a smaller step, or a singular mass matrix?)");
}

void VariationalIntegrator::legendre(const Eigen::Ref<const Eigen::VectorXd>& q0, const Eigen::Ref<const Eigen::VectorXd>& q1,
                                     const double* u, JointVector& p_minus, JointVector& p_plus) const {
  LegendreDerivatives d;
  legendre_derivatives(q0, q1, u, d);
  p_minus = d.p_minus, p_plus = d.p_plus;
}

void VariationalIntegrator::legendre_derivatives(const Eigen::Ref<const Eigen::VectorXd>& q0,
                                                 const Eigen::Ref<const Eigen::VectorXd>& q1, const double* u,
                                                 LegendreDerivatives& d, double step) const {
  const int n = dof(), m = controls();
  if (s_) throw std::invalid_argument("legendre_derivatives: the Lobatto schemes' discrete Lagrangians are implicit (midpoint, trapezoid)");
  if (q0.size() != n || q1.size() != n) throw std::invalid_argument("legendre_derivatives: q0 and q1 must have " + std::to_string(n) + " entries");
  if (step < 0.0 || !std::isfinite(step)) throw std::invalid_argument("legendre_derivatives: the step must be finite and > 0");
  const double h = step > 0.0 ? step : h_, ih = 1.0 / h;
  const JointVector a = q0, b = q1, v = (b - a) * ih, dv_dh = -ih * v;
  LagrangianJet J0, J1;
  JointVector f0, f1;
  JointMatrix fq0, fv0, fq1, fv1;
  ControlMatrix fu0, fu1;
  auto forces = [&](const JointVector& q, const double* uu, JointVector& f, JointMatrix& fq, JointMatrix& fv, ControlMatrix& fu) {
    if (force_) {
      force_->eval(q, v, uu, f, &fq, &fv, &fu);
    } else {
      f.setZero(n), fq.setZero(n, n), fv.setZero(n, n), fu.resize(n, 0);
    }
  };
  if (scheme_ == Scheme::Midpoint) {
    // p∓ = L_v ∓ (h/2) G, G = L_q + f, at (q̄, v): ∂q̄/∂q0 = ∂q̄/∂q1 = ½, ∂v/∂q0 = −1/h, ∂v/∂q1 = 1/h, ∂v/∂h = −v/h
    const JointVector qm = 0.5 * (a + b);
    L_.eval(qm, v, J0, true);
    forces(qm, u, f0, fq0, fv0, fu0);
    const JointMatrix Lvq = J0.Lqv.transpose();
    const JointMatrix dLv0 = 0.5 * Lvq - ih * J0.Lvv, dLv1 = 0.5 * Lvq + ih * J0.Lvv;
    const JointMatrix dG0 = 0.5 * (J0.Lqq + fq0) - ih * (J0.Lqv + fv0), dG1 = 0.5 * (J0.Lqq + fq0) + ih * (J0.Lqv + fv0);
    d.dpm_dq0 = dLv0 - 0.5 * h * dG0, d.dpm_dq1 = dLv1 - 0.5 * h * dG1;
    d.dpp_dq0 = dLv0 + 0.5 * h * dG0, d.dpp_dq1 = dLv1 + 0.5 * h * dG1;
    d.dpm_du = -0.5 * h * fu0;
    d.dpp_du = 0.5 * h * fu0;
    const JointVector G = J0.Lq + f0, dLv_dh = J0.Lvv * dv_dh, dG_dh = (J0.Lqv + fv0) * dv_dh;
    d.p_minus = J0.Lv - 0.5 * h * G, d.p_plus = J0.Lv + 0.5 * h * G;
    d.dpm_dh = dLv_dh - 0.5 * G - 0.5 * h * dG_dh, d.dpp_dh = dLv_dh + 0.5 * G + 0.5 * h * dG_dh;
    return;
  }
  // trapezoid: p⁻ = ½ (L_v(q0) + L_v(q1)) − (h/2) G0, p⁺ = ½ (…) + (h/2) G1, G_i = (L_q + f)(q_i), all at v
  L_.eval(a, v, J0, true);
  L_.eval(b, v, J1, true);
  forces(a, u, f0, fq0, fv0, fu0);
  forces(b, u ? u + m : nullptr, f1, fq1, fv1, fu1);
  const JointMatrix dLv_dq0 = 0.5 * (J0.Lqv.transpose() - ih * J0.Lvv - ih * J1.Lvv);
  const JointMatrix dLv_dq1 = 0.5 * (ih * J0.Lvv + J1.Lqv.transpose() + ih * J1.Lvv);
  const JointMatrix dG0_dq0 = J0.Lqq + fq0 - ih * (J0.Lqv + fv0), dG0_dq1 = ih * (J0.Lqv + fv0);
  const JointMatrix dG1_dq0 = -ih * (J1.Lqv + fv1), dG1_dq1 = J1.Lqq + fq1 + ih * (J1.Lqv + fv1);
  d.dpm_dq0 = dLv_dq0 - 0.5 * h * dG0_dq0, d.dpm_dq1 = dLv_dq1 - 0.5 * h * dG0_dq1;
  d.dpp_dq0 = dLv_dq0 + 0.5 * h * dG1_dq0, d.dpp_dq1 = dLv_dq1 + 0.5 * h * dG1_dq1;
  d.dpm_du.setZero(n, 2 * m);
  d.dpp_du.setZero(n, 2 * m);
  if (m) d.dpm_du.leftCols(m) = -0.5 * h * fu0, d.dpp_du.rightCols(m) = 0.5 * h * fu1;
  const JointVector Lv = 0.5 * (J0.Lv + J1.Lv), G0 = J0.Lq + f0, G1 = J1.Lq + f1;
  const JointVector dLv_dh = 0.5 * (J0.Lvv + J1.Lvv) * dv_dh;
  d.p_minus = Lv - 0.5 * h * G0, d.p_plus = Lv + 0.5 * h * G1;
  d.dpm_dh = dLv_dh - 0.5 * G0 - 0.5 * h * (J0.Lqv + fv0) * dv_dh;
  d.dpp_dh = dLv_dh + 0.5 * G1 + 0.5 * h * (J1.Lqv + fv1) * dv_dh;
}

long VariationalIntegrator::simulate(const Eigen::Ref<const Eigen::VectorXd>& q0, const Eigen::Ref<const Eigen::VectorXd>& p0,
                                     long N, const double* u, double* Q, double* P, long every) const {
  const int n = dof();
  if (N < 0) throw std::invalid_argument("simulate: N must be >= 0");
  if (every < 1) throw std::invalid_argument("simulate: every must be >= 1");
  if (q0.size() != n || p0.size() != n)
    throw std::invalid_argument("simulate: q0 and p0 must have " + std::to_string(n) + " entries");
  if (!q0.allFinite() || !p0.allFinite()) throw std::invalid_argument("simulate: q0 and p0 must be finite");
  JointVector q = q0, p = p0, q1, p1;
  for (int i = 0; i < n; ++i) Q[i] = q[i], P[i] = p[i];
  JointVector v = L_.velocity(q0, p0);
  const long per_step = static_cast<long>(samples()) * controls();
  long iterations = 0;
  for (long k = 0; k < N; ++k) {
    try {
      iterations += step(q, p, u ? u + k * per_step : nullptr, q1, p1, k, &v);
    } catch (const std::domain_error& e) {  // an evaluation error (e.g. a radius ≤ 0) gets the step index
      const std::string what = e.what();
      if (what.find("step ") != std::string::npos) throw;
      throw std::domain_error(what + " (in step " + std::to_string(k) + ")");
    }
    v = (q1 - q) / h_;  // the step's mean velocity starts the next Newton
    q = q1, p = p1;
    if ((k + 1) % every == 0)
      for (int i = 0; i < n; ++i) Q[(k + 1) / every * n + i] = q[i], P[(k + 1) / every * n + i] = p[i];
  }
  return iterations;
}

}  // namespace screwkit::variational
