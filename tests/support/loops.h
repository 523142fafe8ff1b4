// Test helper: the final state of a linear-engine run, stepped or in closed form.
#pragma once
#include <gtest/gtest.h>

#include "human_models/human.h"
#include "scenario/scenario.h"
#include "sim/linear_engine.h"
#include "sim/loop.h"

namespace phrisim::support {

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
