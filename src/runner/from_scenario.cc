#include "runner/from_scenario.h"

#include <string>
#include <vector>

#include "common/error.h"
#include "controllers/estimated_policy.h"
#include "controllers/sharing.h"
#include "io/ioc_csv.h"
#include "scenario/ioc_fit_file.h"

namespace phrisim {

std::unique_ptr<RobotPolicy> make_robot_policy(const Scenario& sc, const Game& g,
                                               const GainTableOptions& opt) {
  if (sc.controller.sharing.enabled) return make_sharing_policy(sc.controller, g, sc.sim.dt);
  const HumanModelSpec& hm = sc.controller.human_model;
  if (hm.enabled && hm.estimated) {
    // CGT's inverse step on the estimated gain: IOC's weight fit (human_models/ioc.h).
    HumanWeightsFit fit = [](const Game& game, double alpha, const Mat& K_h, const Mat& K_r,
                             Mat& Qhh, Mat& Rh) {
      const WeightFit w = fit_weights(game, ControllerType::cgt, alpha, K_h, K_r);
      Qhh = w.Qhh;
      Rh = w.Rh;
    };
    return std::make_unique<EstimatedPolicy>(g, sc.controller.type, sc.controller.alpha, hm,
                                             sc.sim.dt, std::move(fit));
  }
  std::vector<Vec> later_ref_h;
  for (const auto& entry : sc.task.ref_h_schedule) later_ref_h.push_back(entry.second);
  return make_robot_policy(sc.controller, g, sc.sim.dt, later_ref_h, opt);
}

std::optional<FittedWeights> fitted_weights(const HumanSpec& spec) {
  if (spec.model != "ioc" || spec.fit.empty()) return std::nullopt;
  return read_fitted_weights(spec.fit);
}

IocFit fit_ioc_from_csv(const std::filesystem::path& csv, const Scenario& sc) {
  const std::string where = sc.source_file.empty() ? std::string("scenario") : sc.source_file;
  if (sc.controller.switching)
    throw InputError(where +
                     ": error: ioc needs a fixed game: controller.type must be cgt, "
                     "lqr or ncgt (got switching)");
  if (!sc.controller.alpha_schedule.empty() || sc.controller.arbitration.enabled)
    throw InputError(where + ": error: ioc needs a constant controller.alpha");
  const IocData data = read_ioc_csv(csv);
  const Game game = make_game(sc.plant, sc.weights, sc.task.ref_h, sc.task.ref_r);
  IocOptions opt;
  for (const auto& entry : sc.task.ref_h_schedule) opt.setpoint_changes.push_back(entry.first);
  return fit_ioc(data, game, sc.controller.type, sc.controller.alpha, opt);
}

}  // namespace phrisim
