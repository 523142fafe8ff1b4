// The admittance (impedance) law of the robot: M a + D v + K x = f, integrated exactly over
// each step with f held constant (zero-order hold), for n = 1..6 task DOF with full matrices.
// With f = u_h + u_r it reproduces the linear plant of math.md sample for sample, so the robot's
// reference moves exactly as the linear model does for the force it measures.
// Kept apart from the simulator and parameter handling (as ros2's admittance_controller does).
#pragma once
#include "common/types.h"

namespace phrisim {

class Admittance {
 public:
  // M symmetric positive definite, D and K n x n, all finite; dt > 0. Throws InputError naming
  // the bad argument.
  Admittance(const Mat& M, const Mat& D, const Mat& K, double dt);

  // Back to rest at the origin, or to the given state.
  void reset();
  void reset(const Vec& x, const Vec& v);

  // Advances one step with `force` (n) held over it; returns the new state [x; v] (2n).
  const Vec& update(const Vec& force);

  int dof() const { return n_; }
  double dt() const { return dt_; }
  const Vec& state() const { return s_; }
  auto position() const { return s_.head(n_); }
  auto velocity() const { return s_.tail(n_); }
  // s_{k+1} = Ad s_k + Bd f_k (exact discretisation).
  const Mat& Ad() const { return Ad_; }
  const Mat& Bd() const { return Bd_; }

 private:
  int n_ = 0;
  double dt_ = 0;
  Mat Ad_, Bd_;
  Vec s_, next_;
};

}  // namespace phrisim
