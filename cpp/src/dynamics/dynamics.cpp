#include "screwkit/dynamics/dynamics.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "screwkit/lie/se3.hpp"
#include "screwkit/lie/so3.hpp"

namespace screwkit::dynamics {

Mat6 spatial_inertia(double mass, const Vec3& com, const Mat3& inertia_com) noexcept {
  const Mat3 C = lie::hat3(com);
  Mat6 N;
  N << inertia_com + mass * C * C.transpose(), mass * C, mass * C.transpose(), mass * Mat3::Identity();
  return N;
}

namespace {

// −ad(V)ᵀ P = [ω × M + v × F; ω × F]: the rate of change of a momentum P carried by the twist V.
inline Wrench coad_minus(const Twist& V, const Wrench& P) noexcept {
  const Vec3 w = V.head<3>(), v = V.tail<3>(), M = P.head<3>(), F = P.tail<3>();
  Wrench out;
  out.head<3>() = w.cross(M) + v.cross(F);
  out.tail<3>() = w.cross(F);
  return out;
}

}  // namespace

Dynamics::Dynamics(Chain chain, const Vec3& gravity) : chain_(std::move(chain)), gravity_(gravity) {
  if (!gravity_.allFinite()) throw std::invalid_argument("gravity must be a finite 3-vector (m/s^2, base frame)");
}

void Dynamics::check(const Eigen::Ref<const Eigen::VectorXd>& v, const char* what) const {
  if (v.size() != dof())
    throw std::invalid_argument(std::string(what) + " must have " + std::to_string(dof()) + " entries, got " +
                                std::to_string(v.size()));
  if (!v.allFinite()) throw std::invalid_argument(std::string(what) + " contains NaN or infinity");
}

KinematicState Dynamics::state(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  check(q, "q");
  KinematicState st;
  Mat4 poses[kMaxDof];
  st.S = chain_.jacobian_space(q, st.T_ee, poses);
  const auto& in = chain_.inertias();
  for (int l = 0; l < dof(); ++l) {
    const Mat3 R = poses[l].topLeftCorner<3, 3>();
    const Vec3 c = R * in[l].com + poses[l].topRightCorner<3, 1>();
    const double m = in[l].mass;
    BodyInertia& b = st.links[l];
    b.m = m;
    b.h = m * c;
    // I_o = R I_c Rᵀ + m (|c|² 1 − c cᵀ), symmetric: the upper triangle, then mirrored
    const Mat3 RI = R * in[l].inertia;
    const double cc = c.squaredNorm();
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i <= j; ++i) b.I(i, j) = b.I(j, i) = RI.row(i).dot(R.row(j)) + m * ((i == j ? cc : 0.0) - c[i] * c[j]);
  }
  return st;
}

JointMatrix Dynamics::mass_matrix(const KinematicState& st) const {
  const int n = dof();
  if (st.S.cols() != n) throw std::invalid_argument("mass_matrix: the state is not of this model (" + std::to_string(n) + " joints)");
  JointMatrix A(n, n);
  BodyInertia C = BodyInertia::zero();
  for (int j = n - 1; j >= 0; --j) {
    C += st.links[j];
    const Wrench F = C * Twist(st.S.col(j));
    for (int i = 0; i <= j; ++i) A(i, j) = A(j, i) = st.S.col(i).dot(F);
    A(j, j) += chain_.armature()[j];
  }
  return A;
}

JointMatrix Dynamics::mass_matrix(const Eigen::Ref<const Eigen::VectorXd>& q) const { return mass_matrix(state(q)); }

JointVector Dynamics::inverse_dynamics(const KinematicState& st, const Eigen::Ref<const Eigen::VectorXd>& qd,
                                       const Eigen::Ref<const Eigen::VectorXd>& qdd, bool with_gravity,
                                       bool with_damping) const {
  const int n = dof();
  if (st.S.cols() != n || qd.size() != n || qdd.size() != n)
    throw std::invalid_argument("inverse_dynamics: the state, qd and qdd must be of this model's " + std::to_string(n) + " joints");
  Wrench F[kMaxDof];
  Twist V = Twist::Zero(), Vd = Twist::Zero();
  if (with_gravity) Vd.tail<3>() = -gravity_;
  for (int l = 0; l < n; ++l) {
    const Twist s = st.S.col(l);
    V += qd[l] * s;
    Vd += qdd[l] * s + qd[l] * lie::bracket(V, s);
    F[l] = st.links[l] * Vd + coad_minus(V, st.links[l] * V);
  }
  JointVector tau(n);
  Wrench f = Wrench::Zero();
  for (int l = n - 1; l >= 0; --l) {
    f += F[l];
    tau[l] = st.S.col(l).dot(f) + chain_.armature()[l] * qdd[l];
    if (with_damping) tau[l] += chain_.damping()[l] * qd[l];
  }
  return tau;
}

JointVector Dynamics::inverse_dynamics(const Eigen::Ref<const Eigen::VectorXd>& q,
                                       const Eigen::Ref<const Eigen::VectorXd>& qd,
                                       const Eigen::Ref<const Eigen::VectorXd>& qdd) const {
  check(qd, "qd");
  check(qdd, "qdd");
  return inverse_dynamics(state(q), qd, qdd);
}

JointVector Dynamics::bias(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd) const {
  check(qd, "qd");
  const JointVector zero = JointVector::Zero(dof());  // an object: a Ref to an expression would copy it to the heap
  return inverse_dynamics(state(q), qd, zero, false, false);
}

JointVector Dynamics::gravity_forces(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  const KinematicState st = state(q);
  JointVector tau(dof());
  Wrench G = Wrench::Zero();  // Σ_{l≥i} gravity wrench [h_l × g; m_l g]
  for (int l = dof() - 1; l >= 0; --l) {
    G.head<3>() += st.links[l].h.cross(gravity_);
    G.tail<3>() += st.links[l].m * gravity_;
    tau[l] = st.S.col(l).dot(G);
  }
  return tau;
}

JointVector Dynamics::forward_dynamics(const Eigen::Ref<const Eigen::VectorXd>& q,
                                       const Eigen::Ref<const Eigen::VectorXd>& qd,
                                       const Eigen::Ref<const Eigen::VectorXd>& tau) const {
  check(qd, "qd");
  check(tau, "tau");
  const KinematicState st = state(q);
  const Eigen::LLT<JointMatrix> llt(mass_matrix(st));
  const auto pivots = llt.matrixLLT().diagonal().array().square();
  if (llt.info() != Eigen::Success || !(pivots.minCoeff() >= 1e-12 * pivots.maxCoeff()))
    throw std::domain_error("forward_dynamics: the mass matrix is not positive definite to working precision "
                            "(a link with no inertia about its joint axis and no armature?)");
  const JointVector zero = JointVector::Zero(dof());
  const JointVector rhs = tau - inverse_dynamics(st, qd, zero);
  return llt.solve(rhs);
}

double Dynamics::kinetic_energy(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd) const {
  check(qd, "qd");
  const KinematicState st = state(q);
  Twist V = Twist::Zero();
  double T = 0.0;
  for (int l = 0; l < dof(); ++l) {
    V += qd[l] * st.S.col(l);
    T += V.dot(st.links[l] * V) + chain_.armature()[l] * qd[l] * qd[l];
  }
  return 0.5 * T;
}

double Dynamics::potential_energy(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  const KinematicState st = state(q);
  double V = 0.0;
  for (int l = 0; l < dof(); ++l) V -= gravity_.dot(st.links[l].h);
  return V;
}

void Dynamics::mass_matrix_derivatives(const Eigen::Ref<const Eigen::VectorXd>& q, JointMatrix* dA) const {
  const KinematicState st = state(q);
  const int n = dof();
  BodyInertia C[kMaxDof];  // C[k] = Σ_{l≥k} N_l
  C[n - 1] = st.links[n - 1];
  for (int k = n - 2; k >= 0; --k) (C[k] = C[k + 1]) += st.links[k];
  for (int k = 0; k < n; ++k) dA[k].setZero(n, n);
  for (int j = 0; j < n; ++j) {
    const Twist sj = st.S.col(j);
    const Wrench Fj = C[j] * sj;
    for (int k = 0; k < n; ++k) {
      if (k <= j) {  // i ≤ k ≤ j: [s_i, s_k]ᵀ C_j s_j
        const Twist sk = st.S.col(k);
        for (int i = 0; i <= k; ++i) dA[k](i, j) = lie::bracket(Twist(st.S.col(i)), sk).dot(Fj);
      } else {  // i ≤ j < k: [s_i, s_k]ᵀ C_k s_j + s_iᵀ C_k [s_j, s_k]
        const Twist sk = st.S.col(k);
        const Wrench G = C[k] * sj, H = C[k] * lie::bracket(sj, sk);
        for (int i = 0; i <= j; ++i) {
          const Twist si = st.S.col(i);
          dA[k](i, j) = lie::bracket(si, sk).dot(G) + si.dot(H);
        }
      }
      for (int i = 0; i < j; ++i) dA[k](j, i) = dA[k](i, j);
    }
  }
}

void Dynamics::coriolis_coefficients(const Eigen::Ref<const Eigen::VectorXd>& q, JointMatrix* B) const {
  const int n = dof();
  std::vector<JointMatrix> dA(n);  // n matrices on the heap (kMaxDof of them would take 110 KB of stack)
  mass_matrix_derivatives(q, dA.data());
  for (int i = 0; i < n; ++i) {
    B[i].resize(n, n);
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) B[i](j, k) = 0.5 * (dA[k](i, j) + dA[j](i, k) - dA[i](j, k));
  }
}

}  // namespace screwkit::dynamics
