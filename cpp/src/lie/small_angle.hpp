// Internal: cos and sin of a small angle by their Taylor series (no libm call), for Newton steps
// and offsets from a table of exact angles.
#pragma once

#include <cmath>

namespace screwkit::detail {

/// cos d, sin d for |d| ≤ π/128 to below 1e-25 (|d|¹¹/11!, |d|¹²/12!); std::cos, std::sin beyond.
inline void cos_sin_small(double d, double& c, double& s) noexcept {
  if (std::abs(d) > M_PI / 128) {
    c = std::cos(d), s = std::sin(d);
    return;
  }
  // (products with the reciprocals: no divisions on the critical path)
  const double d2 = d * d;
  s = d * (1.0 - d2 * (1.0 / 6) * (1.0 - d2 * (1.0 / 20) * (1.0 - d2 * (1.0 / 42) * (1.0 - d2 * (1.0 / 72)))));
  c = 1.0 - d2 * 0.5 * (1.0 - d2 * (1.0 / 12) * (1.0 - d2 * (1.0 / 30) * (1.0 - d2 * (1.0 / 56) * (1.0 - d2 * (1.0 / 90)))));
}

}  // namespace screwkit::detail
