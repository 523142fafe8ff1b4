#include "runner/safety.h"

#include <numbers>

#include "common/error.h"
#include "runner/from_scenario.h"
#include "runner/runner.h"
#include "sim/force_sensor.h"

namespace phrisim {

using json = nlohmann::ordered_json;

SampledLoop scenario_sampled_loop(const Scenario& sc, const Mat& K_r, const Human& human) {
  Plant p = sc.plant;
  const double arm_mass = sc.human.arm_mass.value_or(0.0);
  if (arm_mass > 0) p.M += arm_mass * Mat::Identity(p.dof(), p.dof());
  const PlantStateSpace ss = plant_state_space(p);
  SampledLoop L;
  L.A = ss.A;
  L.B = ss.B;
  L.K_h = human.law_gain();
  L.K_r = K_r;
  L.dt = sc.sim.dt;
  L.delay_steps = human.delay_steps();
  L.lag_pole = human.lag_pole();
  L.sensor_lag = sc.sim.engine == "mujoco";
  L.sensor_gain = L.sensor_lag ? ForceSensor::filter_gain(sc.sim.sensor, sc.sim.dt) : 1.0;
  return L;
}

namespace {
json optional_number(const std::optional<double>& x) { return x ? json(*x) : json(nullptr); }
}  // namespace

json stability_summary(const Scenario& sc, const Mat& K_r, const Human& human) {
  const SampledLoop L = scenario_sampled_loop(sc, K_r, human);
  try {
    return {{"spectral_radius", sampled_spectral_radius(L, human.gain_scale(0.0))},
            {"max_gain_scale", optional_number(max_gain_scale_sampled(L))}};
  } catch (const std::exception& e) {
    throw RunError(std::string("stability analysis: ") + e.what());
  }
}

json stability_report(const Scenario& sc) {
  const Game game = scenario_game(sc);
  const ControllerGains robot = solve_scenario_gains(sc, game);
  const Human human(sc.human, game, robot, sc.sim.dt, fitted_weights(sc.human));
  const SampledLoop L = scenario_sampled_loop(sc, robot.K_r, human);
  const double s = human.gain_scale(0.0);
  json r = stability_summary(sc, robot.K_r, human);
  r["gain_scale"] = s;
  r["delay_steps"] = L.delay_steps;
  r["sensor_lag"] = L.sensor_lag;
  try {
    r["max_gain_scale_continuous"] = optional_number(max_gain_scale_continuous(L));
    json eig = json::array();
    const Eigen::VectorXcd ev = continuous_eigenvalues(L, s);
    for (Eigen::Index i = 0; i < ev.size(); ++i) eig.push_back({ev(i).real(), ev(i).imag()});
    r["continuous_eigenvalues"] = eig;
    // Up to the sampled loop's Nyquist frequency pi / dt.
    const PositiveRealResult pr =
        positive_real_check(L.A, L.B, robot.K_r, 1e-3, std::numbers::pi / sc.sim.dt);
    r["positive_real"] = {{"min_re", pr.min_re},
                          {"omega", pr.omega},
                          {"passive", pr.passive()},
                          {"stable", pr.stable}};
  } catch (const std::exception& e) {
    throw RunError(std::string("stability analysis: ") + e.what());
  }
  return r;
}

}  // namespace phrisim
