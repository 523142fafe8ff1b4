// Eigen aliases shared by every room.
#pragma once
#include <Eigen/Dense>

namespace phrisim {
using Mat = Eigen::MatrixXd;
using Vec = Eigen::VectorXd;
using CVec = Eigen::VectorXcd;
}  // namespace phrisim
