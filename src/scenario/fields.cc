// The scenario's field table: each key once, with its member, type, default (the spec
// struct's member initialiser, or the table's pos/vel for dof-sized values), unit, range and
// doc, and the constraints between keys right after the keys they involve. The loader, the
// emitter, the difference, the schema and the doc's key tables are all derived from here.
//
// To add a key: one line in the section's visit_* function below (and the member in its
// room's spec struct); regenerate docs/scenarios.md (docs/architecture.md says how).
#include "scenario/fields.h"

#include <regex>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "common/numfmt.h"
#include "scenario/convert.h"
#include "scenario/yaml_tree.h"

namespace phrisim::scenario_detail {

const char* const kExtendsKey = "extends";
const char* const kSweepKey = "sweep";

namespace {

Size dof_size(int n) { return Size{n, 1, "plant.dof = " + std::to_string(n)}; }
Size state_size(int n) { return Size{2 * n, 2, "2 * plant.dof = " + std::to_string(2 * n)}; }

const char* const kSafeName = "(expected letters, digits, _ . -)";

void visit_plant(FieldVisitor& v, Plant& p) {
  int n = p.M.size() ? p.dof() : 1;
  v.integer("dof", n, 1, 6, {"", "Not inferred from the matrices."});
  const Size nn = dof_size(n);
  v.matrix("M", p.M, nn, Definite::spd, 10.0, 0.0, {"kg"});
  v.matrix("D", p.D, nn, Definite::psd, 25.0, 0.0, {"N s/m"});
  v.matrix("K", p.K, nn, Definite::psd, 0.0, 0.0, {"N/m"});
}

void visit_task(FieldVisitor& v, TaskSpec& t, int n) {
  const Size n2 = state_size(n);
  v.state_vector("z0", t.z0, n2, 0.0, {"m, m/s", "the start state"});
  v.reference("ref_h", t.ref_h, t.ref_h_traj, n2, 1.0,
              {"m, m/s", "the human's target (paper: `[1, 0]`), or a moving one"});
  v.reference("ref_r", t.ref_r, t.ref_r_traj, n2, 0.5,
              {"m, m/s", "the robot's target (paper: `[0.5, 0]`), or a moving one"});
  v.optional_number("feedforward", t.feedforward, Range::nonneg,
                    {"",
                     "moving references: the fraction of the reference's inverse dynamics "
                     "the players add (0 = feedback only, as Li et al. 2019)",
                     "1"});
  v.vector_schedule("ref_h_schedule", t.ref_h_schedule, n2, "ref_h", Range::positive,
                    {"s; m, m/s", "the human's target from each t on (see below)", "`[]` (none)"});
  v.check([&](const CheckContext& k) {
    if (t.moving() && !t.ref_h_schedule.empty())
      k.fail(k.node("ref_h_schedule"),
             "task.ref_h_schedule cannot be combined with a moving task.ref_h or task.ref_r "
             "(a trajectory)");
  });
}

void visit_weights(FieldVisitor& v, Weights& w, int n) {
  const Size nn = dof_size(n), n2 = state_size(n);
  v.matrix("Qhh", w.Qhh, n2, Definite::psd, 1.0, 1e-4, {});
  v.matrix("Qhr", w.Qhr, n2, Definite::psd, 0.0, 0.0, {});
  v.matrix("Qrh", w.Qrh, n2, Definite::psd, 0.0, 0.0, {});
  v.matrix("Qrr", w.Qrr, n2, Definite::psd, 1.0, 1e-4, {});
  v.matrix("Rh", w.Rh, nn, Definite::spd, 5e-4, 0.0, {});
  v.matrix("Rr", w.Rr, nn, Definite::spd, 5e-4, 0.0, {});
  v.matrix("Rhr", w.Rhr, nn, Definite::psd, 0.0, 0.0,
           {"", "NCGT cross weight (the human's cost of the robot's effort); 0 = none"});
  v.matrix("Rrh", w.Rrh, nn, Definite::psd, 0.0, 0.0,
           {"", "NCGT cross weight (the robot's cost of the human's effort); 0 = none"});
}

void visit_arbitration(FieldVisitor& v, ArbitrationSpec& a) {
  std::string law = a.law;
  v.choice("law", law, {"force"}, {});
  a.law = law;
  v.number("gain", a.gain, Range::nonneg, Inf::no, {"1/(N s)"});
  v.number("alpha_min", a.alpha_min, Range::open01, Inf::no, {});
  v.number("alpha_max", a.alpha_max, Range::open01, Inf::no, {"", "`>= alpha_min`"});
  v.number("rate_limit", a.rate_limit, Range::positive, Inf::allowed, {"1/s"});
  v.check([&](const CheckContext& k) { k.report("controller.arbitration", check(a)); });
}

void visit_switching(FieldVisitor& v, SwitchingSpec& s) {
  v.game("human_leads", s.human_leads, {});
  v.game("robot_leads", s.robot_leads,
         {"",
          "with `type: switching` it must differ from "
          "`human_leads`"});
  v.number("threshold", s.threshold, Range::open01, Inf::no, {});
  v.number("hysteresis", s.hysteresis, Range::nonneg, Inf::no,
           {"", "a half-width; `threshold +- hysteresis` inside (0, 1)"});
  v.number("blend", s.blend, Range::nonneg, Inf::no, {"s"});
  // The block is read even when not used: its two controllers must differ only with
  // type: switching (visit_controller).
  v.check([&](const CheckContext& k) { k.report("controller.switching", check(s, false)); });
}

void visit_energy_tank(FieldVisitor& v, EnergyTankSpec& t) {
  v.boolean("enabled", t.enabled, {});
  v.number("initial", t.initial, Range::nonneg, Inf::no, {"J", "in [min, max]"});
  v.number("max", t.max, Range::positive, Inf::no, {"J"});
  v.number("min", t.min, Range::nonneg, Inf::no, {"J", "`< max`"});
  v.check([&](const CheckContext& k) { k.report("controller.energy_tank", check(t)); });
}

void visit_sharing(FieldVisitor& v, SharingSpec& s, int n) {
  const Size n2 = state_size(n);
  v.matrix("C", s.C, n2, Definite::psd, 1.0, 0.0,
           {"", "the total weight: the robot's is Q_r = C - Qh_est"});
  v.matrix_schedule("C_schedule", s.C_schedule, n2, Definite::psd, "C", Range::positive,
                    {"s", "C from each t on (piecewise constant)", "`[]` (none)"});
  v.number("update_period", s.update_period, Range::positive, Inf::no,
           {"s", "how often the robot re-solves its gain; a whole multiple of sim.dt"});
  v.choice("human", s.human, {"nash", "best_response"},
           {"",
            "the ideal human's law: the Nash gain at t = 0, or the best response to the "
            "robot's current gain"});
  v.choice("qh_est", s.qh_est, {"diagonal", "full"},
           {"", "the part of Qh_est that Q_r = C - Qh_est uses (Li's code: the diagonal)"});
  v.matrix("gamma", s.gamma, n2, Definite::psd, 1.0, 1.0,
           {"", "the observer's adaptation gain (Li: alpha)"});
  v.matrix("observer_gain", s.observer_gain, n2, Definite::psd, 20.0, 20.0,
           {"1/s", "the observer's Gamma"});
}

void visit_controller(FieldVisitor& v, ControllerSpec& c, int n) {
  std::string type = c.switching ? "switching" : to_string(c.type);
  v.choice("type", type, {"cgt", "lqr", "ncgt", "switching"},
           {"", "with `switching` the typed type is the controller active at t = 0"});
  c.switching = type == "switching";
  if (!c.switching) c.type = *controller_type_from_string(type);
  v.number_or_schedule("alpha", c.alpha, c.alpha_schedule, Range::open01, Range::nonneg,
                       " (an arbitration law goes under controller.arbitration)",
                       {"",
                        "or a schedule `[[t, alpha], ...]` (t >= 0 s, piecewise linear, "
                        "held outside); the typed alpha is then its first value"});
  v.optional_section("arbitration", c.arbitration.enabled,
                     {"", "writing it turns the force law on; needs a number `alpha`", "absent"},
                     [&] { visit_arbitration(v, c.arbitration); });
  v.section("switching", {"", "used when `type: switching`"},
            [&] { visit_switching(v, c.switch_spec); });
  v.optional_section("energy_tank", c.energy_tank.written,
                     {"", "a tank around the robot's effort (docs/safety.md)", "absent"},
                     [&] { visit_energy_tank(v, c.energy_tank); });
  v.optional_section(
      "sharing", c.sharing.enabled,
      {"", "Li et al. 2019's sharing rule (docs/li2019.md); needs `type: ncgt`", "absent"},
      [&] { visit_sharing(v, c.sharing, n); });
  v.check([&](const CheckContext& k) {
    if (c.switching) k.report("controller.switching", check(c.switch_spec));
    c.type = type_at_start(c);
  });
}

// controller.human_model (interface.md "What the robot knows about the human").
void visit_estimator(FieldVisitor& v, EstimatorSpec& e, int n,
                     const char* owner = "controller.human_model") {
  std::string kind = to_string(e.kind);
  v.choice("kind", kind, {"rls", "observer", "force"},
           {"",
            "rls: least squares on u_h = -K_h z + c; observer: Li et al. 2019; force: the "
            "target moved along the integrated measured force"});
  e.kind = kind == "observer" ? EstimatorKind::observer
           : kind == "force"  ? EstimatorKind::force
                              : EstimatorKind::rls;
  v.number("forgetting", e.forgetting, Range::positive, Inf::no,
           {"", "per sample, in (0, 1]; rls, and the information matrix of `identifiable`"});
  v.check([&](const CheckContext& k) { k.report(std::string(owner) + ".estimator", check(e)); });
  v.boolean("directional", e.directional,
            {"", "rls: forget only along the direction each sample informs (no wind-up at rest)"});
  v.number("initial_covariance", e.initial_covariance, Range::positive, Inf::no,
           {"", "rls: P0 = this * I"});
  v.number("jump_threshold", e.jump_threshold, Range::nonneg, Inf::no,
           {"",
            "rls, observer least_squares: a prediction error above this many running RMS resets c "
            "(a new target); 0 = off"});
  const Size n2 = state_size(n);
  v.matrix("gamma", e.gamma_matrix, n2, Definite::psd, 1.0, 1.0,
           {"", "observer: the adaptation gain of Ph_est (a number times I, a diagonal or rows)"});
  v.matrix("observer_gain", e.observer_gain, n2, Definite::psd, 20.0, 20.0,
           {"1/s", "observer: Gamma of the state observer"});
  v.number("bias_gain", e.bias_gain, Range::nonneg, Inf::no,
           {"", "observer: adaptation gain of the intercept c (0: Li's law without one)"});
  std::string update = to_string(e.update);
  v.quiet_choice(
      "update", update, {"gradient", "normalised_gradient", "least_squares"}, "least_squares",
      {"", "observer: Li's gradient, it over 1 + e'e, or least squares on the observer error"});
  e.update = update == "gradient"              ? ObserverUpdate::gradient
             : update == "normalised_gradient" ? ObserverUpdate::normalised_gradient
                                               : ObserverUpdate::least_squares;
  std::string law = e.tracking ? "tracking" : "setpoint";
  v.quiet_choice("law", law, {"setpoint", "tracking"}, "setpoint",
                 {"", "the partner's law: u = -K z + c, or on the tracking error z - r(t) (Li's)"});
  e.tracking = law == "tracking";
  v.number("force_gain", e.force_gain, Range::any, Inf::no,
           {"m/(N s)", "force: the target's speed per newton measured"});
  v.number("identifiable_rcond", e.identifiable_rcond, Range::open01, Inf::no,
           {"", "identifiable while the scaled information matrix's conditioning exceeds it"});
}

void visit_human_model(FieldVisitor& v, HumanModelSpec& h, const Scenario& sc) {
  const int n = sc.dof();
  std::string source = h.estimated ? "estimated" : "known";
  v.choice("source", source, {"known", "estimated"},
           {"", "known: the true ref_h, Qhh, Rh (complete information); estimated: online"});
  h.estimated = source == "estimated";
  v.section("prior", {"", "the robot's first guess"}, [&] {
    v.state_vector("ref_h", h.prior_ref_h, state_size(n), 0.0, {"m, m/s", "", "`task.ref_r`"});
    v.check([&](const CheckContext& k) {
      if (!k.node("ref_h")) h.prior_ref_h = sc.task.ref_r;
    });
    v.number_rows("gain", h.prior_gain, "numbers (K_h, n x 2n)",
                  {"", "K_h, n rows of 2n: [[...], ...] (or one list, row by row)",
                   "the human's LQR gain with Qhh := Qrr, Rh := Rr"});
    v.check([&](const CheckContext& k) {
      // Not written: left empty (and out of the resolved YAML), the policy computes it.
      if (!k.node("gain")) h.prior_gain.clear();
      k.report("controller.human_model", check(h, n));
    });
  });
  v.section("estimator", {"", "how the robot estimates the human's law"},
            [&] { visit_estimator(v, h.estimator, n); });
  v.number("update_period", h.update_period, Range::positive, Inf::no,
           {"s", "a whole multiple of sim.dt: how often the robot re-solves its game"});
  v.number("min_change", h.min_change, Range::nonneg, Inf::no,
           {"",
            "re-solve only when the estimate moved by more than this (relative) since the "
            "last re-solve; 0 = every update_period"});
}

// human.belief.update_period on the step grid (an estimating human, like the robot's
// controller.human_model.update_period in check(ControllerSpec, dt)).
void check_belief_period(const CheckContext& k, const Scenario& s) {
  const BeliefSpec& b = s.human.belief;
  if (b.estimated && !whole_multiple(b.update_period.value_or(0.01), s.sim.dt))
    k.fail(k.first_of(
               {k.node_at({"human", "belief", "update_period"}), k.node_at({"human", "belief"})}),
           "human.belief.update_period must be a whole multiple of sim.dt (got " +
               fmt_double(b.update_period.value_or(0.01)) + " s, dt = " + fmt_double(s.sim.dt) +
               " s)");
}

void visit_noise(FieldVisitor& v, NoiseSpec& s) {
  v.number("std", s.std, Range::nonneg, Inf::no, {"N"});
  std::string kind = s.kind == NoiseSpec::Kind::ou ? "ou" : "white";
  v.choice("kind", kind, {"white", "ou"}, {});
  s.kind = kind == "ou" ? NoiseSpec::Kind::ou : NoiseSpec::Kind::white;
  v.number("tau", s.tau, Range::positive, Inf::no, {"s", "OU correlation time"});
  v.seed("seed", s.seed, {});
}

void visit_belief(FieldVisitor& v, BeliefSpec& b, int n) {
  v.optional_game("type", b.type, {"", "", "the robot's controller"});
  v.optional_number("alpha", b.alpha, Range::open01, {"", "", "the robot's alpha"});
  // source: estimated (interface.md: the human estimates the robot the same way).
  std::string source = b.estimated ? "estimated" : "known";
  v.quiet_choice("source", source, {"known", "estimated"}, "known",
                 {"", "known: the robot's law; estimated: online, and the best response to it"});
  b.estimated = source == "estimated";
  v.optional_section("prior", b.prior_written, {"", "the human's first guess of the robot"}, [&] {
    v.number_rows("gain", b.prior_gain, "numbers (K_r, n x 2n)",
                  {"", "K_r, n rows of 2n (or one list, row by row)",
                   "the robot's LQR gain with Qrr := Qhh, Rr := Rh"});
    v.check([&](const CheckContext& k) {
      if (k.node("gain")) k.report("human", check_belief_prior(b, n));
    });
  });
  v.optional_section("estimator", b.estimator_written, {"", "how the human estimates the robot"},
                     [&] { visit_estimator(v, b.estimator, n, "human.belief"); });
  v.optional_number("update_period", b.update_period, Range::positive,
                    {"s", "a whole multiple of sim.dt: how often the human re-solves", "0.01"});
}

void check_fit(const CheckContext& k, const HumanSpec& h) {
  if (h.model != "ioc" || h.fit.empty()) return;  // no fit: check(HumanSpec) says so
  const YNode* fit = k.node("fit");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(h.fit, ec))
    k.fail(fit, "human.fit: no such file '" + shorten(fit->text) + "' (resolved to " + h.fit +
                    "; expected a fit file written by `phrisim ioc`)");
}

void visit_human(FieldVisitor& v, HumanSpec& h, int n) {
  v.choice("model", h.model, {"ideal", "ioc"}, {});
  v.path("fit", h.fit, {"", "the fit file of `phrisim ioc`; required with `model: ioc`"});
  v.section("noise", {}, [&] { visit_noise(v, h.noise); });
  v.number("delay", h.delay, Range::nonneg, Inf::no, {"s"});
  v.number("lag", h.lag, Range::nonneg, Inf::no, {"s"});
  v.number("saturation", h.saturation, Range::positive, Inf::allowed, {"N"});
  v.number("rate_limit", h.rate_limit, Range::positive, Inf::allowed, {"N/s"});
  v.section("belief", {"", "`{}`: the human believes what the robot runs"},
            [&] { visit_belief(v, h.belief, n); });
  v.quiet_number_or_schedule("gain_scale", h.gain_scale, h.gain_scale_schedule, 1.0,
                             Range::positive, Range::nonneg,
                             {"",
                              "K_h times this, or a schedule `[[t, s], ...]` (piecewise "
                              "linear, held outside): a stiffening arm"});
  v.optional_number(
      "arm_mass", h.arm_mass, Range::nonneg,
      {"kg", "the hand's mass on the handle: the sensor measures u_h - arm_mass a", "0"});
  v.check([&](const CheckContext& k) {
    k.report("human", check(h));
    check_fit(k, h);
  });
}

// sim.output_dt 0 (or absent) means dt: the typed value is always filled in.
void fill_output_dt(SimSpec& s) {
  if (!(s.output_dt > 0)) s.output_dt = s.dt;
}

// sim.axes defaults to [sim.axis] in 1 DOF, else the first n of x, y, z, rx, ry, rz; with more
// than one DOF sim.axis is not used (files that set it for the linear engine stay valid). In
// 1 DOF an axes written without axis sets it (check_axes then asks that the two agree).
void fill_axes(const CheckContext& k, SimSpec& s, int n) {
  static const std::vector<std::string> names = {"x", "y", "z", "rx", "ry", "rz"};
  if (!k.node("axes"))
    s.axes = n == 1 ? std::vector<std::string>{s.axis}
                    : std::vector<std::string>(names.begin(), names.begin() + n);
  else if (n == 1 && !k.node("axis"))
    s.axis = s.axes[0];
}

void visit_sensor(FieldVisitor& v, SensorSpec& s) {
  v.number("noise_std", s.noise_std, Range::nonneg, Inf::no, {"N"});
  v.number("bias", s.bias, Range::any, Inf::no, {"N", "along the task axis"});
  v.number("filter_tau", s.filter_tau, Range::nonneg, Inf::no,
           {"s", "first-order low-pass; 0 = none"});
  v.number("deadband", s.deadband, Range::nonneg, Inf::no, {"N"});
  v.seed("seed", s.seed, {});
}

void visit_sim(FieldVisitor& v, SimSpec& s, int n) {
  v.choice("engine", s.engine, {"linear", "mujoco"}, {});
  v.number("duration", s.duration, Range::positive, Inf::no,
           {"s", "a whole number of `dt` steps (within 1e-9 relative), `duration / dt <= 1e8`"});
  v.number("dt", s.dt, Range::positive, Inf::no, {"s", "`<= duration`"});
  v.number("output_dt", s.output_dt, Range::nonneg, Inf::no,
           {"s", "0 (means `dt`) or a whole multiple of `dt` dividing `duration`", "`dt`"});
  v.check([&](const CheckContext&) { fill_output_dt(s); });
  v.choice("axis", s.axis, {"x", "y", "z"},
           {"", "MuJoCo 1-DOF task axis, base frame; not used with `plant.dof` > 1"});
  v.name_list("axes", s.axes, {"x", "y", "z", "rx", "ry", "rz"}, dof_size(n), "axis",
              {"",
               "the MuJoCo task coordinates (positions m, rotation vector rad; base frame); "
               "in 1 DOF it must agree with `axis`; the linear engine ignores it",
               "`[axis]` in 1 DOF, else the first n of `[x, y, z, rx, ry, rz]`"});
  v.check([&](const CheckContext& k) { fill_axes(k, s, n); });
  v.section("sensor",
            {"",
             "the UR5's wrist force/torque sensor (MuJoCo engine only; the linear engine "
             "measures the human's effort of the previous step exactly and ignores it)"},
            [&] { visit_sensor(v, s.sensor); });
}

void visit_metrics(FieldVisitor& v, MetricsSpec& m, double duration) {
  v.quiet_boolean("energy", m.energy,
                  {"",
                   "power columns P_h, P_r, E_obs (E_tank), summary energy and stability "
                   "(docs/safety.md)"});
  v.number_list(
      "windows", m.windows, "times in (0, sim.duration]",
      {"s", "each in (0, duration], strictly increasing; costs on each [0, T]", "`[duration]`"});
  v.check([&](const CheckContext& k) {
    const YNode* win = k.node("windows");
    if (!win) {
      m.windows = {duration};
      return;
    }
    for (size_t i = 0; i < m.windows.size(); ++i) {
      const YNode& item = win->items[i];
      const std::string p = "metrics.windows[" + std::to_string(i) + "]";
      const double T = m.windows[i];
      if (!(T > 0 && T <= duration))
        k.fail(&item, p + " must be in (0, sim.duration] = (0, " + fmt_double(duration) +
                          "] (got " + shorten(item.text) +
                          "; a shortened run needs its windows too, e.g. --set "
                          "'metrics.windows=[" +
                          fmt_double(duration) + "]')");
      if (i > 0 && !(T > m.windows[i - 1]))
        k.fail(&item, p + ": windows must increase strictly (got " + fmt_double(T) + " after " +
                          fmt_double(m.windows[i - 1]) + ")");
    }
  });
}

void visit_video(FieldVisitor& v, VideoSpec& s) {
  v.boolean("enabled", s.enabled, {});
  v.integer("width", s.width, 16, 8192, {"px", "even (H.264 yuv420p)"});
  v.integer("height", s.height, 16, 8192, {"px", "even"});
  v.number("fps", s.fps, Range::positive, Inf::no, {"1/s", "in [0.1, 1000]"});
  v.choice("camera", s.camera, {"side", "top", "front", "ee", "track", "free"},
           {"",
            "the named cameras of the shipped scenes, `track` (follows the end effector) or "
            "`free`"});
  v.choice("backend", s.backend, {"osmesa", "egl"}, {});
  v.choice("quality", s.quality, {"default", "fast", "high"}, {});
  v.optional_number("force_scale", s.force_scale, Range::positive,
                    {"N/m", "force arrows: N per metre of arrow, one scale for the whole video",
                     "from the run's nominal peak at t = 0"});
  v.check([&](const CheckContext& k) { k.report("video", check(s)); });
}

void check_name(const CheckContext& k, const Scenario& s) {
  const YNode* n = k.node("name");
  if (!n) return;
  if (s.name.empty()) k.fail(n, std::string("name must not be empty ") + kSafeName);
  if (!valid_name(s.name))
    k.fail(n, "name '" + shorten(s.name) +
                  "' is not a safe folder name (expected letters, digits and _ . - only, no "
                  "'..', at most 200 characters)");
  // The names a batch folder keeps for itself (report, plots, markers, writers' temporaries).
  static const std::regex shard_manifest(R"(^shard-\d+-of-\d+\.json(\.part)?$)");
  const bool temporary = s.name.find(".part-") != std::string::npos ||
                         (s.name.size() >= 5 && s.name.ends_with(".part"));
  if (s.name == "report.md" || s.name == "plots" || s.name.front() == '.' || temporary ||
      std::regex_match(s.name, shard_manifest))
    k.fail(n, "name '" + shorten(s.name) +
                  "' is reserved for a batch folder's own files (expected another name: not "
                  "report.md, plots, shard-*-of-*.json, a name starting with '.' or a *.part "
                  "temporary)");
}

}  // namespace

void visit_scenario(FieldVisitor& v, Scenario& s) {
  v.check([&](const CheckContext& k) {
    const YNode* n = k.node("name");
    if (n && n->is_null()) k.fail(n, std::string("name must not be empty ") + kSafeName);
  });
  v.text("name", s.name,
         {"",
          "letters, digits, `_ . -` only; no `..`; not `.`; 1..200 characters; names the "
          "results folder",
          "the file's stem if it is a valid name, else `scenario`"});
  v.check([&](const CheckContext& k) { check_name(k, s); });
  v.text("description", s.description, {"", "free text"});
  v.loader_key(kExtendsKey, "string", {"", "a base scenario, relative to this file", "none"});
  v.section("plant", {}, [&] { visit_plant(v, s.plant); });
  v.section("task", {}, [&] { visit_task(v, s.task, s.dof()); });
  v.section("weights", {}, [&] { visit_weights(v, s.weights, s.dof()); });
  v.section("controller", {}, [&] {
    visit_controller(v, s.controller, s.dof());
    v.optional_section("human_model", s.controller.human_model.enabled,
                       {"", "what the robot knows about the human", "absent (known)"},
                       [&] { visit_human_model(v, s.controller.human_model, s); });
  });
  v.section("human", {}, [&] { visit_human(v, s.human, s.dof()); });
  v.section("sim", {}, [&] { visit_sim(v, s.sim, s.dof()); });
  v.check([&](const CheckContext& k) { k.report("", check(static_cast<const SimSetup&>(s))); });
  v.section("metrics", {}, [&] { visit_metrics(v, s.metrics, s.sim.duration); });
  v.check([&](const CheckContext& k) { k.report("human", check_delay(s.human, s.sim.dt)); });
  v.check([&](const CheckContext& k) { check_belief_period(k, s); });
  v.check([&](const CheckContext& k) { k.report("controller", check(s.controller, s.sim.dt)); });
  v.section("video", {}, [&] { visit_video(v, s.video); });
  v.loader_key(kSweepKey, "map", {"", "dotted key -> list of values (see below)", "none"});
}

}  // namespace phrisim::scenario_detail
