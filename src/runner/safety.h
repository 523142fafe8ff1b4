// The interaction-safety analysis of a scenario (docs/safety.md): the sampled loop as the run
// steps it, its spectral radius and the largest human.gain_scale, the continuous-time
// eigenvalues and the positive-real check of the robot side. Used by `phrisim stability` and
// by summary.json's `stability` (metrics.energy: true).
#pragma once
#include <nlohmann/json.hpp>

#include "human_models/human.h"
#include "scenario/scenario.h"
#include "sim/stability.h"

namespace phrisim {

// The sampled loop of a scenario: the plant with human.arm_mass, the human's law gain (scaled
// by gain_scale at t = 0 in the analysis), its delay and lag, and on the UR5 the one-step
// sensor lag with the sensor filter. `K_r` is the robot's gain at t = 0.
SampledLoop scenario_sampled_loop(const Scenario& sc, const Mat& K_r, const Human& human);

// {spectral_radius, max_gain_scale} (summary.json); max_gain_scale null when unbounded.
nlohmann::ordered_json stability_summary(const Scenario& sc, const Mat& K_r, const Human& human);

// The whole report of `phrisim stability --json`: the summary's two numbers, the gain scale,
// max_gain_scale_continuous, continuous_eigenvalues [[re, im], ...] and positive_real
// {min_re, omega, passive, stable}. Throws RunError when the analysis fails.
nlohmann::ordered_json stability_report(const Scenario& sc);

}  // namespace phrisim
