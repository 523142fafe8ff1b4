// The exact linear plant M a + D v + K dx = u_h + u_r, propagated exactly over each step with
// the efforts held (zero-order hold): z_{k+1} = Phi z_k + Gamma (u_h + u_r).
#pragma once
#include "controllers/game.h"
#include "sim/engine.h"

namespace phrisim {

class LinearEngine : public Engine {
 public:
  LinearEngine(const Plant& plant, const Vec& z0, double dt);
  // With the human's hand of `arm_mass` kg on the handle (human.arm_mass): the handle then
  // moves as (M + arm_mass I) a + D v + K dx = u_h + u_r, and f_meas is the force reaching it,
  // u_h - arm_mass * a with a the step's mean acceleration (v_{k+1} - v_k) / dt.
  LinearEngine(const Plant& plant, const Vec& z0, double dt, double arm_mass);

  int dof() const override { return n_; }
  Vec z() const override { return z_; }
  Vec f_meas() const override { return last_u_h_; }
  bool step(const Vec& u_h, const Vec& u_r) override;
  std::string failure_reason() const override { return reason_; }
  bool diverged() const override { return !reason_.empty(); }

 private:
  int n_;
  Mat Phi_, Gamma_;
  Vec z_, last_u_h_;
  std::string reason_;
  double arm_mass_ = 0, dt_ = 0;
};

// exp(F h) for the augmented systems used by the engine, the loop and the metrics.
Mat expm(const Mat& F, double h);

// z' = A z + B u with u held over each step of h: z_{k+1} = Ad z_k + Bd u_k, exactly.
struct ZohSystem {
  Mat Ad, Bd;
};
ZohSystem zoh_discretise(const Mat& A, const Mat& B, double h);

// The state bound beyond which a run counts as diverged.
constexpr double kDivergenceBound = 1e6;

}  // namespace phrisim
