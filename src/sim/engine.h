// The engines (exact linear plant, MuJoCo UR5) behind one small interface. An engine never
// sees a controller or a human model: the loop hands it efforts and reads back what a robot's
// sensors would report.
#pragma once
#include <string>
#include <vector>

#include "common/types.h"

namespace phrisim {

class Engine {
 public:
  virtual ~Engine() = default;

  virtual int dof() const = 0;
  // The state the controllers and the human perceive at the current time: z = [dx; v], the
  // displacement from the start pose and the velocity along the task axes.
  virtual Vec z() const = 0;
  // The human force as the robot measures it (the admittance law's input). The linear engine
  // returns the last applied u_h.
  virtual Vec f_meas() const = 0;

  // Advances by one step (the scenario's sim.dt) with the human's force u_h and the robot's
  // virtual effort u_r held over the step. Returns false when the run must stop (NaN,
  // divergence, workspace or joint limit); failure_reason() then says why.
  virtual bool step(const Vec& u_h, const Vec& u_r) = 0;
  virtual std::string failure_reason() const { return {}; }
  // True when the failure was the state's divergence (|z| > kDivergenceBound, NaN).
  virtual bool diverged() const { return false; }

  // Engine-specific columns appended to trajectory.csv (e.g. q_1..q_6, f_meas_1) and their
  // values at the current time, in the same order.
  virtual std::vector<std::string> extra_columns() const { return {}; }
  virtual void extra_values(std::vector<double>& /*out*/) const {}

  // Joint positions of the arm (for video frames); empty for engines without one.
  virtual std::vector<double> joint_positions() const { return {}; }

  // Warnings collected so far (e.g. from MuJoCo's handlers), for the log and the summary.
  virtual std::vector<std::string> warnings() const { return {}; }
};

}  // namespace phrisim
