// Li et al. 2019's sharing rule as a robot policy (docs/li2019.md): the robot estimates the
// human's value matrix Ph with Li's observer (controllers/human_estimator.h, kind observer),
// and every update_period re-solves its own gain as the best response to the estimated human
// gain L_h,est = R_h^-1 B' Ph with the weight Q_r = C(t) - Qh_est, where
// Qh_est = -Ac' Ph - Ph Ac + Ph B R_h^-1 B' Ph, Ac = A - B L_r (the human's cost implied by the
// estimate): P_r = CARE(A - B L_h,est, B, Q_r, R_r), L_r = R_r^-1 B' P_r. NCGT game only; the
// players' own costs are NCGT's (human: alpha Qhh, Rh; robot: (1 - alpha) Qrr, Rr). Eigen only.
#pragma once
#include <memory>

#include "controllers/controller_spec.h"
#include "controllers/robot_policy.h"

namespace phrisim {

// `g` is the scenario's game (its NCGT solution at controller.alpha gives the human's Nash law
// for `human: nash`). Throws InputError for a bad spec (sizes, C_schedule times, the period not
// a whole multiple of dt) and RunError when the game at t = 0 cannot be solved.
std::unique_ptr<RobotPolicy> make_sharing_policy(const ControllerSpec& c, const Game& g, double dt);

}  // namespace phrisim
