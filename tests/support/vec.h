// Vectors and diagonal matrices written as lists, for the tests and benchmarks.
#pragma once
#include <initializer_list>

#include "common/types.h"

namespace phrisim::support {

inline Vec vec(std::initializer_list<double> v) {
  Vec out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out(i++) = x;
  return out;
}

inline Mat diag(std::initializer_list<double> v) { return Mat(vec(v).asDiagonal()); }

}  // namespace phrisim::support
