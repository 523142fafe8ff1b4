// The step grid's one test, shared by the rooms that put times on it (sim's duration and
// output_dt, the controllers' update periods).
#pragma once
#include <cmath>

namespace phrisim {

// Whole multiple k >= 1 of `step` within 1e-9 relative (false for NaN and infinities).
inline bool whole_multiple(double value, double step) {
  const double r = value / step;
  const double k = std::round(r);
  return k >= 1 && std::abs(r - k) <= 1e-9 * r;
}

}  // namespace phrisim
