// Test helper: the final state of a linear-engine run, stepped or in closed form.
#pragma once
#include <gtest/gtest.h>

#include "human_models/human.h"
#include "scenario/scenario.h"
#include "sim/linear_engine.h"
#include "sim/loop.h"

namespace phrisim::support {

// Classical RK4 of z' = f(z) over [0, T] in `steps` equal steps: the independent integrator the
// loop tests compare the exact (ZOH, closed-form) solutions with.
template <class F>
Vec rk4(F&& f, Vec z, double T, int steps) {
  const double h = T / steps;
  for (int i = 0; i < steps; ++i) {
    const Vec k1 = f(z), k2 = f(z + 0.5 * h * k1), k3 = f(z + 0.5 * h * k2), k4 = f(z + h * k3);
    z += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return z;
}

// `sc` with sim.dt = dt, an ideal human on gains `k`, run to the end; ok is expected.
inline Vec final_state(const Scenario& sc, const Game& g, const ControllerGains& k, double dt,
                       bool closed) {
  Scenario s = sc;
  s.sim.dt = dt;
  Human human(s.human, g, k, dt);
  LinearEngine e(s.plant, s.task.z0, dt);
  LoopOutputs out;
  const LoopResult r =
      closed ? run_closed_form(s, g, k, human, out) : run_stepped(s, g, k, human, e, out);
  EXPECT_TRUE(r.ok) << r.reason;
  return r.metrics.final_state;
}

}  // namespace phrisim::support
