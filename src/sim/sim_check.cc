// The sim room's checks of its setup, each written once: the scenario loader reports them at
// the key they name, the engines and the loop throw them for a setup built in code.
#include <algorithm>
#include <cmath>
#include <string>

#include "common/numfmt.h"
#include "sim/sim_spec.h"

namespace phrisim {

namespace {
constexpr double kMaxSteps = 1e8;
}  // namespace

Problems check_step_grid(const SimSpec& s) {
  const double steps = s.duration / s.dt;
  if (s.dt > s.duration)
    return {{"sim.dt",
             "sim.dt must not exceed sim.duration (got dt = " + fmt_double(s.dt) +
                 " s, duration = " + fmt_double(s.duration) + " s)",
             {"sim.duration"}}};
  if (steps > kMaxSteps)  // a long duration is the likelier mistake: point at it first
    return {{"sim.duration",
             "sim.duration / sim.dt = " + fmt_short(s.duration) + " s / " + fmt_short(s.dt) +
                 " s is " + fmt_short(steps) + " steps (expected at most 1e8)",
             {"sim.dt"}}};
  if (!whole_multiple(s.duration, s.dt))
    return {{"sim.duration",
             "sim.duration must be a whole number of sim.dt steps (got duration / dt = " +
                 fmt_double(steps) + ")",
             {"sim.dt"}}};
  const double out = s.output_dt > 0 ? s.output_dt : s.dt;  // 0 means dt
  if (!whole_multiple(out, s.dt))
    return {{"sim.output_dt",
             "sim.output_dt must be a positive whole multiple of sim.dt, or 0 for sim.dt (got "
             "output_dt / dt = " +
                 fmt_double(out / s.dt) + ")"}};
  if (!whole_multiple(s.duration, out))
    return {{"sim.output_dt",
             "sim.duration must be a whole number of sim.output_dt samples (got duration / "
             "output_dt = " +
                 fmt_double(s.duration / out) + ")"}};
  return {};
}

Problems check_axes(const SimSpec& s, int dof) {
  static const std::vector<std::string> names = {"x", "y", "z", "rx", "ry", "rz"};
  if (dof == 1) {
    if (s.axis != "x" && s.axis != "y" && s.axis != "z")
      return {{"sim.axis", "sim.axis: unknown axis '" + s.axis + "' (expected one of: x, y, z)"}};
    if (s.axes.size() == 1 && s.axes[0] != s.axis)
      return {{"sim.axes", "sim.axes [" + s.axes[0] + "] contradicts sim.axis: " + s.axis +
                               " (expected one of them, or the same axis)"}};
    return {};
  }
  if (static_cast<int>(s.axes.size()) != dof)
    return {{"sim.axes",
             "sim.axes has " + std::to_string(s.axes.size()) +
                 " entries (expected one axis per DOF, plant.dof = " + std::to_string(dof) + ")"}};
  for (size_t i = 0; i < s.axes.size(); ++i) {
    const std::string key = "sim.axes[" + std::to_string(i) + "]";
    if (std::find(names.begin(), names.end(), s.axes[i]) == names.end())
      return {{key, "sim.axes: unknown axis '" + s.axes[i] +
                        "' (expected one of: x, y, z, rx, ry, rz)"}};
    if (std::find(s.axes.begin(), s.axes.begin() + static_cast<long>(i), s.axes[i]) !=
        s.axes.begin() + static_cast<long>(i))
      return {{key, "sim.axes: axis '" + s.axes[i] + "' appears twice"}};
  }
  return {};
}

Problems check_sensor(const SensorSpec& s) {
  auto need = [](bool ok, const char* key, const char* what) {
    return ok ? Problems{}
              : Problems{{std::string("sim.sensor.") + key,
                          std::string("sim.sensor.") + key + " must be " + what}};
  };
  for (Problems p :
       {need(std::isfinite(s.noise_std) && s.noise_std >= 0, "noise_std", ">= 0 (N)"),
        need(std::isfinite(s.bias), "bias", "finite (N)"),
        need(std::isfinite(s.filter_tau) && s.filter_tau >= 0, "filter_tau", ">= 0 (s)"),
        need(std::isfinite(s.deadband) && s.deadband >= 0, "deadband", ">= 0 (N)")})
    if (!p.empty()) return p;
  return {};
}

// Each entry takes effect at its own step, after t = 0 (that target is task.ref_h) and before
// the last sample (whose efforts are never applied: a change there would alter nothing but
// that row).
Problems check_ref_h_schedule(const SimSetup& s) {
  const long steps = std::lround(s.sim.duration / s.sim.dt);
  long prev_k = 0;
  for (size_t i = 0; i < s.task.ref_h_schedule.size(); ++i) {
    const std::string p = "task.ref_h_schedule[" + std::to_string(i) + "]";
    const auto& [t, r] = s.task.ref_h_schedule[i];
    if (r.size() != s.task.ref_h.size() || !r.allFinite())
      return {{p + "[1]", p + " ref_h must be a finite vector of " +
                              std::to_string(s.task.ref_h.size()) + " entries"}};
    const long step = std::isfinite(t) ? ref_h_schedule_step(t, s.sim.dt) : -1;
    if (step < 1)
      return {{p + "[0]", p + " time " + fmt_double(t) +
                              " takes effect at t = 0 (the first step at or after it; expected "
                              "at least sim.dt = " +
                              fmt_double(s.sim.dt) + ", a target from t = 0 is task.ref_h)"}};
    if (step >= steps)
      return {{p + "[0]", p + " time must be at most sim.duration - sim.dt = " +
                              fmt_double(s.sim.duration - s.sim.dt) + " (got " + fmt_double(t) +
                              "; the first step at or after it is the last sample)"}};
    if (i > 0 && step == prev_k)
      return {{p + "[0]", p + " takes effect at the same step as entry " + std::to_string(i - 1) +
                              " (t = " + fmt_double(static_cast<double>(step) * s.sim.dt) +
                              "; expected entries at least sim.dt = " + fmt_double(s.sim.dt) +
                              " apart, the first step at or after t)"}};
    if (step < prev_k) return {{p + "[0]", p + ": schedule times must increase strictly"}};
    prev_k = step;
  }
  return {};
}

Problems check(const SimSetup& s) {
  for (Problems p :
       {check_step_grid(s.sim), check_axes(s.sim, s.dof()), check_sensor(s.sim.sensor)})
    if (!p.empty()) return p;
  return check_ref_h_schedule(s);
}

}  // namespace phrisim
