#include "python/env_core.h"

#include <stdexcept>

namespace phrisim {

EnvCore::EnvCore(Scenario sc, std::shared_ptr<const MujocoScene> ur5)
    : sc_(std::move(sc)), noise_seed_(sc_.human.noise.seed), sensor_seed_(sc_.sim.sensor.seed) {
  opt_.ur5 = std::move(ur5);
  opt_.stepped = true;
}

void EnvCore::reset(std::optional<uint64_t> seed) {
  if (seed) {
    noise_seed_ = *seed;
    sensor_seed_ = *seed + 1;
    episodes_since_seed_ = 0;
  }
  sc_.human.noise.seed = noise_seed_ + episodes_since_seed_;
  sc_.sim.sensor.seed = sensor_seed_ + episodes_since_seed_;
  ++episodes_since_seed_;
  stepper_.reset();  // it refers to the simulation it replaces
  sim_ = std::make_unique<Simulation>(sc_, opt_);
  stepper_ =
      std::make_unique<Stepper>(sc_, sim_->game, *sim_->policy, *sim_->human, *sim_->engine, out_);
}

EnvCore::StepResult EnvCore::step(const Vec& u_r) {
  if (!running()) throw std::logic_error("the episode is over or not started: call reset()");
  StepResult r;
  const bool more = stepper_->advance(u_r);
  r.reward = -stepper_->last_robot_cost();
  if (!more) {
    r.terminated = true;  // stopped before the end: the run failed at this step
    return r;
  }
  if (stepper_->step() == stepper_->steps()) {
    stepper_->advance(stepper_->current().u_r);  // records the last sample, as a run does
    r.truncated = true;
  }
  return r;
}

std::string EnvCore::reason() const { return stepper_ ? stepper_->result().reason : ""; }

}  // namespace phrisim
