// Forced variational integrators from C++ (screwkit::variational): µs per step against the number of
// links (n = 2 … 24), for the midpoint, trapezoid and 3-stage Lobatto IIIA–IIIB schemes, with
// Newton iterations per step, and the fitted growth exponent of the cost in n. The arms: n revolute
// joints in standard DH, a = 0.2 m, d = 0.1 m, α alternating +π/2, −π/2; link i of 1 kg, centre of
// mass 0.1 m along x_i, inertia diag(0.001, 0.004, 0.004) kg m²; gravity on; h = 1 ms, 2000 steps
// from q_i = 0.3 sin i, v_i = 0.5 cos i. (The anchors are timed by bench_variational.py.)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "harness.hpp"
#include "screwkit/dynamics/dynamics.hpp"
#include "screwkit/kinematics/chain.hpp"
#include "screwkit/variational/integrator.hpp"
#include "screwkit/variational/lagrangian.hpp"

namespace {

screwkit::Chain snake(int n) {
  using namespace screwkit;
  std::vector<DHRow> rows(n);
  std::vector<LinkInertia> links(n);
  for (int i = 0; i < n; ++i) {
    rows[i] = DHRow{0.2, (i % 2 ? -1.0 : 1.0) * M_PI / 2, 0.1};
    links[i].mass = 1.0;
    links[i].com = Vec3(0.1, 0.0, 0.0);
    links[i].inertia = Vec3(0.001, 0.004, 0.004).asDiagonal();
  }
  return Chain::from_dh(rows, DHConvention::Standard).with_inertias(links);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace screwkit;
  int reps = 7, steps = 2000;
  bool markdown = false;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--reps") && a + 1 < argc) reps = std::atoi(argv[++a]);
    else if (!std::strcmp(argv[a], "--steps") && a + 1 < argc) steps = std::atoi(argv[++a]);
    else if (!std::strcmp(argv[a], "--markdown")) markdown = true;
    else {
      std::fprintf(stderr, "usage: %s [--reps N] [--steps N] [--markdown]\n", argv[0]);
      return 2;
    }
  }
  const int ns[] = {2, 4, 6, 8, 12, 16, 20, 24};
  const variational::Scheme schemes[] = {variational::Scheme::Midpoint, variational::Scheme::Trapezoid,
                                         variational::Scheme::Lobatto3};
  const char* names[] = {"midpoint", "trapezoid", "Lobatto IIIA–IIIB, 3 stages"};
  double us[3][8], iters[3][8];
  for (int c = 0; c < 8; ++c) {
    const int n = ns[c];
    const dynamics::Dynamics dyn(snake(n));
    const variational::ChainLagrangian L(dyn);
    Eigen::VectorXd q(n), v(n);
    for (int i = 0; i < n; ++i) q[i] = 0.3 * std::sin(i + 1.0), v[i] = 0.5 * std::cos(i + 1.0);
    const JointVector p = L.momentum(q, v);
    std::vector<double> Q(static_cast<std::size_t>(n) * (steps + 1)), P(Q.size());
    for (int s = 0; s < 3; ++s) {
      const variational::VariationalIntegrator vi(L, 1e-3, schemes[s]);
      std::vector<double> t;
      long it = 0;
      for (int r = 0; r < reps; ++r) {
        const auto t0 = bench::Clock::now();
        it = vi.simulate(q, p, steps, nullptr, Q.data(), P.data());
        t.push_back(std::chrono::duration<double, std::micro>(bench::Clock::now() - t0).count() / steps);
        bench::do_not_optimize(P.back());
      }
      us[s][c] = bench::quantile(t, 0.5);
      iters[s][c] = static_cast<double>(it) / steps;
    }
  }
  std::printf("- bench_variational: h = 1 ms, %d steps per run, median of %d runs; n-link arms (see the source)\n\n", steps,
              reps);
  if (markdown) {
    std::printf("| links n |");
    for (const char* nm : names) std::printf(" %s µs/step (Newton its) |", nm);
    std::printf("\n|---:|---:|---:|---:|\n");
  }
  for (int c = 0; c < 8; ++c) {
    std::printf(markdown ? "| %d |" : "%3d", ns[c]);
    for (int s = 0; s < 3; ++s) std::printf(markdown ? " %.2f (%.1f) |" : "  %8.2f (%.1f)", us[s][c], iters[s][c]);
    std::printf("\n");
  }
  // growth exponent: least-squares slope of log(µs) on log(n) over n ≥ 6
  std::printf("\n");
  for (int s = 0; s < 3; ++s) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int k = 0;
    for (int c = 2; c < 8; ++c, ++k) {
      const double x = std::log(ns[c]), y = std::log(us[s][c]);
      sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    std::printf("- %s: cost ∝ n^%.2f (fit over n = 6 … 24)\n", names[s], (k * sxy - sx * sy) / (k * sxx - sx * sx));
  }
  return 0;
}
