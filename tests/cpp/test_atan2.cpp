// The library's internal atan2 and atan2_pair (cpp/src/lie/atan2.hpp) against libm's: within 2 ulp on random
// arguments of every quadrant and scale and next to the octant and table boundaries, and the same
// IEEE special cases bit for bit.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

#include "lie/atan2.hpp"

int main() {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> expo(-300.0, 300.0), unit(0.0, 1.0);
  double worst = 0.0;
  long bad = 0;
  double prev_y = 0.5, prev_x = -0.25;
  auto check = [&](double y, double x) {
    const double b = std::atan2(y, x), ulp = std::nextafter(std::abs(b), INFINITY) - std::abs(b);
    double pair[2];  // atan2_pair in both lanes, next to the previous argument
    const double ys[2] = {y, prev_y}, xs[2] = {x, prev_x}, ys2[2] = {prev_y, y}, xs2[2] = {prev_x, x};
    screwkit::detail::atan2_pair(ys, xs, pair);
    const double lane0 = pair[0];
    screwkit::detail::atan2_pair(ys2, xs2, pair);
    for (const double a : {screwkit::detail::atan2(y, x), lane0, pair[1]}) {
      const double e = std::abs(a - b) / ulp;
      if (!(e <= 2.0)) ++bad;
      if (e > worst) worst = e;
    }
    prev_y = y, prev_x = x;
  };
  for (long i = 0; i < 4000000; ++i) {
    const double y = normal(rng), x = normal(rng);
    check(y, x);
    check(y * std::pow(10.0, expo(rng)), x);                 // any ratio, extreme scales
    check(y, y * (1.0 + 1e-12 * normal(rng)) * (x < 0 ? -1 : 1));  // |y| ≈ |x|
    const double t = (std::floor(unit(rng) * 8.0) + 0.5) / 8.0 * (1.0 + 1e-15 * normal(rng));
    check(t * std::abs(x), std::copysign(std::abs(x), y));  // next to a table midpoint
  }
  const double special[][2] = {{0.0, 0.0}, {-0.0, 0.0}, {0.0, -0.0}, {-0.0, -0.0}, {1.0, 0.0}, {-1.0, -0.0},
                               {0.0, -1.0}, {-0.0, -1.0}, {-0.0, 2.0}, {INFINITY, 1.0}, {1.0, -INFINITY},
                               {-INFINITY, INFINITY}, {INFINITY, -INFINITY}, {NAN, 1.0}, {1.0, NAN},
                               {5e-324, 1.0}, {1.0, 5e-324}, {1e-310, -3e-310}, {1e308, 1.7e308}, {-1e308, -1e-300}};
  long special_bad = 0;
  for (const auto& s : special) {
    const double b = std::atan2(s[0], s[1]), ys[2] = {s[0], 1.0}, xs[2] = {s[1], 2.0}, ys2[2] = {1.0, s[0]},
                 xs2[2] = {2.0, s[1]};
    double pair[2], pair2[2];
    screwkit::detail::atan2_pair(ys, xs, pair);
    screwkit::detail::atan2_pair(ys2, xs2, pair2);
    for (const double a : {screwkit::detail::atan2(s[0], s[1]), pair[0], pair2[1]})
      special_bad += std::memcmp(&a, &b, sizeof a) != 0 && !(std::isnan(a) && std::isnan(b));
  }
  std::printf("atan2 max ulp %.3f beyond 2 ulp %ld special mismatches %ld\n", worst, bad, special_bad);
  return bad == 0 && special_bad == 0 ? 0 : 1;
}
