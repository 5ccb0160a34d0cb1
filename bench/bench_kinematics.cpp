// Side-by-side micro-benchmarks: screwkit vs Pinocchio on the same 6-DOF arm (PUMA 560, standard DH,
// with link inertias) in the same process: kinematics, dynamics (mass matrix, inverse and forward
// dynamics) and screwkit's path-following controller. See bench/README.md for what is timed and how.
//
// Harness (harness.hpp, shared with bench_ik.cpp): every operation is a batch of K calls on
// pre-generated random inputs (cycled through a pool of 1024), timed with std::chrono::steady_clock;
// K is calibrated so that one batch lasts ~target_us. The rounds are interleaved — in each round
// every operation runs one batch, in a shuffled order — so slow drifts of the machine (frequency, a
// neighbour process) hit screwkit and Pinocchio alike. Results are per-call medians over the
// rounds, with the 25th/75th percentiles. Each result goes through a DoNotOptimize-style asm sink.
//
// Build flavours (same source, see bench/CMakeLists.txt):
//   SCREWKIT_BENCH_PINOCCHIO == 0 : screwkit only;
//   SCREWKIT_BENCH_PINOCCHIO == 1 : Pinocchio header-only, compiled in this file with the same
//                                   flags as screwkit (the like-for-like comparison);
//   SCREWKIT_BENCH_PINOCCHIO == 2 : Pinocchio's explicit instantiations in libpinocchio_default.so
//                                   from the pin wheel (the binary as shipped; exp6/log6 are inline
//                                   templates and still compiled here).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "harness.hpp"
#include "screwkit/control/controllers.hpp"
#include "screwkit/dynamics/dynamics.hpp"
#include "screwkit/kinematics/chain.hpp"
#include "screwkit/lie/se3.hpp"
#include "screwkit/motion/curve.hpp"
#include "screwkit/motion/frames.hpp"

#ifndef SCREWKIT_BENCH_PINOCCHIO
#define SCREWKIT_BENCH_PINOCCHIO 0
#endif

#if SCREWKIT_BENCH_PINOCCHIO
#include "pinocchio/algorithm/aba.hpp"
#include "pinocchio/algorithm/crba.hpp"
#include "pinocchio/algorithm/frames.hpp"
#include "pinocchio/algorithm/rnea.hpp"
#include "pinocchio/algorithm/jacobian.hpp"
#include "pinocchio/algorithm/kinematics.hpp"
#include "pinocchio/multibody.hpp"
#include "pinocchio/spatial.hpp"
#endif

namespace {

using bench::do_not_optimize;
using bench::kPool;
using bench::make_batch;
using bench::Op;
using bench::Stat;

screwkit::Mat4 dh_std(double a, double alpha, double d, double theta) {
  const double ct = std::cos(theta), st = std::sin(theta), ca = std::cos(alpha), sa = std::sin(alpha);
  screwkit::Mat4 T;
  T << ct, -st * ca, st * sa, a * ct,  //
      st, ct * ca, -ct * sa, a * st,   //
      0, sa, ca, d,                    //
      0, 0, 0, 1;
  return T;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace screwkit;
  int rounds = 501;
  double target_us = 100.0;
  bool markdown = false;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--rounds") && a + 1 < argc) rounds = std::atoi(argv[++a]);
    else if (!std::strcmp(argv[a], "--batch-us") && a + 1 < argc) target_us = std::atof(argv[++a]);
    else if (!std::strcmp(argv[a], "--markdown")) markdown = true;
    else {
      std::fprintf(stderr, "usage: %s [--rounds N] [--batch-us T] [--markdown]\n", argv[0]);
      return 2;
    }
  }

  // ---- the robot: PUMA 560, standard DH, all revolute, zero theta offsets ----------------------
  const double pi = M_PI;
  const double A[6] = {0, 0.4318, 0.0203, 0, 0, 0};
  const double ALPHA[6] = {pi / 2, 0, -pi / 2, pi / 2, -pi / 2, 0};
  const double D[6] = {0, 0, 0.15005, 0.4318, 0, 0};
  std::vector<DHRow> rows;
  for (int i = 0; i < 6; ++i) rows.push_back(DHRow{A[i], ALPHA[i], D[i], 0.0, JointType::Revolute});
  // link inertias (in DH frame i): masses of the PUMA 560's links, COMs off every axis, full inertias
  const double MASS[6] = {13.0, 17.4, 4.8, 0.82, 0.34, 0.09};
  std::vector<LinkInertia> links(6);
  for (int i = 0; i < 6; ++i) {
    links[i].mass = MASS[i];
    links[i].com = Vec3(0.02 * (i + 1), -0.01 * i, 0.03);
    links[i].inertia << 0.02, 0.001, 0.0, 0.001, 0.03, 0.002, 0.0, 0.002, 0.025;
    links[i].inertia *= MASS[i] / 10.0;
  }
  const Chain chain = Chain::from_dh(rows, DHConvention::Standard).with_inertias(links);
  const int n = chain.dof();
  const dynamics::Dynamics dyn(chain);  // gravity (0, 0, −9.81), Pinocchio's default

  // ---- pre-generated random inputs (fixed seed) -------------------------------------------------
  std::mt19937_64 rng(20240601);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<Eigen::VectorXd> Q(kPool, Eigen::VectorXd(n)), QD(kPool, Eigen::VectorXd(n)), QDD(kPool, Eigen::VectorXd(n));
  std::vector<Twist> S(kPool);  // twists [ω; v], |ω| < π
  std::vector<Mat4> T(kPool);   // poses exp_se3(S)
  for (std::size_t k = 0; k < kPool; ++k) {
    for (int j = 0; j < n; ++j) Q[k][j] = pi * U(rng), QD[k][j] = 2.0 * U(rng), QDD[k][j] = 5.0 * U(rng);
    Vec3 w(U(rng), U(rng), U(rng));
    w *= (0.05 + 0.9 * pi * std::abs(U(rng))) / w.norm();
    S[k] << w, Vec3(U(rng), U(rng), U(rng));
    T[k] = lie::exp_se3(S[k]);
  }

  // ---- self-check of the screwkit chain against the DH product ---------------------------------
  double err_dh = 0.0;
  for (std::size_t k = 0; k < kPool; ++k) {
    Mat4 F = Mat4::Identity();
    for (int j = 0; j < n; ++j) F = F * dh_std(A[j], ALPHA[j], D[j], Q[k][j]);
    err_dh = std::max(err_dh, (chain.fk(Q[k]) - F).cwiseAbs().maxCoeff());
  }

  std::vector<Op> ops;
  auto add = [&](std::string group, std::string lib, std::function<double(long)> f) {
    ops.push_back(Op{std::move(group), std::move(lib), std::move(f)});
  };

  // Harness floor: the loop, the index update and a sink, no work.
  add("(harness floor: empty body)", "screwkit", make_batch([&](std::size_t i) { do_not_optimize(i); }));

  // ---- screwkit -------------------------------------------------------------------------------
  add("exp SE(3)", "screwkit", make_batch([&](std::size_t i) {
        Mat4 r = lie::exp_se3(S[i]);
        do_not_optimize(r);
      }));
  add("log SE(3)", "screwkit", make_batch([&](std::size_t i) {
        Twist r = lie::log_se3(T[i]);
        do_not_optimize(r);
      }));
  add("fk: end-effector pose", "screwkit", make_batch([&](std::size_t i) {
        Mat4 r = chain.fk(Q[i]);
        do_not_optimize(r);
      }));
  std::vector<Mat4> poses(n);
  add("fk: all link poses", "screwkit", make_batch([&](std::size_t i) {
        chain.link_poses(Q[i], poses.data());
        do_not_optimize(poses[n - 1]);
      }));
  add("space Jacobian (base frame, [ω;v] at base origin)", "screwkit", make_batch([&](std::size_t i) {
        Jacobian J = chain.jacobian_space(Q[i]);
        do_not_optimize(J);
      }));
  add("body Jacobian (ee frame)", "screwkit", make_batch([&](std::size_t i) {
        Jacobian J = chain.jacobian_body(Q[i]);
        do_not_optimize(J);
      }));

  add("mass matrix A(q)", "screwkit", make_batch([&](std::size_t i) {
        JointMatrix r = dyn.mass_matrix(Q[i]);
        do_not_optimize(r);
      }));
  add("inverse dynamics (Newton–Euler, gravity)", "screwkit", make_batch([&](std::size_t i) {
        JointVector r = dyn.inverse_dynamics(Q[i], QD[i], QDD[i]);
        do_not_optimize(r);
      }));
  add("forward dynamics", "screwkit", make_batch([&](std::size_t i) {
        JointVector r = dyn.forward_dynamics(Q[i], QD[i], QDD[i]);
        do_not_optimize(r);
      }));
  // The path-following law (Selig & Wu eq. 35 + gravity + pose term) along a Frenet motion on a
  // helix, at states near the path: the motion sample, one kinematic pass, a 6×6 LU, Newton–Euler.
  const motion::Helix helix(0.45, 0.05, 0.0, 4.0);
  const motion::FrenetMotion frenet(helix);
  const control::PathFollowingController law(dyn, frenet, 20.0, 10.0);
  std::vector<double> t_path(kPool);
  std::vector<Eigen::VectorXd> q_path(kPool, Eigen::VectorXd(n));
  {
    Eigen::VectorXd q0(n);
    q0 << 0.34, 1.06, 2.64, 0.21, 2.61, 1.41;  // near the path at t = 0 (a closed-form IK branch)
    for (std::size_t k = 0; k < kPool; ++k) {
      t_path[k] = 4.0 * k / kPool;
      q_path[k] = q0 + 0.05 * Eigen::VectorXd::NullaryExpr(n, [&] { return U(rng); });
      q_path[k][0] += t_path[k];  // joint 1 turns with the helix
    }
  }
  add("path-following controller torque (eq. 35)", "screwkit", make_batch([&](std::size_t i) {
        JointVector r = law.torque(t_path[i], q_path[i], QD[i]);
        do_not_optimize(r);
      }));

#if SCREWKIT_BENCH_PINOCCHIO
  // ---- Pinocchio: the same arm. Joint i is a revolute-z joint in DH frame i-1 (standard DH: joint
  // i turns about z_{i-1}), so joint i+1 is placed at Rz(θoff_i) Tz(d_i) Tx(a_i) Rx(α_i) in joint
  // i's frame, and the end-effector frame sits at that placement on joint 6.
  using pinocchio::SE3;
  pinocchio::Model model;
  pinocchio::JointIndex parent = 0;
  SE3 place = SE3::Identity();
  auto dh_place = [](double a, double alpha, double d, double theta) {
    const Mat4 M = dh_std(a, alpha, d, theta);
    return SE3(Mat3(M.topLeftCorner<3, 3>()), Vec3(M.topRightCorner<3, 1>()));
  };
  for (int j = 0; j < n; ++j) {
    parent = model.addJoint(parent, pinocchio::JointModelRZ(), place, "joint" + std::to_string(j + 1));
    place = dh_place(A[j], ALPHA[j], D[j], 0.0);
  }
  const pinocchio::FrameIndex ee =
      model.addFrame(pinocchio::Frame("ee", parent, place, pinocchio::OP_FRAME));
  // link i's inertia, given in DH frame i = (joint i's frame) · dh_place(a_i, α_i, d_i, 0)
  for (int j = 0; j < n; ++j) {
    const SE3 M = dh_place(A[j], ALPHA[j], D[j], 0.0);
    const Mat3 R = M.rotation();
    model.appendBodyToJoint(static_cast<pinocchio::JointIndex>(j + 1),
                            pinocchio::Inertia(links[j].mass, R * links[j].com + M.translation(),
                                               R * links[j].inertia * R.transpose()),
                            SE3::Identity());
  }
  pinocchio::Data data(model);
  const pinocchio::JointIndex jlast = parent;
  pinocchio::Data::Matrix6x Jp = pinocchio::Data::Matrix6x::Zero(6, model.nv);
  std::vector<pinocchio::Motion> Sp(kPool);
  std::vector<SE3> Tp(kPool);
  for (std::size_t k = 0; k < kPool; ++k) {
    Sp[k] = pinocchio::Motion(S[k].tail<3>(), S[k].head<3>());  // Motion(v, ω)
    Tp[k] = SE3(Mat3(T[k].topLeftCorner<3, 3>()), Vec3(T[k].topRightCorner<3, 1>()));
  }

  // ---- cross-check: same kinematics, same conventions (up to the [v; ω] row order) -------------
  double err_fk = 0, err_js = 0, err_jb = 0, err_exp = 0, err_log = 0, err_dyn = 0;
  for (std::size_t k = 0; k < kPool; ++k) {
    pinocchio::crba(model, data, Q[k]);
    data.M.triangularView<Eigen::StrictlyLower>() = data.M.transpose().triangularView<Eigen::StrictlyLower>();
    err_dyn = std::max(err_dyn, (dyn.mass_matrix(Q[k]) - data.M).cwiseAbs().maxCoeff());
    err_dyn = std::max(err_dyn, (dyn.inverse_dynamics(Q[k], QD[k], QDD[k]) - pinocchio::rnea(model, data, Q[k], QD[k], QDD[k]))
                                    .cwiseAbs().maxCoeff());
    err_dyn = std::max(err_dyn, (dyn.forward_dynamics(Q[k], QD[k], QDD[k]) - pinocchio::aba(model, data, Q[k], QD[k], QDD[k]))
                                    .cwiseAbs().maxCoeff());
    pinocchio::forwardKinematics(model, data, Q[k]);
    pinocchio::updateFramePlacement(model, data, ee);
    Mat4 Tpin = data.oMf[ee].toHomogeneousMatrix();
    err_fk = std::max(err_fk, (chain.fk(Q[k]) - Tpin).cwiseAbs().maxCoeff());
    pinocchio::computeJointJacobians(model, data, Q[k]);
    Jp.setZero();
    pinocchio::getJointJacobian(model, data, jlast, pinocchio::WORLD, Jp);
    Jacobian Js = chain.jacobian_space(Q[k]);
    err_js = std::max(err_js, (Js.topRows<3>() - Jp.bottomRows<3>()).cwiseAbs().maxCoeff());
    err_js = std::max(err_js, (Js.bottomRows<3>() - Jp.topRows<3>()).cwiseAbs().maxCoeff());
    Jp.setZero();
    pinocchio::getFrameJacobian(model, data, ee, pinocchio::LOCAL, Jp);
    Jacobian Jb = chain.jacobian_body(Q[k]);
    err_jb = std::max(err_jb, (Jb.topRows<3>() - Jp.bottomRows<3>()).cwiseAbs().maxCoeff());
    err_jb = std::max(err_jb, (Jb.bottomRows<3>() - Jp.topRows<3>()).cwiseAbs().maxCoeff());
    err_exp = std::max(err_exp, (pinocchio::exp6(Sp[k]).toHomogeneousMatrix() - T[k]).cwiseAbs().maxCoeff());
    const pinocchio::Motion lg = pinocchio::log6(Tp[k]);
    const Twist sk = lie::log_se3(T[k]);
    err_log = std::max(err_log, (lg.angular() - sk.head<3>()).cwiseAbs().maxCoeff());
    err_log = std::max(err_log, (lg.linear() - sk.tail<3>()).cwiseAbs().maxCoeff());
  }
  Jp.setZero();

  add("exp SE(3)", "pinocchio", make_batch([&](std::size_t i) {
        SE3 r = pinocchio::exp6(Sp[i]);
        do_not_optimize(r);
      }));
  add("log SE(3)", "pinocchio", make_batch([&](std::size_t i) {
        pinocchio::Motion r = pinocchio::log6(Tp[i]);
        do_not_optimize(r);
      }));
  add("fk: end-effector pose", "pinocchio", make_batch([&](std::size_t i) {
        pinocchio::forwardKinematics(model, data, Q[i]);
        const SE3& r = pinocchio::updateFramePlacement(model, data, ee);
        do_not_optimize(r);
      }));
  add("fk: all link poses", "pinocchio", make_batch([&](std::size_t i) {
        pinocchio::forwardKinematics(model, data, Q[i]);
        do_not_optimize(data.oMi[jlast]);
      }));
  add("space Jacobian (base frame, [ω;v] at base origin)", "pinocchio", make_batch([&](std::size_t i) {
        pinocchio::computeJointJacobians(model, data, Q[i]);
        pinocchio::getJointJacobian(model, data, jlast, pinocchio::WORLD, Jp);
        do_not_optimize(Jp);
      }));
  add("body Jacobian (ee frame)", "pinocchio", make_batch([&](std::size_t i) {
        pinocchio::computeJointJacobians(model, data, Q[i]);
        pinocchio::getFrameJacobian(model, data, ee, pinocchio::LOCAL, Jp);
        do_not_optimize(Jp);
      }));
  add("mass matrix A(q)", "pinocchio", make_batch([&](std::size_t i) {
        const auto& r = pinocchio::crba(model, data, Q[i]);  // upper triangle
        do_not_optimize(r);
      }));
  add("inverse dynamics (Newton–Euler, gravity)", "pinocchio", make_batch([&](std::size_t i) {
        const auto& r = pinocchio::rnea(model, data, Q[i], QD[i], QDD[i]);
        do_not_optimize(r);
      }));
  add("forward dynamics", "pinocchio", make_batch([&](std::size_t i) {
        const auto& r = pinocchio::aba(model, data, Q[i], QD[i], QDD[i]);
        do_not_optimize(r);
      }));
  add("computeJointJacobians alone (data.J, WORLD)", "pinocchio", make_batch([&](std::size_t i) {
        const auto& r = pinocchio::computeJointJacobians(model, data, Q[i]);
        do_not_optimize(r);
      }));
#endif

  // ---- calibrate K per op, warm up, then interleaved rounds ------------------------------------
  bench::run_interleaved(ops, rounds, target_us);

  auto stat_of = [](const Op& op) { return bench::stat_of(op); };
  auto find = [&](const std::string& group, const std::string& lib) { return bench::find_op(ops, group, lib); };

  const char* flavour = SCREWKIT_BENCH_PINOCCHIO == 1   ? "Pinocchio header-only, compiled here with the same flags"
                        : SCREWKIT_BENCH_PINOCCHIO == 2 ? "Pinocchio via libpinocchio_default.so from the pin wheel"
                                                        : "screwkit only (built without Pinocchio)";
  std::printf("- bench_kinematics: %s; %d interleaved rounds, ~%.0f µs batches, pool of %zu random inputs; median [p25–p75] per call\n",
              flavour, rounds, target_us, kPool);
  std::printf("- check: screwkit fk vs the DH product, max |diff| = %.2e\n", err_dh);
#if SCREWKIT_BENCH_PINOCCHIO
  std::printf("- check vs Pinocchio (max |diff| over %zu random inputs): ee pose %.2e, space/WORLD Jacobian %.2e, "
              "body/LOCAL Jacobian %.2e, exp6 %.2e, log6 %.2e; crba, rnea, aba %.2e\n",
              kPool, err_fk, err_js, err_jb, err_exp, err_log, err_dyn);
  std::printf("- Pinocchio %s\n", PINOCCHIO_VERSION);
#endif
  std::printf("- Eigen %d.%d.%d; compiled with GCC %s; SIMD in use: %s\n\n", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION,
              EIGEN_MINOR_VERSION, __VERSION__, Eigen::SimdInstructionSetsInUse());
  if (markdown) {
    std::printf("| operation | screwkit (µs) | Pinocchio (µs) | ratio screwkit/Pinocchio |\n");
    std::printf("|---|---:|---:|---:|\n");
  }
  std::vector<std::string> groups;
  for (const Op& op : ops)
    if (std::find(groups.begin(), groups.end(), op.group) == groups.end()) groups.push_back(op.group);
  for (const std::string& g : groups) {
    const Op* s = find(g, "screwkit");
    const Op* p = find(g, "pinocchio");
    auto cell = [&](const Op* op) {
      if (!op) return std::string("–");
      const Stat st = stat_of(*op);
      char buf[96];
      std::snprintf(buf, sizeof buf, "%.3f [%.3f–%.3f]", st.median / 1e3, st.p25 / 1e3, st.p75 / 1e3);
      return std::string(buf);
    };
    std::string ratio = "–";
    if (s && p) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.2f", stat_of(*s).median / stat_of(*p).median);
      ratio = buf;
    }
    if (markdown)
      std::printf("| %s | %s | %s | %s |\n", g.c_str(), cell(s).c_str(), cell(p).c_str(), ratio.c_str());
    else
      std::printf("%-52s screwkit %-26s pinocchio %-26s ratio %s\n", g.c_str(), cell(s).c_str(), cell(p).c_str(),
                  ratio.c_str());
  }
#if SCREWKIT_BENCH_PINOCCHIO
  const double worst = std::max({err_fk, err_js, err_jb, err_exp, err_log, err_dh, err_dyn});
  if (!(worst < 1e-9)) {
    std::fprintf(stderr, "bench_kinematics: screwkit and Pinocchio disagree (max |diff| %.3e)\n", worst);
    return 1;
  }
#else
  if (!(err_dh < 1e-9)) return 1;
#endif
  return 0;
}
