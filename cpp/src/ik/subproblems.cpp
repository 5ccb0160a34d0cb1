#include "screwkit/ik/subproblems.hpp"

#include <cmath>

#include "../lie/atan2.hpp"

namespace screwkit::ik {

int solve_sin_cos(double a, double b, double c, double* theta, double* cos_theta, double* sin_theta,
                  double rel_tol) noexcept {
  const double r2 = a * a + b * b;
  if (r2 == 0.0) return 0;
  double disc = r2 - c * c;
  if (disc < 0.0) {
    if (c * c > r2 * (1.0 + rel_tol) * (1.0 + rel_tol)) return 0;
    disc = 0.0;  // a double root perturbed by rounding: clamp |c| to r
    c = std::copysign(std::sqrt(r2), c);
  }
  // Roots closer than ~1e-7 rad are one double root split by rounding (the split of a true double
  // root is ~√ε); returning their midpoint leaves an equation residual below 1e-14·r.
  const int n = (disc <= 1e-14 * r2) ? 1 : 2;
  const double d = std::sqrt(disc);
  double s[2], co[2], th[2];
  for (int k = 0; k < 2; ++k) {
    const double sign = (k == 0) ? 1.0 : -1.0;
    s[k] = (a * c + sign * b * d) / r2, co[k] = (b * c - sign * a * d) / r2;
  }
  detail::atan2_pair(s, co, th);  // both roots at the cost of about one
  for (int k = 0; k < n; ++k) {
    theta[k] = th[k];
    if (cos_theta) cos_theta[k] = co[k];
    if (sin_theta) sin_theta[k] = s[k];
  }
  return n;
}

double rotation_angle(const Vec3& k, const Vec3& x, const Vec3& y) noexcept {
  const Vec3 xp = x - k.dot(x) * k, yp = y - k.dot(y) * k;
  return detail::atan2(k.dot(xp.cross(yp)), xp.dot(yp));
}

}  // namespace screwkit::ik
