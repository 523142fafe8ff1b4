// The controllers room's checks of its specs, each constraint written once: the scenario
// loader reports them at the key they name (controller.switching.hysteresis, ...), the
// policies throw them in their own terms for a spec built in code. Keys and messages name the
// spec's fields relative to its block, never a YAML path.
#include <algorithm>
#include <cmath>
#include <string>

#include "common/grid.h"
#include "common/numfmt.h"
#include "controllers/controller_spec.h"

namespace phrisim {

Problems check(const SwitchingSpec& s, bool switching) {
  if (!(s.hysteresis >= 0 && std::isfinite(s.hysteresis)))
    return {{"hysteresis", "hysteresis must be >= 0 (got " + fmt_double(s.hysteresis) + ")"}};
  if (!(s.threshold - s.hysteresis > 0 && s.threshold + s.hysteresis < 1))
    return {{"hysteresis",
             "threshold +- hysteresis must stay in (0, 1), else a role is never reached (got "
             "threshold = " +
                 fmt_double(s.threshold) + ", hysteresis = " + fmt_double(s.hysteresis) + ")",
             {"threshold"}}};
  if (!(s.blend >= 0 && std::isfinite(s.blend)))
    return {{"blend", "blend must be >= 0 (got " + fmt_double(s.blend) + ")"}};
  if (switching && s.human_leads == s.robot_leads)
    return {{"robot_leads",
             "human_leads and robot_leads must differ with type: switching (both are " +
                 std::string(to_string(s.human_leads)) + "; nothing to switch)",
             {"human_leads"}}};
  return {};
}

Problems check(const ArbitrationSpec& a) {
  if (a.law != "force") return {{"law", "law: unknown law '" + a.law + "' (expected force)"}};
  for (auto [key, x] : {std::pair{"alpha_min", a.alpha_min}, std::pair{"alpha_max", a.alpha_max}})
    if (!(x > 0 && x < 1))
      return {{key, std::string(key) + " must be in (0, 1) (got " + fmt_double(x) + ")"}};
  if (a.alpha_min > a.alpha_max)
    return {{"alpha_max",
             "alpha_max must be >= alpha_min (got alpha_min = " + fmt_double(a.alpha_min) +
                 ", alpha_max = " + fmt_double(a.alpha_max) + ")",
             {"alpha_min"}}};
  if (!std::isfinite(a.gain)) return {{"gain", "gain must be finite"}};
  if (!(a.rate_limit >= 0)) return {{"rate_limit", "rate_limit must be >= 0"}};
  return {};
}

Problems check(const EnergyTankSpec& t) {
  if (!(t.min < t.max))
    return {
        {"min",
         "min must be < max (got min = " + fmt_double(t.min) + ", max = " + fmt_double(t.max) + ")",
         {"max"}}};
  if (!(t.initial >= t.min && t.initial <= t.max))
    return {{"initial",
             "initial must be in [min, max] = [" + fmt_double(t.min) + ", " + fmt_double(t.max) +
                 "] (got " + fmt_double(t.initial) + ")",
             {"min", "max"}}};
  return {};
}

namespace {

Problems on_grid(const std::string& key, double period, double dt, const std::string& fallback) {
  if (whole_multiple(period, dt)) return {};
  return {{key,
           key + " must be a whole multiple of the time step dt (got " + fmt_double(period) +
               " s, dt = " + fmt_double(dt) + " s)",
           {fallback}}};
}

// What AlphaSource::schedule interpolates: finite times, strictly increasing, alpha in (0, 1).
Problems check_alpha_schedule(const std::vector<std::pair<double, double>>& points) {
  for (size_t i = 0; i < points.size(); ++i) {
    const std::string p = "alpha[" + std::to_string(i) + "]";
    const auto [t, a] = points[i];
    if (!std::isfinite(t)) return {{p + "[0]", p + ": the time must be finite"}};
    if (!(a > 0 && a < 1))
      return {{p + "[1]", p + ": alpha must be in (0, 1) (got " + fmt_double(a) + ")"}};
    if (i > 0 && !(t > points[i - 1].first))
      return {{p + "[0]", p + ": schedule times must increase strictly"}};
  }
  return {};
}

}  // namespace

Problems check(const EstimatorSpec& e) {
  if (!(e.forgetting > 0 && e.forgetting <= 1))
    return {{"forgetting", "forgetting must be in (0, 1] (got " + fmt_double(e.forgetting) + ")"}};
  return {};
}

Problems check(const HumanModelSpec& h, int n) {
  const size_t want = static_cast<size_t>(2 * n * n);
  if (!h.prior_gain.empty() && h.prior_gain.size() != want)
    return {{"prior.gain", "prior.gain must be n x 2n = " + std::to_string(n) + " x " +
                               std::to_string(2 * n) + " (got " +
                               std::to_string(h.prior_gain.size()) + " numbers)"}};
  return {};
}

Problems check(const ControllerSpec& c, double dt) {
  if (Problems p = check_alpha_schedule(c.alpha_schedule); !p.empty()) return p;
  const bool number_alpha = !c.switching && !c.arbitration.enabled && c.alpha_schedule.empty();
  if (c.arbitration.enabled && !c.alpha_schedule.empty())
    return {{"arbitration",
             "arbitration starts from a number alpha (expected a number, not a schedule, in "
             "alpha)"}};
  if (c.sharing.enabled && (c.type != ControllerType::ncgt || !number_alpha))
    return {
        {"sharing", "sharing needs type: ncgt with a number alpha (no arbitration or switching)"}};
  const HumanModelSpec& h = c.human_model;
  if (h.enabled && h.estimated) {
    if (c.sharing.enabled)
      return {{"sharing",
               "sharing runs its own observer: it cannot be combined with human_model.source: "
               "estimated"}};
    if (!number_alpha)
      return {{"human_model.source",
               "human_model.source: estimated needs a fixed game (type cgt, lqr or ncgt and a "
               "constant alpha)",
               {"human_model"}}};
    if (Problems p = on_grid("human_model.update_period", h.update_period, dt, "human_model");
        !p.empty())
      return p;
  }
  if (c.sharing.enabled)
    return on_grid("sharing.update_period", c.sharing.update_period, dt, "sharing");
  return {};
}

ControllerType leading_type(const SwitchingSpec& s, double alpha) {
  return alpha >= s.threshold ? s.human_leads : s.robot_leads;
}

ControllerType type_at_start(const ControllerSpec& c) {
  if (!c.switching) return c.type;
  const double a0 = c.arbitration.enabled
                        ? std::clamp(c.alpha, c.arbitration.alpha_min, c.arbitration.alpha_max)
                        : c.alpha;
  return leading_type(c.switch_spec, a0);
}

}  // namespace phrisim
