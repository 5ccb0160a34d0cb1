// Internal: a branch-free atan2 within 2 ulp of libm's (tests/cpp/test_atan2.cpp), with no
// quadrant branches to mispredict: ~13 vs ~23 ns per call in throughput, ~27 vs ~31 ns latency on
// the development machine. The closed-form IK makes ~22 atan2 calls per pose. Not public API.
#pragma once

#include <algorithm>
#include <cmath>

namespace screwkit::detail {

/// atan2(y, x) by octant reduction to t = min/max ∈ [0, 1], t = c + δ with c = k/8 nearest,
/// atan t = atan c + atan u, u = (t − c)/(1 + c t), |u| ≤ 1/16, and a degree-11 odd polynomial
/// (least-squares fit on [0, 0.0656], error 3e-19); zeros, infinities, NaN and extreme scales go to
/// std::atan2, so the IEEE special cases are unchanged. Errors come from rounding c·max and the
/// divisions (no FMA in a generic x86-64 build).
inline double atan2(double y, double x) noexcept {
  // atan(k/8) = kAtanHi[k] + kAtanLo[k]
  static constexpr double kAtanHi[9] = {0.0,
                                        0.12435499454676144,
                                        0.24497866312686414,
                                        0.35877067027057225,
                                        0.4636476090008061,
                                        0.5585993153435624,
                                        0.6435011087932844,
                                        0.7188299996216245,
                                        0.7853981633974483};
  static constexpr double kAtanLo[9] = {0.0,
                                        -3.1253241424539383e-18,
                                        1.0698755618734451e-17,
                                        -2.4623815582638635e-17,
                                        2.2698777452961687e-17,
                                        -5.4556305485916264e-18,
                                        1.5834785051444286e-17,
                                        -2.1478388444456983e-17,
                                        3.061616997868383e-17};
  constexpr double kPio4Hi = 0.7853981633974483, kPio4Lo = 3.061616997868383e-17;
  const double ax = std::abs(x), ay = std::abs(y);
  const double num = std::min(ax, ay), den = std::max(ax, ay);
  if (!(den > 1e-300 && den < 1e300 && ay == ay)) return std::atan2(y, x);  // ay == ay: y is not NaN
  // k = round(8 num/den) by comparisons with the midpoints (2j − 1)/16: no division on the critical path
  int k = 0;
  for (int j = 1; j <= 8; ++j) k += static_cast<int>(num > (0.125 * j - 0.0625) * den);
  const double c = 0.125 * k;
  const double u = (num - c * den) / (den + c * num), s = u * u, s2 = s * s;
  // Estrin's scheme for u (1 + s P(s)), P of degree 4
  const double p = u + u * s *
                           ((-0.3333333333333305 + s * 0.19999999999078225) +
                            s2 * ((-0.14285713304356742 + s * 0.1111065380217993) - s2 * 0.0899393079437302));
  // atan2 = K π/4 + σ atan(num/den) with (K, σ) = (0, +), (2, −) if |y| > |x|, (4, −) if x < 0, (2, +) if
  // both; looked up by index, since random quadrants would mispredict branches.
  static constexpr double kQuarters[4] = {0.0, 2.0, 4.0, 2.0}, kSigma[4] = {1.0, -1.0, -1.0, 1.0};
  const int quadrant = static_cast<int>(ay > ax) + 2 * static_cast<int>(x < 0.0);
  const double quarters = kQuarters[quadrant], sigma = kSigma[quadrant];
  const double big = quarters * kPio4Hi, small = sigma * kAtanHi[k];
  const double hi = big + small;
  const double err = (big - hi) + small;  // exact (Fast2Sum: |big| ≥ |small| or big = 0)
  const double r = hi + (err + quarters * kPio4Lo + sigma * (kAtanLo[k] + p));
  return std::copysign(r, y);
}

}  // namespace screwkit::detail
