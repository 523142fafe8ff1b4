// A moving reference (task.ref_h / task.ref_r given as a trajectory): position, velocity and
// acceleration of each of the n position coordinates at time t. Eigen only.
//   sine:      p = offset + amplitude sin(2 pi frequency t + phase)
//   multisine: p = sum_j amplitude_j sin(2 pi t / period_j + phase_j)
//   min_jerk:  p = from + (to - from) s(tau), tau = clamp((t - t0) / duration, 0, 1),
//              s = 10 tau^3 - 15 tau^4 + 6 tau^5 (held at `from` before t0, at `to` after)
//   table:     rows (t, p_1..p_n), linear interpolation (velocity: the segment's slope,
//              acceleration 0), held at the first / last row outside the table's times.
// Every parameter holds one value per coordinate (a scalar in a file means that value for all).
#pragma once
#include <string>
#include <vector>

#include "common/types.h"

namespace phrisim {

struct RefTrajectory {
  enum class Kind { sine, multisine, min_jerk, table };
  Kind kind = Kind::sine;
  // sine
  Vec amplitude, frequency, phase, offset;  // n each; frequency in Hz, phase in rad
  // multisine
  struct Term {
    Vec amplitude, period, phase;  // n each; period in s
  };
  std::vector<Term> terms;
  // min_jerk
  Vec from, to;
  double t0 = 0, duration = 1;
  // table
  std::string file;       // as resolved by the loader (absolute)
  std::vector<double> t;  // strictly increasing
  Mat values;             // t.size() x n
};

struct RefPoint {
  Vec p, v, a;  // n each
};

const char* to_string(RefTrajectory::Kind k);  // "sine" | "multisine" | "min_jerk" | "table"

// The number of coordinates (n): the size of the kind's parameters.
int ref_dof(const RefTrajectory& r);
RefPoint eval_ref(const RefTrajectory& r, double t);
// z_ref(t) = [p; v] (2n).
Vec ref_state(const RefTrajectory& r, double t);

// Reads a table file: a header line `t,<name>,...` then rows of n + 1 numbers (comma
// separated, blank lines and lines starting with # skipped), times strictly increasing, at
// least two rows. Read through common/bounded_read (64 MiB). Throws InputError naming
// FILE:LINE:COL of the bad entry (FILE alone when it cannot be read).
RefTrajectory read_ref_table(const std::string& path, int n);

}  // namespace phrisim
