#include "sim/force_sensor.h"

#include <cmath>
#include <string>

#include "common/error.h"

namespace phrisim {

namespace {

const SensorSpec& checked(const SensorSpec& s) {
  throw_problems("", check_sensor(s));  // sim_check.cc, the one definition
  return s;
}

}  // namespace

double ForceSensor::filter_gain(const SensorSpec& spec, double dt) {
  return spec.filter_tau > 0 ? -std::expm1(-dt / spec.filter_tau) : 1.0;
}

ForceSensor::ForceSensor(const SensorSpec& spec, int n, double dt)
    : spec_(checked(spec)),
      noise_(spec.seed),
      gain_(filter_gain(spec, dt)),
      filtered_(Vec::Zero(n)),
      out_(Vec::Zero(n)) {}

const Vec& ForceSensor::read(const Vec& truth) {
  if (truth.size() != out_.size())
    throw RunError("force sensor: " + std::to_string(truth.size()) + " efforts for " +
                   std::to_string(out_.size()) + " components");
  for (Eigen::Index i = 0; i < out_.size(); ++i) {
    double f = truth(i) + spec_.bias;
    if (spec_.noise_std > 0) f += spec_.noise_std * noise_();
    if (spec_.filter_tau > 0) {
      filtered_(i) += gain_ * (f - filtered_(i));
      f = filtered_(i);
    }
    if (spec_.deadband > 0)
      f = std::abs(f) <= spec_.deadband ? 0.0 : f - std::copysign(spec_.deadband, f);
    out_(i) = f;
  }
  return out_;
}

}  // namespace phrisim
