// What a scenario's `human:` block says, in the human room's own terms: the model, its noise,
// delay, lag, limits and belief. The scenario composes it; the human never sees a YAML key.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/problem.h"
#include "common/types.h"
#include "controllers/game.h"
#include "controllers/human_estimator.h"

namespace phrisim {

struct NoiseSpec {
  double std = 0.0;  // N
  enum class Kind { white, ou } kind = Kind::white;
  double tau = 0.1;  // s, OU correlation time
  uint64_t seed = 1;
};

struct BeliefSpec {
  std::optional<ControllerType> type;  // default: the robot's controller
  std::optional<double> alpha;         // default: the robot's alpha
  // source: estimated: the human is not told the robot's law; it estimates u_r = -K_r z + c_r
  // online from the state and the robot's effort, and every update_period plays its best
  // response to the estimate (the CARE on (A - B_r K_r, B_h, Q_h + K_r' R_hr K_r, R_h), Q_h
  // of its own weights at the belief's alpha), aiming at its own target (Li et al. 2019).
  bool estimated = false;
  std::vector<double> prior_gain;  // K_r, n x 2n row-major; empty = the LQR gain of Qhh, Rh
  EstimatorSpec estimator;
  std::optional<double> update_period;  // s, a whole multiple of dt (nullopt: 0.01)
  bool prior_written = false, estimator_written = false;  // the sections are written
};

struct HumanSpec {
  std::string model = "ideal";  // ideal | ioc
  std::string fit;  // with model: ioc; absolute path (resolved relative to the file it was
                    // written in; a --set value relative to the working directory); "" = none
  NoiseSpec noise;
  double delay = 0.0;        // s
  double lag = 0.0;          // s
  double saturation = kInf;  // N
  double rate_limit = kInf;  // N/s
  BeliefSpec belief;
  // The stiffening arm: the law's gain K is multiplied by gain_scale, or by the piecewise linear
  // schedule [[t, s], ...] (held outside its times) when one is given.
  double gain_scale = 1.0;
  std::vector<std::pair<double, double>> gain_scale_schedule = {};
  // kg: the hand's mass carried by the handle; the force reaching the handle (and the sensor)
  // is u_h - arm_mass * a. The engines read it (nullopt = 0).
  std::optional<double> arm_mass = std::nullopt;
};

// The gain scale at time t (the schedule interpolated linearly, held outside).
double gain_scale_at(const HumanSpec& h, double t);

// The weights an IOC fit gives the human (model: ioc): they replace the scenario's Qhh and Rh.
// Read from the fit file by the scenario room (scenario/ioc_fit_file.h); `source` names the
// file, for messages.
struct FittedWeights {
  Mat Qhh, Rh;
  std::string source;
};

// The human room's checks (human.cc), each constraint written once; keys relative to the
// `human` block. The loader reports the first problem at its key, the Human throws it.
Problems check(const HumanSpec& s);
// The delay against the time step dt: at most 1e7 steps (what the sampled loop can hold).
Problems check_delay(const HumanSpec& s, double dt);
// The belief's prior gain for n DOF (keys relative to the `human` block).
Problems check_belief_prior(const BeliefSpec& b, int n);

}  // namespace phrisim
