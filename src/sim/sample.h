// One output sample of a run: what trajectory.csv row k and a video frame show.
#pragma once
#include <vector>

#include "common/types.h"
#include "controllers/game.h"

namespace phrisim {

struct Sample {
  double t = 0;
  Vec z;               // [dx; v] (2n): the engine's measured state at t
  Vec u_h, u_r;        // efforts applied over [t, t + dt)
  Vec u_h_nominal;     // the ideal human effort for the robot's game, on the true state
  Vec f_meas;          // the human force as measured (linear engine: = u_h)
  double alpha = 0.5;  // the Pareto weight used by this row's efforts
  ControllerType active = ControllerType::cgt;  // the controller acting (CSV: its number)
  Vec ref_h;                   // the human's target in force for this row's efforts
  Vec ref_r;                   // the robot's target in force (moving references only; else empty)
  Vec shared_ref;              // CGT's shared reference z_ref in force (empty under LQR, NCGT);
                               // filled for video frames only
  std::vector<double> q;       // joint positions (MuJoCo engine; empty otherwise)
  std::vector<double> extras;  // Engine::extra_values() at t
  std::vector<double> safety =
      {};  // metrics.energy: E_obs (and E_tank) at t (LoopOutputs::monitor)
  // controller.human_model: estimated: the robot's estimated human target (2n) and gain
  // (n x 2n), and its own gain in force (n x 2n); empty otherwise.
  Vec refh_est;
  Mat kh_est, kr;
};

}  // namespace phrisim
