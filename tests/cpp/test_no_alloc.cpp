// The hot paths (lie operations and every Chain query) must not touch the heap: count calls to
// malloc (Eigen allocates with malloc, the standard library with operator new, which calls malloc
// in glibc) while running them, and fail if any happened. glibc lets the program interpose malloc.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <screwkit/ik/batch.hpp>
#include <screwkit/screwkit.hpp>
#include <stdexcept>
#include <vector>

extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);

static std::atomic<long> g_allocs{0};
extern "C" void* malloc(std::size_t n) {
  ++g_allocs;
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t n, std::size_t m) {
  ++g_allocs;
  return __libc_calloc(n, m);
}
extern "C" void* realloc(void* p, std::size_t n) {
  ++g_allocs;
  return __libc_realloc(p, n);
}

int main() {
  using namespace screwkit;
  const double pi = 3.14159265358979323846;
  const Chain chain = Chain::from_dh({{0.0, pi / 2, 0.0, 0.0}, {0.4318, 0.0, 0.0, 0.0},
                                      {0.0203, -pi / 2, 0.15005, 0.0, JointType::Prismatic},
                                      {0.0, pi / 2, 0.4318, 0.0}, {0.0, -pi / 2, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0}},
                                     DHConvention::Standard);
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(6, -1.0, 1.0), qd = q.reverse(), qdd = 0.5 * q;
  Mat4 links[6];
  const Chain puma = Chain::from_dh({{0.0, pi / 2, 0.0, 0.0}, {0.4318, 0.0, 0.0, 0.0}, {0.0203, -pi / 2, 0.15005, 0.0},
                                     {0.0, pi / 2, 0.4318, 0.0}, {0.0, -pi / 2, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0}},
                                    DHConvention::Standard);
  const ik::ClosedFormIK solver(puma);
  double sols[6 * 64];
  ik::SolveOptions with_ref;
  with_ref.q_ref = q.data();
  Vec6 s;
  s << 0.3, -0.2, 0.9, 0.1, 0.4, -0.5;
  double sink = 0.0;
  // dynamics and controllers (built before counting: models own their data)
  std::vector<LinkInertia> li(6);
  for (int i = 0; i < 6; ++i) {
    li[i].mass = 1.0 + i;
    li[i].com = Vec3(0.05 * i, -0.02, 0.1);
    li[i].inertia = Mat3(Vec3(0.02, 0.03, 0.04).asDiagonal());
  }
  const dynamics::Dynamics dyn(chain.with_inertias(li)), pdyn(puma.with_inertias(li));
  const motion::Helix helix(0.2, 0.05, 0.0, 10.0);
  const motion::FrenetMotion frenet(helix);
  const control::PathFollowingController pfc(pdyn, frenet, 5.0, 3.0);
  const Eigen::VectorXd q_start = Eigen::VectorXd::Constant(6, 0.3);
  const control::JointTrajectory traj(std::vector<double>{0.0, 1.0}, 6, std::vector<double>(12, 0.1),
                                      std::vector<double>(12, 0.0), std::vector<double>(12, 0.0));
  const control::ComputedTorqueController ctc(pdyn, traj, 100.0, 20.0);
  JointMatrix dA[6];
  const variational::ChainLagrangian lag(pdyn);
  const variational::VariationalIntegrator vi_mid(lag, 1e-3, variational::Scheme::Midpoint),
      vi_trap(lag, 1e-3, variational::Scheme::Trapezoid);
  const JointVector p_vi = lag.momentum(q_start, qd);
  JointVector q_vi, pv_vi;
  const variational::JointTorques torques(6);
  const variational::VariationalIntegrator vi_forced(lag, 1e-2, variational::Scheme::Trapezoid, &torques);
  const dmoc::Transcription dmoc_tr(vi_forced, 10, Eigen::VectorXd::Zero(6), Eigen::VectorXd::Zero(6));
  const dmoc::Block dmoc_block = dmoc_tr.block(0, 4);
  std::vector<double> dmoc_x(dmoc_tr.cols(dmoc_block), 0.1), dmoc_c(dmoc_tr.rows(dmoc_block)),
      dmoc_jac(static_cast<std::size_t>(dmoc_tr.rows(dmoc_block)) * dmoc_tr.cols(dmoc_block));
  const double* dmoc_u = dmoc_x.data() + (dmoc_block.q_end - dmoc_block.q_begin) * 6;

  const long before = g_allocs.load();
  for (int k = 0; k < 100; ++k) {
    q[0] += 1e-3;
    sink += chain.fk(q)(0, 3);
    sink += chain.jacobian_space(q)(3, 2);
    sink += chain.jacobian_body(q)(4, 1);
    sink += chain.screw_rates(q, qd)(5, 4);
    sink += chain.point_velocity(q, qd, Vec3(0.1, 0.0, 0.2))[1];
    sink += chain.point_acceleration(q, qd, qdd, Vec3(0.1, 0.0, 0.2))[2];
    chain.link_poses(q, links);
    sink += links[3](1, 3);
    const Mat4 T = lie::exp_se3(s);
    sink += lie::log_se3(T)[2] + lie::Ad(T)(4, 1) + lie::jac_left_se3_inv(s)(5, 0);
    sink += lie::qv_mul(lie::qv_from_matrix(T), lie::qv_from_matrix(T)).p[0];
    double cq[6], sq[6];
    for (int j = 0; j < 6; ++j) cq[j] = std::cos(q[j]), sq[j] = std::sin(q[j]);
    Jacobian Jcs;
    sink += puma.fk_cos_sin(cq, sq, &Jcs)(1, 3) + puma.fk_cos_sin(cq, sq)(2, 0) + Jcs(2, 5);
    const Mat4 Tp = puma.fk(q);
    sink += solver.solve(Tp, sols, 64) + solver.solve(Tp, sols, 64, with_ref) + sols[3];
    sink += dyn.mass_matrix(q)(2, 3) + dyn.bias(q, qd)[1] + dyn.gravity_forces(q)[2] + dyn.inverse_dynamics(q, qd, qdd)[4];
    sink += dyn.forward_dynamics(q, qd, qdd)[0] + dyn.kinetic_energy(q, qd) + dyn.potential_energy(q);
    dyn.mass_matrix_derivatives(q, dA);
    sink += dA[2](1, 4);
    vi_mid.step(q_start, p_vi, nullptr, q_vi, pv_vi);
    sink += q_vi[2];
    vi_trap.step(q_start, p_vi, nullptr, q_vi, pv_vi);
    sink += pv_vi[1];
    dmoc_tr.evaluate(dmoc_block, dmoc_x.data(), dmoc_u, dmoc_c.data(), dmoc_jac.data());
    sink += dmoc_c[3] + dmoc_jac[40];
    sink += pfc.torque(0.1 * k, q_start, qd)[3] + pfc.errors(0.1 * k, q_start, qd).pose[0] + ctc.torque(0.01 * k, q, qd)[5];
  }
  const long allocs = g_allocs.load() - before;
  std::printf("allocations %ld sink %.6g\n", allocs, sink);

  // solve_batch on 2 threads gives what solve gives, pose by pose
  std::vector<Mat4> Ts(50);
  for (int i = 0; i < 50; ++i) Ts[i] = puma.fk(Eigen::VectorXd::LinSpaced(6, -1.0 + 0.03 * i, 1.0 - 0.05 * i));
  std::vector<double> out(50 * 8 * 6);
  std::vector<int> counts(50);
  ik::solve_batch(solver, Ts.data(), 50, out.data(), 8, counts.data(), {}, 2);
  int mismatches = 0;
  for (int i = 0; i < 50; ++i) {
    const int k = solver.solve(Ts[i], sols, 64);
    mismatches += (k != counts[i]) || k == 0;
    for (int r = 0; r < std::min(k, 8) * 6; ++r) mismatches += sols[r] != out[48 * i + r];
  }
  // solve_batch_packed on 3 threads: the same rows, packed in pose order (no gaps between threads);
  // with room for 8 rows per pose a solution at a ±π limit (two copies) overflows: −(rows needed),
  // and one thread with exactly that room fits
  std::vector<int> packed_counts(50);
  long total = ik::solve_batch_packed(solver, Ts.data(), 50, out.data(), 50 * 8, packed_counts.data(), {}, 3);
  long needed = 0;
  for (int i = 0; i < 50; ++i) needed += solver.solve(Ts[i], sols, 64);
  mismatches += total != (needed > 50 * 8 ? -needed : needed);
  std::vector<double> packed(6 * needed);
  for (const int threads : {3, 1}) {
    total = ik::solve_batch_packed(solver, Ts.data(), 50, packed.data(), needed, packed_counts.data(), {}, threads);
    if (total < 0) continue;  // three threads may not fit in the exact room
    long row = 0;
    for (int i = 0; i < 50; ++i) {
      const int k = solver.solve(Ts[i], sols, 64);
      mismatches += packed_counts[i] != k;
      for (int r = 0; r < k * 6; ++r) mismatches += packed[6 * row + r] != sols[r];
      row += k;
    }
    mismatches += total != row || total != needed;
  }
  // fk_cos_sin: fk and J_s from cos q, sin q (the same walk); revolute chains only
  double cq[6], sq[6];
  for (int j = 0; j < 6; ++j) cq[j] = std::cos(q[j]), sq[j] = std::sin(q[j]);
  Jacobian Jcs;
  Mat4 Fq;
  const Jacobian Jq = puma.jacobian_space(q, Fq);
  const double cs_err = std::max({(puma.fk_cos_sin(cq, sq, &Jcs) - Fq).cwiseAbs().maxCoeff(),
                                  (puma.fk_cos_sin(cq, sq) - Fq).cwiseAbs().maxCoeff(), (Jcs - Jq).cwiseAbs().maxCoeff()});
  bool threw = false;
  try {
    chain.fk_cos_sin(cq, sq);
  } catch (const std::invalid_argument&) {
    threw = true;
  }
  mismatches += cs_err > 1e-15 || !threw;
  std::printf("batch mismatches %d\n", mismatches);
  return (allocs == 0 && mismatches == 0) ? 0 : 1;
}
