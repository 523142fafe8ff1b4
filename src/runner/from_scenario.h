// What a whole Scenario makes of the rooms' pieces: the robot's policy, the human's fitted
// weights and the IOC fit of recorded data. These take a Scenario, so they live here, above
// the rooms (controllers/, human_models/ and sim/ never see a Scenario).
#pragma once
#include <filesystem>
#include <memory>
#include <optional>

#include "controllers/arbitration.h"
#include "human_models/human_spec.h"
#include "human_models/ioc.h"
#include "scenario/scenario.h"

namespace phrisim {

// FixedPolicy when alpha never changes (a number, a constant schedule, a law that cannot move)
// -- for switching, the controller the threshold picks at t = 0 -- else ArbitratedPolicy or
// SwitchingPolicy. Throws RunError when a controller (or a gain-table node) cannot be solved.
std::unique_ptr<RobotPolicy> make_robot_policy(const Scenario& sc, const Game& g,
                                               const GainTableOptions& opt = {});

// With human.model: ioc, the weights of human.fit (read_ioc_fit; throws InputError at the fit
// file's FILE:LINE:COL); otherwise none.
std::optional<FittedWeights> fitted_weights(const HumanSpec& spec);

// For `phrisim ioc`: reads the CSV and takes the plant, game, alpha and robot weights from `sc`.
IocFit fit_ioc_from_csv(const std::filesystem::path& csv, const Scenario& sc);

}  // namespace phrisim
