// Two controllers for a PUMA 560 built from DH parameters, as a C++ program embeds them:
//  1. kinematic: resolved rates q̇ = J_s⁻¹ K log(T_goal T⁻¹) (space twist of the pose error);
//  2. torque: Selig & Wu's path-following law (eq. 35, with gravity compensation and a pose term)
//     at 1 kHz, torques held between control ticks, driving the arm's forward dynamics along a
//     Frenet–Serret motion on a helix from a start off the path.
// Prints the results so that a test can check them against the Python API.
#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>
#include <cstdio>
#include <screwkit/screwkit.hpp>

int main() {
  using namespace screwkit;
  const double pi = 3.14159265358979323846;
  const std::vector<DHRow> puma = {
      {0.0, pi / 2, 0.0, 0.0}, {0.4318, 0.0, 0.0, 0.0}, {0.0203, -pi / 2, 0.15005, 0.0},
      {0.0, pi / 2, 0.4318, 0.0}, {0.0, -pi / 2, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0}};
  const Chain chain = Chain::from_dh(puma, DHConvention::Standard);

  Eigen::VectorXd q(6), q_goal(6);
  q << 0.1, -0.4, 0.3, 0.2, 0.5, -0.3;
  q_goal << 0.6, -0.1, 0.5, -0.4, 0.9, 0.2;
  const Mat4 T_goal = chain.fk(q_goal);

  const Jacobian J0 = chain.jacobian_space(q);
  std::printf("J0");
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) std::printf(" %.17g", J0(r, c));
  std::printf("\n");

  const double dt = 0.01, gain = 20.0;
  int steps = 0;
  for (; steps < 2000; ++steps) {
    Mat4 T;
    const Jacobian J = chain.jacobian_space(q, T);
    const Twist err = lie::log_se3(T_goal * lie::inverse_se3(T));
    if (err.norm() < 1e-12) break;
    const Eigen::Matrix<double, 6, 6> Js = J;
    q += dt * gain * Js.colPivHouseholderQr().solve(err);
  }
  const Mat4 T = chain.fk(q);
  std::printf("steps %d\nq", steps);
  for (int i = 0; i < 6; ++i) std::printf(" %.17g", q[i]);
  std::printf("\nT");
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) std::printf(" %.17g", T(r, c));
  std::printf("\n");

  // 2. The arm with link inertias (mass m_i, centre of mass 2 cm along z_i, I = 0.002 m_i 1).
  const double masses[6] = {10.0, 8.0, 4.0, 1.0, 0.5, 0.2};
  std::vector<LinkInertia> links(6);
  for (int i = 0; i < 6; ++i) {
    links[i].mass = masses[i];
    links[i].com = Vec3(0.0, 0.0, 0.02);
    links[i].inertia = 0.002 * masses[i] * Mat3::Identity();
  }
  const dynamics::Dynamics arm(chain.with_inertias(links));  // gravity (0, 0, −9.81)
  const motion::Helix helix(0.45, 0.05, 0.0, 4.0);          // about the base z axis
  const motion::FrenetMotion path(helix);
  const control::PathFollowingController law(arm, path, 20.0, 10.0);  // λ = 20/s, k_pose = 10/s

  // start: the IK branch at g(0) with the best-conditioned J_s, 0.01 rad off, at rest
  const ik::ClosedFormIK solver(chain);
  double sols[6 * ik::ClosedFormIK::kMaxBranches];
  ik::SolveOptions all;
  all.limits = false;
  const int found = solver.solve(path.sample(0.0).g, sols, ik::ClosedFormIK::kMaxBranches, all);
  double best = -1.0;
  for (int k = 0; k < found; ++k) {
    const Eigen::VectorXd qk = Eigen::Map<const Eigen::VectorXd>(sols + 6 * k, 6);
    const double sigma = Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>>(chain.jacobian_space(qk)).singularValues()[5];
    if (sigma > best) best = sigma, q = qk;
  }
  q.array() += 0.01;
  Eigen::VectorXd qd = Eigen::VectorXd::Zero(6);

  const double tick = 1e-3, t_end = 3.0;
  const int substeps = 10;  // semi-implicit Euler substeps of the arm per control tick
  JointVector tau;
  double t = 0.0;
  for (int k = 0; k < static_cast<int>(std::lround(t_end / tick)); ++k) {
    tau = law.torque(t, q, qd);  // allocation-free; throws near a singularity
    for (int s = 0; s < substeps; ++s) {
      qd += (tick / substeps) * arm.forward_dynamics(q, qd, tau);
      q += (tick / substeps) * qd;
    }
    t = (k + 1) * tick;
  }
  const Mat4 G = path.sample(t).g, Tq = chain.fk(q);
  const double pos_err = (G.topRightCorner<3, 1>() - Tq.topRightCorner<3, 1>()).norm();
  const double rot_err = lie::log_so3(G.topLeftCorner<3, 3>().transpose() * Tq.topLeftCorner<3, 3>()).norm();
  tau = law.torque(t, q, qd);
  std::printf("path_t %.17g\npath_error %.3e %.3e\npath_q", t, pos_err, rot_err);
  for (int i = 0; i < 6; ++i) std::printf(" %.17g", q[i]);
  std::printf("\npath_qd");
  for (int i = 0; i < 6; ++i) std::printf(" %.17g", qd[i]);
  std::printf("\npath_tau");
  for (int i = 0; i < 6; ++i) std::printf(" %.17g", tau[i]);
  std::printf("\n");
  return 0;
}
