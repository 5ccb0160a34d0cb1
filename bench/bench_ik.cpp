// Closed-form inverse kinematics from C++: screwkit::ik::ClosedFormIK on the PUMA 560, UR5,
// KUKA KR 16 and ABB IRB 140 (the anchors EAIK and IK-Geo are Python/Rust packages and are timed
// by bench_ik.py, on exactly the same poses). See bench/README.md.
//
// Per robot: the joint vectors q_k are uniform in [−π, π)^6 from SplitMix64 (seed 20240601 + robot
// number, the same stream bench_ik.py draws), the poses are T_k = chain.fk(q_k). The first 1024
// poses are the timing pool (cycled through by the harness of harness.hpp: calibrated ~100 µs
// batches, interleaved shuffled rounds, median [p25–p75] per call); all --check poses (default
// 10 000, the pool included) are used for the accuracy columns:
//   * max position error |p(fk(q)) − p(T)| (m) and max rotation error ∠(R(fk(q))ᵀ R(T)) (rad),
//     over every returned solution q of every pose;
//   * mean number of solutions per pose;
//   * the fraction of poses whose generating q_k is among the solutions (mod 2π, to 1e-6 rad).
// The timed call is solver.solve(T, out, 8, opts) with opts.limits = false (all branches, angles
// in (−π, π]), into a caller-provided buffer; nothing else is in the loop but the sink.
//
// The five arms are plain standard DH (a, α, d; zero θ offsets, no base or tool), the chain that
// EAIK's DhRobot can express and that bench_ik.py gives all three libraries. The catalogue KR 16 and
// IRB 140 (screwkit.robots) add θ offsets, a base and a tool; they are timed here too, as extra rows.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "harness.hpp"
#include "screwkit/ik/closed_form.hpp"
#include "screwkit/kinematics/chain.hpp"

namespace {

using bench::do_not_optimize;
using bench::kPool;
using bench::make_batch;
using bench::Op;
using bench::pose_error;
using screwkit::Mat4;

constexpr double kPi = M_PI;

struct Robot {
  std::string name;
  double a[6], alpha[6], d[6], offset[6];
  Mat4 base = Mat4::Identity(), tool = Mat4::Identity();
  std::uint64_t seed;
};

Mat4 rx(double t) {
  Mat4 M = Mat4::Identity();
  M(1, 1) = std::cos(t), M(1, 2) = -std::sin(t), M(2, 1) = std::sin(t), M(2, 2) = std::cos(t);
  return M;
}
Mat4 rz(double t) {
  Mat4 M = Mat4::Identity();
  M(0, 0) = std::cos(t), M(0, 1) = -std::sin(t), M(1, 0) = std::sin(t), M(1, 1) = std::cos(t);
  return M;
}

// screwkit.robots.dh_table(name) (python/screwkit/robots.py); seed = 20240601 + index, as in bench_ik.py.
std::vector<Robot> robots() {
  const double h = kPi / 2;
  std::vector<Robot> r;
  r.push_back({"puma560", {0, 0.4318, 0.0203, 0, 0, 0}, {h, 0, -h, h, -h, 0}, {0, 0, 0.15005, 0.4318, 0, 0},
               {0, 0, 0, 0, 0, 0}, Mat4::Identity(), Mat4::Identity(), 20240601});
  r.push_back({"ur5", {0, -0.425, -0.39225, 0, 0, 0}, {h, 0, 0, h, -h, 0}, {0.089159, 0, 0, 0.10915, 0.09465, 0.0823},
               {0, 0, 0, 0, 0, 0}, Mat4::Identity(), Mat4::Identity(), 20240602});
  r.push_back({"kuka_kr16", {0.26, 0.68, 0.035, 0, 0, 0}, {h, 0, -h, h, -h, 0}, {-0.675, 0, 0, -0.67, 0, -0.158},
               {0, 0, 0, 0, 0, 0}, Mat4::Identity(), Mat4::Identity(), 20240603});
  r.push_back({"abb_irb140", {0.07, 0.36, 0, 0, 0, 0}, {-h, 0, -h, h, -h, 0}, {0.352, 0, 0, 0.38, 0, 0.065},
               {0, 0, 0, 0, 0, 0}, Mat4::Identity(), Mat4::Identity(), 20240604});
  // A UR5 with axes 5 and 6 0.03 m apart (a5): three parallel axes, no intersecting pair (bench_ik.py's
  // "ur5_offset").
  r.push_back({"ur5_offset", {0, -0.425, -0.39225, 0, 0.03, 0}, {h, 0, 0, h, -h, 0},
               {0.089159, 0, 0, 0.10915, 0.09465, 0.0823}, {0, 0, 0, 0, 0, 0}, Mat4::Identity(), Mat4::Identity(),
               20240605});
  // The catalogue versions (θ offsets, base, tool): screwkit only.
  Robot k = r[2];
  k.name = "kuka_kr16 (catalogue: θ3 offset, base, tool)";
  k.offset[2] = h;
  k.base = rx(kPi);
  k.tool = rx(kPi);
  r.push_back(k);
  Robot b = r[3];
  b.name = "abb_irb140 (catalogue: θ2 offset, tool)";
  b.offset[1] = -h;
  b.tool = rz(kPi);
  r.push_back(b);
  return r;
}

double wrap(double x) { return std::remainder(x, 2 * kPi); }

struct Accuracy {
  double pos = 0, rot = 0, mean_solutions = 0, found = 0;
  int max_solutions = 0, unreachable = 0;
};


}  // namespace

int main(int argc, char** argv) {
  using namespace screwkit;
  int rounds = 501, n_check = 10000;
  double target_us = 100.0;
  bool markdown = false;
  const char* json = nullptr;
  std::string only;  // time only the robot of this name (for profiling)
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--rounds") && a + 1 < argc) rounds = std::atoi(argv[++a]);
    else if (!std::strcmp(argv[a], "--batch-us") && a + 1 < argc) target_us = std::atof(argv[++a]);
    else if (!std::strcmp(argv[a], "--check") && a + 1 < argc) n_check = std::atoi(argv[++a]);
    else if (!std::strcmp(argv[a], "--markdown")) markdown = true;
    else if (!std::strcmp(argv[a], "--json") && a + 1 < argc) json = argv[++a];
    else if (!std::strcmp(argv[a], "--only") && a + 1 < argc) only = argv[++a];
    else {
      std::fprintf(stderr, "usage: %s [--rounds N] [--batch-us T] [--check N] [--markdown] [--json FILE] [--only ROBOT]\n", argv[0]);
      return 2;
    }
  }
  n_check = std::max<int>(n_check, static_cast<int>(kPool));

  const std::vector<Robot> arms = robots();
  const std::size_t R = arms.size();
  std::vector<Chain> chains;
  std::vector<ik::ClosedFormIK> solvers;
  std::vector<std::vector<Eigen::Matrix<double, 6, 1>>> Q(R);
  std::vector<std::vector<Mat4>> T(R);
  std::vector<Accuracy> acc(R);
  std::vector<double> q_checksum(R, 0.0), T_checksum(R, 0.0);
  chains.reserve(R);
  solvers.reserve(R);
  for (std::size_t r = 0; r < R; ++r) {
    const Robot& a = arms[r];
    std::vector<DHRow> rows;
    for (int j = 0; j < 6; ++j) rows.push_back(DHRow{a.a[j], a.alpha[j], a.d[j], a.offset[j], JointType::Revolute});
    chains.push_back(Chain::from_dh(rows, DHConvention::Standard, a.base, a.tool));
    solvers.emplace_back(chains.back());
    bench::SplitMix64 rng{a.seed};
    Q[r].resize(n_check);
    T[r].resize(n_check);
    for (int k = 0; k < n_check; ++k) {
      for (int j = 0; j < 6; ++j) Q[r][k][j] = rng.uniform(-kPi, kPi);
      T[r][k] = chains[r].fk(Q[r][k]);
      if (k < static_cast<int>(kPool)) {
        q_checksum[r] += Q[r][k].sum();
        T_checksum[r] += T[r][k].sum();
      }
    }
  }

  // ---- accuracy over all check poses -----------------------------------------------------------
  ik::SolveOptions opts;
  opts.limits = false;
  constexpr int kCap = ik::ClosedFormIK::kMaxBranches;
  for (std::size_t r = 0; r < R; ++r) {
    double out[6 * kCap];
    long total = 0;
    int found = 0;
    for (int k = 0; k < n_check; ++k) {
      const int m = std::min(solvers[r].solve(T[r][k], out, kCap, opts), kCap);
      total += m;
      acc[r].max_solutions = std::max(acc[r].max_solutions, m);
      if (m == 0) ++acc[r].unreachable;
      bool hit = false;
      for (int s = 0; s < m; ++s) {
        const Eigen::Map<const Eigen::Matrix<double, 6, 1>> q(out + 6 * s);
        double pe, re;
        pose_error(chains[r].fk(q), T[r][k], &pe, &re);
        acc[r].pos = std::max(acc[r].pos, pe);
        acc[r].rot = std::max(acc[r].rot, re);
        double dq = 0;
        for (int j = 0; j < 6; ++j) dq = std::max(dq, std::abs(wrap(q[j] - Q[r][k][j])));
        hit = hit || dq <= 1e-6;
      }
      found += hit;
    }
    acc[r].mean_solutions = static_cast<double>(total) / n_check;
    acc[r].found = static_cast<double>(found) / n_check;
  }

  // ---- timing ------------------------------------------------------------------------------------
  std::vector<Op> ops;
  ops.push_back(Op{"(harness floor: empty body)", "screwkit", make_batch([](std::size_t i) { do_not_optimize(i); }), 1, {}});
  // One buffer per robot, so that the batches do not share state.
  std::vector<std::vector<double>> bufs(R, std::vector<double>(6 * kCap));
  std::vector<int> op_of(R, -1);  // index of robot r's op (-1: not timed, --only)
  for (std::size_t r = 0; r < R; ++r) {
    if (!only.empty() && only != arms[r].name) continue;
    op_of[r] = static_cast<int>(ops.size());
    const ik::ClosedFormIK* s = &solvers[r];
    const Mat4* poses = T[r].data();
    double* out = bufs[r].data();
    ops.push_back(Op{arms[r].name, "screwkit", make_batch([s, poses, out, opts](std::size_t i) {
                       int k = s->solve(poses[i], out, kCap, opts);
                       do_not_optimize(k);
                       do_not_optimize(out[0]);
                     }),
                     1, {}});
  }
  bench::run_interleaved(ops, rounds, target_us);

  // ---- report --------------------------------------------------------------------------------------
  std::printf("- bench_ik: screwkit::ik::ClosedFormIK::solve(T, out, 8, {limits = false}); %d interleaved rounds, "
              "~%.0f µs batches, pool of %zu poses per robot; accuracy over %d poses per robot\n",
              rounds, target_us, kPool, n_check);
  std::printf("- poses: fk of q uniform in [−π, π)^6 (SplitMix64, seed 20240601 + robot index); checksums of the pool "
              "(Σq, ΣT): ");
  for (std::size_t r = 0; r < 5; ++r)
    std::printf("%s %.12g, %.12g%s", arms[r].name.c_str(), q_checksum[r], T_checksum[r], r < 4 ? "; " : "\n");
  std::printf("- Eigen %d.%d.%d; compiled with GCC %s; SIMD in use: %s\n", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION,
              EIGEN_MINOR_VERSION, __VERSION__, Eigen::SimdInstructionSetsInUse());
  const bench::Stat floor = bench::stat_of(ops[0]);
  std::printf("- harness floor (loop + sink): %.4f µs per call, included in every row\n\n", floor.median / 1e3);
  if (markdown) {
    std::printf("| robot | family | µs per pose, median [p25–p75] | solutions per pose (mean, max) | max position error (m) | "
                "max rotation error (rad) | true q found | unreachable |\n");
    std::printf("|---|---|---:|---:|---:|---:|---:|---:|\n");
  }
  bool ok = true;
  for (std::size_t r = 0; r < R; ++r) {
    const Accuracy& a = acc[r];
    char t[96] = "–";
    if (op_of[r] >= 0) {
      const bench::Stat st = bench::stat_of(ops[op_of[r]]);
      std::snprintf(t, sizeof t, "%.3f [%.3f–%.3f]", st.median / 1e3, st.p25 / 1e3, st.p75 / 1e3);
    }
    const std::string fam = solvers[r].classification().name;
    if (markdown)
      std::printf("| %s | %s | %s | %.3f, %d | %.1e | %.1e | %.4f | %d |\n", arms[r].name.c_str(), fam.c_str(), t,
                  a.mean_solutions, a.max_solutions, a.pos, a.rot, a.found, a.unreachable);
    else
      std::printf("%-46s %-34s %-24s sols %.3f (max %d)  pos %.1e m  rot %.1e rad  found %.4f  unreachable %d\n",
                  arms[r].name.c_str(), fam.c_str(), t, a.mean_solutions, a.max_solutions, a.pos, a.rot, a.found,
                  a.unreachable);
    ok = ok && a.pos <= 1e-9 && a.rot <= 1e-9 && a.found == 1.0;
  }
  if (json) {  // medians and accuracy for bench_ik.py --cxx-json (its "screwkit C++" column)
    std::FILE* f = std::fopen(json, "w");
    if (!f) {
      std::fprintf(stderr, "bench_ik: cannot write %s\n", json);
      return 2;
    }
    std::fprintf(f, "{\n");
    bool first = true;
    for (std::size_t r = 0; r < R; ++r) {
      if (op_of[r] < 0) continue;
      const bench::Stat st = bench::stat_of(ops[op_of[r]]);
      const Accuracy& a = acc[r];
      std::fprintf(f, "%s", first ? "" : ",\n");
      first = false;
      std::fprintf(f,
                   "  \"%s\": {\"median_us\": %.6g, \"p25_us\": %.6g, \"p75_us\": %.6g, \"mean_solutions\": %.6g, "
                   "\"max_pos_err\": %.3e, \"max_rot_err\": %.3e, \"found\": %.6g, \"q_checksum\": %.17g, "
                   "\"n_check\": %d}",
                   arms[r].name.c_str(), st.median / 1e3, st.p25 / 1e3, st.p75 / 1e3, a.mean_solutions, a.pos, a.rot,
                   a.found, q_checksum[r], n_check);
    }
    std::fprintf(f, "\n}\n");
    std::fclose(f);
  }
  if (!ok) {
    std::printf("\n- **accuracy check failed**: an error above 1e-9 or a generating q not found (see the table)\n");
    std::fprintf(stderr, "bench_ik: accuracy check failed (error > 1e-9 or a generating q not found)\n");
    return 1;
  }
  return 0;
}
