// The library's internal atan2 (cpp/src/lie/atan2.hpp) against libm's: within 2 ulp on random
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
  auto check = [&](double y, double x) {
    const double a = screwkit::detail::atan2(y, x), b = std::atan2(y, x);
    const double ulp = std::nextafter(std::abs(b), INFINITY) - std::abs(b);
    const double e = std::abs(a - b) / ulp;
    if (!(e <= 2.0)) ++bad;
    if (e > worst) worst = e;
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
    const double a = screwkit::detail::atan2(s[0], s[1]), b = std::atan2(s[0], s[1]);
    special_bad += std::memcmp(&a, &b, sizeof a) != 0 && !(std::isnan(a) && std::isnan(b));
  }
  std::printf("atan2 max ulp %.3f beyond 2 ulp %ld special mismatches %ld\n", worst, bad, special_bad);
  return bad == 0 && special_bad == 0 ? 0 : 1;
}
