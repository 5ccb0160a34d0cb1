// Interpolated motions from C++ (screwkit::motion), the rows that bench_motion.py times from Python:
// µs per sample of a curve jet (p and four derivatives), of the Frenet, Bishop and projected
// motions (pose g, velocity screw q, its derivative q̇), and the cost of path-following IK per second
// of motion. The same curve, poses and path as bench_motion.py: a cubic spline through five points
// (t = 0…4), four poses exp_se3 of SplitMix64 twists for the projected motions, and a PUMA 560
// following the Bishop motion from a closed-form IK start, 100 output samples over 4 s.
// No anchor library in the environment implements these motions.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "harness.hpp"
#include "screwkit/ik/closed_form.hpp"
#include "screwkit/kinematics/chain.hpp"
#include "screwkit/lie/se3.hpp"
#include "screwkit/motion/curve.hpp"
#include "screwkit/motion/frames.hpp"
#include "screwkit/motion/path_ik.hpp"
#include "screwkit/motion/projection.hpp"

int main(int argc, char** argv) {
  using namespace screwkit;
  using bench::do_not_optimize;
  using bench::kPool;
  using bench::make_batch;
  using bench::Op;
  int rounds = 101, path_reps = 15;
  double target_us = 2000.0;
  bool markdown = false;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--rounds") && a + 1 < argc) rounds = std::atoi(argv[++a]);
    else if (!std::strcmp(argv[a], "--batch-us") && a + 1 < argc) target_us = std::atof(argv[++a]);
    else if (!std::strcmp(argv[a], "--path-reps") && a + 1 < argc) path_reps = std::atoi(argv[++a]);
    else if (!std::strcmp(argv[a], "--markdown")) markdown = true;
    else {
      std::fprintf(stderr, "usage: %s [--rounds N] [--batch-us T] [--path-reps N] [--markdown]\n", argv[0]);
      return 2;
    }
  }

  const std::vector<Vec3> points{{0.45, 0.15, 0.1}, {0.5, 0.0, 0.25}, {0.4, -0.2, 0.35}, {0.3, -0.3, 0.2}, {0.35, -0.1, 0.05}};
  const motion::PiecewisePolynomial curve = motion::cubic_spline({0, 1, 2, 3, 4}, points);
  const motion::FrenetMotion frenet(curve);
  const motion::BishopMotion bishop(curve, motion::default_normal(curve, 0.0));
  bench::SplitMix64 rng{20261214};
  std::vector<Mat4> poses;
  for (int k = 0; k < 4; ++k) {
    Twist xi;
    for (int i = 0; i < 6; ++i) xi[i] = rng.uniform(-1, 1) * (i < 3 ? 0.6 : 1.0);  // [ω; v]
    poses.push_back(lie::exp_se3(xi));
  }
  const motion::ProjectedMotion projected[3] = {
      motion::ProjectedMotion(poses, motion::Basis::Bernstein, Mat3::Identity()),
      motion::ProjectedMotion(poses, motion::Basis::BSpline, Mat3::Identity()),
      motion::ProjectedMotion(poses, motion::Basis::Lagrange, Mat3::Identity())};
  const char* basis_name[3] = {"Bernstein", "B-spline", "Lagrange"};

  std::vector<double> ts(kPool), us(kPool);  // sample parameters, cycled through
  for (std::size_t i = 0; i < kPool; ++i) {
    ts[i] = 0.05 + 3.9 * static_cast<double>(i) / (kPool - 1);
    us[i] = static_cast<double>(i) / (kPool - 1);
  }

  std::vector<Op> ops;
  ops.push_back({"curve jet (p and 4 derivatives, cubic spline)", "screwkit",
                 make_batch([&](std::size_t i) { do_not_optimize(curve.jet(ts[i])); })});
  ops.push_back({"Frenet–Serret: g, q, q̇", "screwkit",
                 make_batch([&](std::size_t i) { do_not_optimize(frenet.sample(ts[i])); })});
  ops.push_back({"Bishop: g, q, q̇", "screwkit",
                 make_batch([&](std::size_t i) { do_not_optimize(bishop.sample(ts[i])); })});
  for (int b = 0; b < 3; ++b)
    ops.push_back({std::string("projected (") + basis_name[b] + ", 4 poses): g, q, q̇", "screwkit",
                   make_batch([&, b](std::size_t i) { do_not_optimize(projected[b].sample(us[i])); })});

  // Path-following IK: one call follows the whole 4 s path; reported per second of motion.
  const double h = M_PI / 2;
  const double a[6] = {0, 0.4318, 0.0203, 0, 0, 0}, alpha[6] = {h, 0, -h, h, -h, 0}, d[6] = {0, 0, 0.15005, 0.4318, 0, 0};
  std::vector<DHRow> rows(6);
  for (int j = 0; j < 6; ++j) rows[j] = DHRow{a[j], alpha[j], d[j]};
  const Chain puma = Chain::from_dh(rows, DHConvention::Standard, Mat4::Identity(), Mat4::Identity());
  const ik::ClosedFormIK solver(puma);
  double start[8 * 6];
  if (solver.solve(bishop.sample(0.0).g, start, 8) < 1) {
    std::fprintf(stderr, "bench_motion: no IK solution at the start of the path\n");
    return 1;
  }
  std::vector<double> out_ts(100), out(100 * 6);
  for (int k = 0; k < 100; ++k) out_ts[k] = 4.0 * k / 99;
  struct PathRow {
    const char* label;
    motion::PathIKOptions options;
  };
  motion::PathIKOptions closed, second;
  closed.gain = 20.0, closed.rtol = 1e-12;
  second.order = 2;
  const PathRow path_rows[3] = {{"first order, open loop (rtol 1e-10)", {}},
                                {"first order, closed loop (gain 20, rtol 1e-12)", closed},
                                {"second order (eq. 26–28, rtol 1e-10)", second}};
  bench::run_interleaved(ops, rounds, target_us);
  // One follow_path call lasts 12–70 ms: timed by itself, the median of path_reps calls per row.
  double path_ms[3][3];
  for (int r = 0; r < 3; ++r) {
    std::vector<double> ms;
    for (int k = 0; k < path_reps; ++k) {
      const auto t0 = bench::Clock::now();
      motion::follow_path(puma, bishop, start, out_ts.data(), 100, out.data(), path_rows[r].options);
      do_not_optimize(out[599]);
      ms.push_back(std::chrono::duration<double, std::milli>(bench::Clock::now() - t0).count() / 4.0);
    }
    path_ms[r][0] = bench::quantile(ms, 0.5), path_ms[r][1] = bench::quantile(ms, 0.25), path_ms[r][2] = bench::quantile(ms, 0.75);
  }

  std::printf("- bench_motion: %d interleaved rounds, ~%.0f µs batches; samples cycle through %zu parameters; "
              "follow_path: median of %d calls\n\n", rounds, target_us, kPool, path_reps);
  if (markdown) std::printf("| motion (C++) | µs per sample, median [p25–p75] |\n|---|---:|\n");
  for (const Op& op : ops) {
    const bench::Stat s = bench::stat_of(op);
    std::printf(markdown ? "| %s | %.3f [%.3f–%.3f] |\n" : "%-50s %.3f [%.3f-%.3f] us\n", op.group.c_str(),
                s.median * 1e-3, s.p25 * 1e-3, s.p75 * 1e-3);
  }
  std::printf(markdown ? "\n| path-following IK, PUMA 560, 4 s Bishop motion (C++) | ms per second of motion |\n|---|---:|\n"
                       : "\npath-following IK, PUMA 560, 4 s Bishop motion, ms per second of motion\n");
  for (int r = 0; r < 3; ++r)
    std::printf(markdown ? "| %s | %.2f [%.2f–%.2f] |\n" : "%-50s %.2f [%.2f-%.2f]\n", path_rows[r].label,
                path_ms[r][0], path_ms[r][1], path_ms[r][2]);
  return 0;
}
