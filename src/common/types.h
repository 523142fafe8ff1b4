// Eigen aliases shared by every room.
#pragma once
#include <limits>

#include <Eigen/Dense>

namespace phrisim {
using Mat = Eigen::MatrixXd;
using Vec = Eigen::VectorXd;
using CVec = Eigen::VectorXcd;

constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace phrisim
