// What a scenario's `controller:` block says, in the controllers room's own terms: the game
// type, alpha (a number, a schedule or a law) and the switching rule. The scenario composes it;
// the controllers never see a YAML key.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "controllers/game.h"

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

struct ControllerSpec {
  // With switching: the controller active at t = 0 (human leads iff alpha >= threshold).
  ControllerType type = ControllerType::cgt;
  bool switching = false;  // controller.type: switching (then `switch_spec` applies)
  double alpha = 0.5;      // the number (or the schedule's value at t = 0)
  std::vector<std::pair<double, double>> alpha_schedule;  // [[t, alpha], ...]; empty = constant
  ArbitrationSpec arbitration;
  SwitchingSpec switch_spec;
  EnergyTankSpec energy_tank = {};
};

}  // namespace phrisim
