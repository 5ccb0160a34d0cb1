#include "screwkit/variational/lagrangian.hpp"

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>
#include <string>

#include "screwkit/lie/se3.hpp"

namespace screwkit::variational {

using dynamics::BodyInertia;

JointVector Lagrangian::momentum(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v) const {
  LagrangianJet j;
  eval(q, v, j, false);
  return j.Lv;
}

JointVector Lagrangian::velocity(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& p) const {
  const int n = dof();
  JointVector v = JointVector::Zero(n);
  LagrangianJet j;
  for (int it = 0; it < 50; ++it) {
    eval(q, v, j, true);
    const JointVector r = j.Lv - p;
    if (r.cwiseAbs().maxCoeff() <= 1e-14 * (1.0 + p.cwiseAbs().maxCoeff()) && it > 0) return v;
    const Eigen::PartialPivLU<JointMatrix> lu(j.Lvv);
    const JointVector dv = lu.solve(r);
    v -= dv;
    if (dv.cwiseAbs().maxCoeff() <= 1e-14 * (1.0 + v.cwiseAbs().maxCoeff())) return v;
  }
  throw std::domain_error("Lagrangian::velocity: no v with dL/dv = p (L_vv singular?)");
}

double Lagrangian::energy(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v) const {
  LagrangianJet j;
  eval(q, v, j, false);
  return j.Lv.dot(v) - j.L;
}

double Lagrangian::hamiltonian(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& p) const {
  return energy(q, velocity(q, p));
}

namespace {

void check_qv(int n, const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v) {
  if (q.size() != n || v.size() != n)
    throw std::invalid_argument("Lagrangian: q and v must have " + std::to_string(n) + " entries");
}

void resize(LagrangianJet& out, int n, bool second) {
  out.Lq.resize(n), out.Lv.resize(n);
  if (second) out.Lqq.resize(n, n), out.Lqv.resize(n, n), out.Lvv.resize(n, n);
}

}  // namespace

void ChainLagrangian::eval(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                           LagrangianJet& out, bool second) const {
  const int n = dof();
  check_qv(n, q, v);
  const dynamics::KinematicState st = dyn_.state(q);
  const Vec3 g = dyn_.gravity();
  const Eigen::VectorXd& arm = dyn_.chain().armature();
  resize(out, n, second);
  Twist V[kMaxDof], b[kMaxDof];
  Wrench P[kMaxDof];
  BodyInertia C[kMaxDof];
  double M[kMaxDof];
  Vec3 H[kMaxDof];  // composite mass and first moment of links ≥ k
  Twist Vl = Twist::Zero();
  for (int l = 0; l < n; ++l) V[l] = (Vl += v[l] * st.S.col(l));
  Wrench Pacc = Wrench::Zero();
  BodyInertia Cacc = BodyInertia::zero();
  double T = 0.0;
  for (int l = n - 1; l >= 0; --l) {
    const Wrench NV = st.links[l] * V[l];
    T += 0.5 * V[l].dot(NV) + 0.5 * arm[l] * v[l] * v[l];
    P[l] = (Pacc += NV);
    C[l] = (Cacc += st.links[l]);
    M[l] = C[l].m, H[l] = C[l].h;
  }
  double Vpot = 0.0;
  for (int l = 0; l < n; ++l) Vpot -= g.dot(st.links[l].h);
  out.L = T - Vpot;
  for (int k = 0; k < n; ++k) {
    const Twist s = st.S.col(k);
    b[k] = lie::bracket(s, V[k]);
    const Vec3 w = s.head<3>(), u = s.tail<3>();
    // ∂T/∂q_k = −P_k · b_k; ∂V/∂q_k = −g · (ω_k × H_k + M_k v_k)
    out.Lq[k] = -P[k].dot(b[k]) + g.dot(w.cross(H[k]) + M[k] * u);
    out.Lv[k] = s.dot(P[k]) + arm[k] * v[k];
  }
  if (!second) return;
  out.Lvv = dyn_.mass_matrix(st);
  for (int k = 0; k < n; ++k) {
    const Twist sk = st.S.col(k);
    for (int j = 0; j < n; ++j) {
      const Twist sj = st.S.col(j);
      double val = -(C[std::max(k, j)] * sj).dot(b[k]);
      if (j <= k) val += P[k].dot(lie::bracket(sj, sk));
      out.Lqv(k, j) = val;
    }
  }
  for (int L = 0; L < n; ++L) {
    const Twist sL = st.S.col(L);
    const Vec3 wL = sL.head<3>();
    for (int E = 0; E <= L; ++E) {
      const Twist sE = st.S.col(E);
      const Vec3 wE = sE.head<3>(), uE = sE.tail<3>();
      const double Tqq = b[L].dot(C[L] * b[E]) + P[L].dot(lie::bracket(sL, b[E]));
      // ∂²V/∂q_L∂q_E (E ≤ L): −[E < L] [s_E, s_L] · G_L − ω_L · ((ω_E × H_L + M_L v_E) × g),
      // G_L = [H_L × g; M_L g] the gravity wrench of links ≥ L
      double Vqq = -wL.dot((wE.cross(H[L]) + M[L] * uE).cross(g));
      if (E < L) {
        Wrench G;
        G.head<3>() = H[L].cross(g);
        G.tail<3>() = M[L] * g;
        Vqq -= lie::bracket(sE, sL).dot(G);
      }
      out.Lqq(L, E) = out.Lqq(E, L) = Tqq - Vqq;
    }
  }
}

HarmonicOscillator::HarmonicOscillator(double mass, double stiffness, int n) : m_(mass), k_(stiffness), n_(n) {
  if (!(mass > 0.0 && std::isfinite(mass) && std::isfinite(stiffness) && n >= 1 && n <= kMaxDof))
    throw std::invalid_argument("HarmonicOscillator: mass > 0, finite stiffness, 1 <= n <= " + std::to_string(kMaxDof));
}

void HarmonicOscillator::eval(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                              LagrangianJet& out, bool second) const {
  check_qv(n_, q, v);
  resize(out, n_, second);
  out.L = 0.5 * m_ * v.squaredNorm() - 0.5 * k_ * q.squaredNorm();
  out.Lq = -k_ * q;
  out.Lv = m_ * v;
  if (!second) return;
  out.Lqq = -k_ * JointMatrix::Identity(n_, n_);
  out.Lqv.setZero(n_, n_);
  out.Lvv = m_ * JointMatrix::Identity(n_, n_);
}

Pendulum::Pendulum(double mass, double length, double gravity) : m_(mass), l_(length), g_(gravity) {
  if (!(mass > 0.0 && length > 0.0 && std::isfinite(mass) && std::isfinite(length) && std::isfinite(gravity)))
    throw std::invalid_argument("Pendulum: mass > 0, length > 0, finite gravity");
}

void Pendulum::eval(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                    LagrangianJet& out, bool second) const {
  check_qv(1, q, v);
  resize(out, 1, second);
  const double I = m_ * l_ * l_, c = std::cos(q[0]), s = std::sin(q[0]);
  out.L = 0.5 * I * v[0] * v[0] + m_ * g_ * l_ * c;
  out.Lq[0] = -m_ * g_ * l_ * s;
  out.Lv[0] = I * v[0];
  if (!second) return;
  out.Lqq(0, 0) = -m_ * g_ * l_ * c;
  out.Lqv(0, 0) = 0.0;
  out.Lvv(0, 0) = I;
}

DoublePendulum::DoublePendulum(double m1, double m2, double l1, double l2, double gravity)
    : m1_(m1), m2_(m2), l1_(l1), l2_(l2), g_(gravity) {
  if (!(m1 > 0.0 && m2 > 0.0 && l1 > 0.0 && l2 > 0.0 && std::isfinite(m1 + m2 + l1 + l2 + gravity)))
    throw std::invalid_argument("DoublePendulum: positive masses and lengths, finite gravity");
}

void DoublePendulum::eval(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                          LagrangianJet& out, bool second) const {
  check_qv(2, q, v);
  resize(out, 2, second);
  const double a = (m1_ + m2_) * l1_ * l1_, b = m2_ * l2_ * l2_, c = m2_ * l1_ * l2_;
  const double d = q[0] - q[1], cd = std::cos(d), sd = std::sin(d);
  const double g1 = (m1_ + m2_) * g_ * l1_, g2 = m2_ * g_ * l2_;
  const double vv = v[0] * v[1];
  out.L = 0.5 * a * v[0] * v[0] + 0.5 * b * v[1] * v[1] + c * vv * cd + g1 * std::cos(q[0]) + g2 * std::cos(q[1]);
  out.Lq[0] = -c * vv * sd - g1 * std::sin(q[0]);
  out.Lq[1] = c * vv * sd - g2 * std::sin(q[1]);
  out.Lv[0] = a * v[0] + c * v[1] * cd;
  out.Lv[1] = b * v[1] + c * v[0] * cd;
  if (!second) return;
  out.Lqq << -c * vv * cd - g1 * std::cos(q[0]), c * vv * cd, c * vv * cd, -c * vv * cd - g2 * std::cos(q[1]);
  // ∂²L/∂q_i∂v_j
  out.Lqv << -c * v[1] * sd, -c * v[0] * sd, c * v[1] * sd, c * v[0] * sd;
  out.Lvv << a, c * cd, c * cd, b;
}

KeplerPolar::KeplerPolar(double mass, double gm) : m_(mass), gm_(gm) {
  if (!(mass > 0.0 && gm > 0.0 && std::isfinite(mass) && std::isfinite(gm)))
    throw std::invalid_argument("KeplerPolar: mass > 0 and gamma M > 0");
}

void KeplerPolar::eval(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                       LagrangianJet& out, bool second) const {
  check_qv(2, q, v);
  if (!(q[0] > 0.0)) throw std::domain_error("KeplerPolar: the radius must stay positive");
  resize(out, 2, second);
  const double r = q[0];
  out.L = 0.5 * m_ * (v[0] * v[0] + r * r * v[1] * v[1]) + gm_ * m_ / r;
  out.Lq[0] = m_ * r * v[1] * v[1] - gm_ * m_ / (r * r);
  out.Lq[1] = 0.0;
  out.Lv[0] = m_ * v[0];
  out.Lv[1] = m_ * r * r * v[1];
  if (!second) return;
  out.Lqq << m_ * v[1] * v[1] + 2.0 * gm_ * m_ / (r * r * r), 0.0, 0.0, 0.0;
  out.Lqv << 0.0, 2.0 * m_ * r * v[1], 0.0, 0.0;
  out.Lvv << m_, 0.0, 0.0, m_ * r * r;
}

}  // namespace screwkit::variational
