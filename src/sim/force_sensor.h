// A force/torque sensor's imperfections on the true efforts along the task axes (Eigen only):
// per component, in this order, a constant bias, white Gaussian noise, a first-order low-pass
// filter (exact for a reading held over the step) and a deadband that zeroes small readings
// and shifts larger ones towards zero, so the reading stays continuous.
#pragma once
#include "common/gaussian.h"
#include "common/types.h"
#include "sim/sim_spec.h"

namespace phrisim {

class ForceSensor {
 public:
  // n components read every dt seconds. Throws InputError naming the sim.sensor key of a bad
  // setting (negative or non-finite noise, filter time constant or deadband; non-finite bias).
  ForceSensor(const SensorSpec& spec, int n, double dt);

  // One reading from the true efforts (n). The filter starts at rest (a zero reading), like
  // the sensor; the noise draws one portable Gaussian per component and reading (common/
  // gaussian.h), so a seed gives the same readings on every platform.
  const Vec& read(const Vec& truth);

  const Vec& reading() const { return out_; }
  const SensorSpec& spec() const { return spec_; }
  int dof() const { return static_cast<int>(out_.size()); }
  // The filter's gain per step, 1 - exp(-dt / filter_tau); 1 without a filter.
  double filter_gain() const { return gain_; }
  // The same for a sensor of `spec` read every dt seconds (the stability analysis's lag).
  static double filter_gain(const SensorSpec& spec, double dt);

 private:
  SensorSpec spec_;
  Gaussian noise_;
  double gain_ = 1;
  Vec filtered_, out_;
};

}  // namespace phrisim
