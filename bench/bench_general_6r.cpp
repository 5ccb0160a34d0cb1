// General 6R inverse kinematics from C++: screwkit::ik::General6R::solve on the Manocha–Canny arm
// and four random general 6R arms (IK-Geo, the anchor, is a Python/Rust package timed by
// bench_general_6r.py on exactly the same arms and poses, which reads this program's --json).
//
// Arms: Manocha–Canny (DH a = (0.3, 1, 0, 1.5, 0, 0), d = (0, 0, 0.2, 0, 0, 0), α = (π/2, 1, π/2, 1,
// π/2, 1)); random arm k = 1…4: a, d uniform in [−1, 1), α uniform in [−π, π) from SplitMix64
// (seed 20261213 + k, drawn a, α, d for joint 1, then joint 2, …); arm 5 likewise with a5 = 0 (axes
// 5 and 6 intersect: IK-Geo's two_intersecting class). Poses of arm k: T = fk(q), q
// uniform in [−π, π)^6 from SplitMix64 (seed 20261313 + k), a pool of 1024 (timing and accuracy).
// Both methods of General6R are timed: the determinant (default) and the eigenvalues. Accuracy per
// pose: max position error |p(fk(q)) − p(T)| (m) and rotation angle (rad) over the solutions, the
// mean number of solutions, and whether the generating q is among them (mod 2π, 1e-6 rad).
//
// --arms FILE: instead, the arms and poses of FILE (written by bench_special_6r.py: the commercial
// arms and calibrated arms, as home screws and home pose, with the generating q of each pose),
// timed with the solver General6R(chain) builds by default (grouping and method chosen by it).
// The format, whitespace-separated: per arm `arm NAME TYPES` (TYPES as RRPRRR), 36 numbers (the
// screws [ω; v], joint by joint), 16 (the home pose, row-major), `poses N` and N × 6 joint values.
// An arm General6R refuses (no regular grouping) is reported as such and skipped.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "harness.hpp"
#include "screwkit/ik/general_6r.hpp"
#include "screwkit/kinematics/chain.hpp"

namespace {

using bench::do_not_optimize;
using bench::kPool;
using bench::make_batch;
using bench::Op;
using bench::pose_error;
using screwkit::Mat4;

constexpr double kPi = M_PI;
constexpr std::uint64_t kArmSeed = 20261213, kPoseSeed = 20261313;

struct Arm {
  std::string name;
  double a[6], alpha[6], d[6];
};

/// An arm of an --arms file: its chain and the generating q of its poses.
struct FileArm {
  std::string name;
  screwkit::Chain chain;
  std::vector<Eigen::Matrix<double, 6, 1>> q;
};

std::vector<FileArm> read_arms(const char* path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(std::string("cannot read ") + path);
  std::vector<FileArm> out;
  std::string tag, name, types;
  while (in >> tag >> name >> types) {
    if (tag != "arm" || types.size() != 6) throw std::runtime_error("expected 'arm NAME TYPES' in " + std::string(path));
    std::vector<screwkit::JointType> jt;
    for (const char c : types) jt.push_back(c == 'P' ? screwkit::JointType::Prismatic : screwkit::JointType::Revolute);
    std::vector<screwkit::Twist> screws(6);
    for (auto& S : screws)
      for (int j = 0; j < 6; ++j) in >> S[j];
    Mat4 home;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) in >> home(r, c);
    std::size_t n = 0;
    if (!(in >> tag >> n) || tag != "poses") throw std::runtime_error("expected 'poses N' after arm " + name);
    FileArm arm{name, screwkit::Chain(screws, home, jt), {}};
    arm.q.resize(n);
    for (auto& q : arm.q)
      for (int j = 0; j < 6; ++j) in >> q[j];
    if (!in) throw std::runtime_error("truncated arm " + name + " in " + std::string(path));
    out.push_back(std::move(arm));
  }
  return out;
}

std::vector<Arm> arms() {
  std::vector<Arm> out;
  out.push_back(Arm{"Manocha–Canny", {0.3, 1, 0, 1.5, 0, 0}, {kPi / 2, 1, kPi / 2, 1, kPi / 2, 1}, {0, 0, 0.2, 0, 0, 0}});
  for (int k = 1; k <= 5; ++k) {
    Arm arm{k < 5 ? "random " + std::to_string(k) : "random 5, axes 5–6 intersect", {}, {}, {}};
    bench::SplitMix64 rng{kArmSeed + k};
    for (int j = 0; j < 6; ++j) {
      arm.a[j] = rng.uniform(-1, 1);
      arm.alpha[j] = rng.uniform(-kPi, kPi);
      arm.d[j] = rng.uniform(-1, 1);
    }
    if (k == 5) arm.a[4] = 0.0;
    out.push_back(arm);
  }
  return out;
}

struct Accuracy {
  double pos = 0, rot = 0, mean_solutions = 0, found = 0;
};

using Vec6 = Eigen::Matrix<double, 6, 1>;

/// The solver on every pose: the worst errors, the mean number of solutions and the generating-q rate.
Accuracy accuracy_of(const screwkit::ik::General6R& g, const screwkit::Chain& chain, const std::vector<Mat4>& T,
                     const std::vector<Vec6>& Q) {
  Accuracy acc;
  double out[6 * 16];
  long total = 0;
  int found = 0;
  for (std::size_t k = 0; k < T.size(); ++k) {
    const int m = std::min(g.solve(T[k], out, 16), 16);
    total += m;
    bool hit = false;
    for (int i = 0; i < m; ++i) {
      const Eigen::Map<const Vec6> q(out + 6 * i);
      double pe, re;
      pose_error(chain.fk(q), T[k], &pe, &re);
      acc.pos = std::max(acc.pos, pe);
      acc.rot = std::max(acc.rot, re);
      double dq = 0;
      for (int j = 0; j < 6; ++j) dq = std::max(dq, std::abs(std::remainder(q[j] - Q[k][j], 2 * kPi)));
      hit = hit || dq <= 1e-6;
    }
    found += hit;
  }
  acc.mean_solutions = static_cast<double>(total) / T.size();
  acc.found = static_cast<double>(found) / T.size();
  return acc;
}

/// A timed op: g.solve over the poses, cycled (a pool of kPool: the poses repeated).
Op solve_op(const std::string& row, const std::string& lib, const screwkit::ik::General6R* g, const std::vector<Mat4>* T,
            double* out) {
  return Op{row, lib, make_batch([g, T, out](std::size_t i) {
              int k = g->solve((*T)[i % T->size()], out, 16);
              do_not_optimize(k);
              do_not_optimize(out[0]);
            }),
            1, {}};
}

/// --arms FILE: the arms of bench_special_6r.py, each with its default solver.
int run_file_arms(const char* path, int rounds, double target_us, bool markdown, const char* json) {
  using namespace screwkit;
  std::vector<FileArm> arms;
  try {
    arms = read_arms(path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_general_6r: %s\n", e.what());
    return 2;
  }
  std::vector<ik::General6R> solvers;
  std::vector<std::vector<Mat4>> T;
  std::vector<double> build_ms;
  for (std::size_t r = 0; r < arms.size();) {
    try {
      const auto t0 = std::chrono::steady_clock::now();
      solvers.emplace_back(arms[r].chain);
      build_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    } catch (const std::invalid_argument& e) {
      std::printf("- %s: refused by General6R (%s)\n", arms[r].name.c_str(), e.what());
      arms.erase(arms.begin() + r);
      continue;
    }
    T.emplace_back();
    for (const Vec6& q : arms[r].q) T[r].push_back(arms[r].chain.fk(q));
    ++r;
  }
  std::vector<Accuracy> acc;
  std::vector<Op> ops;
  std::vector<std::vector<double>> bufs(arms.size(), std::vector<double>(6 * 16));
  for (std::size_t r = 0; r < arms.size(); ++r) {
    acc.push_back(accuracy_of(solvers[r], arms[r].chain, T[r], arms[r].q));
    ops.push_back(solve_op(arms[r].name, "auto", &solvers[r], &T[r], bufs[r].data()));
  }
  bench::run_interleaved(ops, rounds, target_us);
  std::printf("- bench_general_6r --arms %s: screwkit::ik::General6R(chain).solve(T, out, 16); %d interleaved "
              "rounds, ~%.0f µs batches\n\n", path, rounds, target_us);
  if (markdown)
    std::printf("| arm | eliminated | method | solver built (ms) | µs per pose, median [p25–p75] | solutions per pose "
                "| max position error (m) | max rotation error (rad) | true q found |\n"
                "|---|---:|---|---:|---:|---:|---:|---:|---:|\n");
  std::FILE* f = json ? std::fopen(json, "w") : nullptr;
  if (json && !f) {
    std::fprintf(stderr, "bench_general_6r: cannot write %s\n", json);
    return 2;
  }
  if (f) std::fprintf(f, "{\n");
  for (std::size_t r = 0; r < arms.size(); ++r) {
    const bench::Stat st = bench::stat_of(ops[r]);
    const Accuracy& a = acc[r];
    int roles[6];
    solvers[r].variant().roles(roles);
    const char* method = solvers[r].method() == ik::General6RMethod::Eigenvalues ? "eigenvalues" : "determinant";
    std::printf(markdown ? "| %s | %d | %s | %.2f | %.1f [%.1f–%.1f] | %.2f | %.1e | %.1e | %.4f |\n"
                         : "%-24s elim %d %-12s built %.2f ms  %.1f [%.1f–%.1f] us  sols %.2f  pos %.1e m  rot %.1e rad  "
                           "found %.4f\n",
                arms[r].name.c_str(), roles[5], method, build_ms[r], st.median / 1e3, st.p25 / 1e3, st.p75 / 1e3,
                a.mean_solutions, a.pos, a.rot, a.found);
    if (f)
      std::fprintf(f, "%s  \"%s\": {\"median_us\": %.6g, \"p25_us\": %.6g, \"p75_us\": %.6g, \"build_ms\": %.6g, "
                   "\"method\": \"%s\"}", r ? ",\n" : "", arms[r].name.c_str(), st.median / 1e3, st.p25 / 1e3,
                   st.p75 / 1e3, build_ms[r], method);
    if (a.found < 1.0) std::fprintf(stderr, "bench_general_6r: %s: a generating q was missed\n", arms[r].name.c_str());
  }
  if (f) std::fprintf(f, "\n}\n"), std::fclose(f);
  return 0;  // (the found rates are in the table: a miss is reported, not a failure of the run)
}

}  // namespace

int main(int argc, char** argv) {
  using namespace screwkit;
  int rounds = 101;
  double target_us = 2000.0;
  bool markdown = false;
  const char* json = nullptr;
  const char* arms_file = nullptr;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--rounds") && a + 1 < argc) rounds = std::atoi(argv[++a]);
    else if (!std::strcmp(argv[a], "--batch-us") && a + 1 < argc) target_us = std::atof(argv[++a]);
    else if (!std::strcmp(argv[a], "--markdown")) markdown = true;
    else if (!std::strcmp(argv[a], "--json") && a + 1 < argc) json = argv[++a];
    else if (!std::strcmp(argv[a], "--arms") && a + 1 < argc) arms_file = argv[++a];
    else {
      std::fprintf(stderr, "usage: %s [--rounds N] [--batch-us T] [--markdown] [--json FILE] [--arms FILE]\n", argv[0]);
      return 2;
    }
  }
  if (arms_file) return run_file_arms(arms_file, rounds, target_us, markdown, json);
  const std::vector<Arm> A = arms();
  const std::size_t R = A.size();
  const ik::General6RMethod methods[2] = {ik::General6RMethod::Determinant, ik::General6RMethod::Eigenvalues};
  const char* method_names[2] = {"determinant", "eigenvalues"};
  std::vector<Chain> chains;
  std::vector<std::vector<Mat4>> T(R);
  std::vector<std::vector<Vec6>> Q(R);
  for (std::size_t r = 0; r < R; ++r) {
    std::vector<DHRow> rows;
    for (int j = 0; j < 6; ++j) rows.push_back(DHRow{A[r].a[j], A[r].alpha[j], A[r].d[j], 0.0, JointType::Revolute});
    chains.push_back(Chain::from_dh(rows, DHConvention::Standard));
    bench::SplitMix64 rng{kPoseSeed + r};
    for (std::size_t k = 0; k < kPool; ++k) {
      Eigen::Matrix<double, 6, 1> q;
      for (int j = 0; j < 6; ++j) q[j] = rng.uniform(-kPi, kPi);
      Q[r].push_back(q);
      T[r].push_back(chains[r].fk(q));
    }
  }
  std::vector<ik::General6R> solvers;  // arm r, method m at 2 r + m
  for (std::size_t r = 0; r < R; ++r)
    for (const ik::General6RMethod m : methods) solvers.emplace_back(chains[r], m);

  std::vector<Accuracy> acc;
  for (std::size_t s = 0; s < solvers.size(); ++s) acc.push_back(accuracy_of(solvers[s], chains[s / 2], T[s / 2], Q[s / 2]));

  std::vector<Op> ops;
  std::vector<std::vector<double>> bufs(solvers.size(), std::vector<double>(6 * 16));
  for (std::size_t s = 0; s < solvers.size(); ++s)
    ops.push_back(solve_op(A[s / 2].name, method_names[s % 2], &solvers[s], &T[s / 2], bufs[s].data()));
  bench::run_interleaved(ops, rounds, target_us);

  std::printf("- bench_general_6r: screwkit::ik::General6R::solve(T, out, 16); %d interleaved rounds, ~%.0f µs batches, "
              "%zu poses per arm (timing and accuracy)\n",
              rounds, target_us, kPool);
  std::printf("- random arms: DH a, d uniform in [−1, 1), α in [−π, π) (SplitMix64, seed %llu + k); poses: fk of q "
              "uniform in [−π, π)^6 (seed %llu + arm index)\n\n",
              static_cast<unsigned long long>(kArmSeed), static_cast<unsigned long long>(kPoseSeed));
  if (markdown) {
    std::printf("| arm | method | µs per pose, median [p25–p75] | solutions per pose | max position error (m) | "
                "max rotation error (rad) | true q found |\n|---|---|---:|---:|---:|---:|---:|\n");
  }
  bool ok = true;
  for (std::size_t s = 0; s < solvers.size(); ++s) {
    const bench::Stat st = bench::stat_of(ops[s]);
    const Accuracy& a = acc[s];
    std::printf(markdown ? "| %s | %s | %.1f [%.1f–%.1f] | %.2f | %.1e | %.1e | %.4f |\n"
                         : "%-16s %-12s %.1f [%.1f–%.1f] us  sols %.2f  pos %.1e m  rot %.1e rad  found %.4f\n",
                A[s / 2].name.c_str(), method_names[s % 2], st.median / 1e3, st.p25 / 1e3, st.p75 / 1e3,
                a.mean_solutions, a.pos, a.rot, a.found);
    ok = ok && a.pos <= 1e-9 && a.rot <= 1e-9 && a.found == 1.0;
  }
  if (json) {  // for bench_general_6r.py --cxx-json (its "screwkit C++" rows)
    std::FILE* f = std::fopen(json, "w");
    if (!f) {
      std::fprintf(stderr, "bench_general_6r: cannot write %s\n", json);
      return 2;
    }
    std::fprintf(f, "{\n");
    for (std::size_t s = 0; s < solvers.size(); s += 2) {
      const bench::Stat st = bench::stat_of(ops[s]);
      const Accuracy& a = acc[s];
      std::fprintf(f,
                   "%s  \"%s\": {\"median_us\": %.6g, \"p25_us\": %.6g, \"p75_us\": %.6g, \"mean_solutions\": %.6g, "
                   "\"max_pos_err\": %.3e, \"max_rot_err\": %.3e, \"found\": %.6g}",
                   s ? ",\n" : "", A[s / 2].name.c_str(), st.median / 1e3, st.p25 / 1e3, st.p75 / 1e3, a.mean_solutions,
                   a.pos, a.rot, a.found);
    }
    std::fprintf(f, "\n}\n");
    std::fclose(f);
  }
  if (!ok) {
    std::fprintf(stderr, "bench_general_6r: an accuracy check failed (error > 1e-9 or a generating q missed)\n");
    return 1;
  }
  return 0;
}
