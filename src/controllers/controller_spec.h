// What a scenario's `controller:` block says, in the controllers room's own terms: the game
// type, alpha (a number, a schedule or a law) and the switching rule. The scenario composes it;
// the controllers never see a YAML key.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "common/problem.h"
#include "common/types.h"
#include "controllers/game.h"
#include "controllers/human_estimator.h"

namespace phrisim {

// controller.alpha may be a number, a schedule [[t, alpha], ...] or driven by a law.
struct ArbitrationSpec {
  bool enabled = false;  // true when controller.arbitration is given
  std::string law = "force";
  double gain = 0.02;  // 1/(N s)
  double alpha_min = 0.05;
  double alpha_max = 0.95;
  double rate_limit = 0.5;  // 1/s
};

struct SwitchingSpec {
  ControllerType human_leads = ControllerType::cgt;
  ControllerType robot_leads = ControllerType::ncgt;
  double threshold = 0.5;
  double hysteresis = 0.05;  // half-width
  double blend = 0.1;        // s
};

// controller.energy_tank (Ferraguti 2015, Franken 2011; math.md): the robot's effort may inject
// only the energy the tank holds above `min`; the tank fills with the energy the robot's effort
// absorbs, up to `max`. J.
struct EnergyTankSpec {
  bool written = false;  // true when controller.energy_tank is given
  bool enabled = false;
  double initial = 1.0;
  double max = 2.0;
  double min = 0.01;
};

// controller.sharing (Li et al. 2019's sharing rule, docs/li2019.md): the robot estimates the
// human's Ph with Li's observer and re-solves its gain every update_period with the weight
// Q_r = C(t) - Qh_est. NCGT only.
struct SharingSpec {
  bool enabled = false;  // true when controller.sharing is given
  Mat C;                 // 2n x 2n, the total weight at t = 0
  // [[t, C], ...]: C from t on (piecewise constant; `C` before the first).
  std::vector<std::pair<double, Mat>> C_schedule;
  double update_period = 0.001;     // s, a whole multiple of sim.dt
  std::string human = "nash";       // the ideal human's law: nash (fixed) | best_response
  std::string qh_est = "diagonal";  // Qh_est as used in Q_r: diagonal (Li's code) | full
  Mat gamma;                        // 2n x 2n: the observer's adaptation gain
  Mat observer_gain;                // 2n x 2n: the observer's Gamma
};

// What the robot knows about the human (controller.human_model; interface.md): the true law
// (known, the paper's complete information) or an online estimate from the state and f_meas.
struct HumanModelSpec {
  bool enabled = false;            // the section is written
  bool estimated = false;          // source: estimated
  Vec prior_ref_h;                 // 2n; the loader fills in task.ref_r when not written
  std::vector<double> prior_gain;  // n x 2n row-major; the loader fills in the human's LQR gain
                                   // with Qhh := Qrr, Rh := Rr when not written
  EstimatorSpec estimator;
  double update_period = 0.01;  // s, a whole multiple of sim.dt
  // A re-solve only when the estimate moved by more than this (relative: ||dK_h|| / ||K_h||,
  // |ds_h| / (|s_h| + 1 mm)) since the last one; 0 = every update_period.
  double min_change = 1e-6;
};

struct ControllerSpec {
  // With switching: the controller active at t = 0 (human leads iff alpha >= threshold).
  ControllerType type = ControllerType::cgt;
  bool switching = false;  // controller.type: switching (then `switch_spec` applies)
  double alpha = 0.5;      // the number (or the schedule's value at t = 0)
  std::vector<std::pair<double, double>> alpha_schedule;  // [[t, alpha], ...]; empty = constant
  ArbitrationSpec arbitration;
  SwitchingSpec switch_spec;
  EnergyTankSpec energy_tank = {};
  SharingSpec sharing;
  HumanModelSpec human_model;
};

// The room's checks of its specs (controller_check.cc), each constraint written once. Keys are
// relative to the spec's block (the loader reports them at controller.switching.KEY, ...) and
// messages name fields relative to it; the policies throw them for a spec built in code.
// `switching`: the rule is used (type: switching), so its two controllers must differ.
Problems check(const SwitchingSpec& s, bool switching = true);
Problems check(const ArbitrationSpec& a);
Problems check(const EnergyTankSpec& t);
// Keys relative to the human_model block: the prior gain's size for n DOF.
Problems check(const HumanModelSpec& h, int n);
// Keys relative to the controller block: the alpha schedule's shape, what type, alpha,
// arbitration, switching, sharing and the human model allow together, and the update periods
// on the grid of the time step `dt`.
Problems check(const ControllerSpec& c, double dt);

// The controller a switching rule runs at `alpha` (interface.md: the human leads iff
// alpha >= threshold).
ControllerType leading_type(const SwitchingSpec& s, double alpha);
// The controller active at t = 0: `type`, or with switching the one the rule picks at the
// first alpha (clamped to [alpha_min, alpha_max] under a law).
ControllerType type_at_start(const ControllerSpec& c);

}  // namespace phrisim
