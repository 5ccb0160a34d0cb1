// Internal: numbers in error messages (std::to_string prints 6 decimals: 1e-7 would read 0.000000).
#pragma once

#include <cstdio>
#include <string>

namespace screwkit::detail {

/// x with 10 significant digits.
inline std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

}  // namespace screwkit::detail
