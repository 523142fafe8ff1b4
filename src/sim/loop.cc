#include "sim/loop.h"

#include <cmath>

#include "common/error.h"
#include "sim/linear_engine.h"

namespace phrisim {

long whole_steps(double duration, double dt, const char* what) {
  const double steps = duration / dt;
  const double rounded = std::round(steps);
  if (!(rounded >= 1) || std::abs(steps - rounded) > 1e-9 * std::max(1.0, steps))
    throw InputError(std::string(what) + " is not a whole number of steps (" +
                     std::to_string(duration) + " / " + std::to_string(dt) + ")");
  return static_cast<long>(rounded);
}

namespace {

// Step indices nearest to the frame times.
std::vector<long> frame_steps(const std::vector<double>& times, double dt) {
  std::vector<long> steps;
  steps.reserve(times.size());
  for (double t : times) steps.push_back(std::lround(t / dt));
  return steps;
}

bool stop_requested(const LoopOutputs& out, double t, LoopResult& r) {
  if (!out.stop || out.stop->load(std::memory_order_relaxed) == 0) return false;
  r.ok = false;
  r.interrupted = true;
  r.reason =
      "interrupted by signal " + std::to_string(out.stop->load()) + " at t = " + std::to_string(t);
  return true;
}

void finish_metrics(LoopResult& r, const PositionRecord& pos, double out_dt,
                    const Vec& final_state) {
  settling_and_overshoot(pos, out_dt, r.metrics.settling_time, r.metrics.overshoot_pct);
  r.metrics.final_state = final_state;
}

}  // namespace

LoopResult run_stepped(const Scenario& sc, const Game& game, const ControllerGains& robot,
                       Human& human, Engine& engine, const LoopOutputs& out) {
  FixedPolicy policy(robot);
  return run_stepped(sc, game, policy, human, engine, out);
}

LoopResult run_stepped(const Scenario& sc, const Game& game, RobotPolicy& robot, Human& human,
                       Engine& engine, const LoopOutputs& out) {
  const double dt = sc.sim.dt;
  const long steps = whole_steps(sc.sim.duration, dt, "sim.duration");
  const long stride = whole_steps(sc.output_dt(), dt, "sim.output_dt");
  const int n = engine.dof();
  StepCostIntegrator costs(game, dt, sc.metrics.windows);
  const std::vector<long> frames = frame_steps(out.frame_times, dt);
  size_t next_frame = 0;

  LoopResult result;
  PositionRecord positions(n);  // bounded memory: spilled to a temporary file on long runs
  Sample s;
  Vec u_h_prev = Vec::Zero(n);
  for (long k = 0; k <= steps; ++k) {
    s.t = static_cast<double>(k) * dt;
    s.z = engine.z();
    robot.update(k, s.t, s.z, u_h_prev);
    if (robot.gains_changed()) human.set_robot_gains(robot.gains());
    s.alpha = robot.alpha();
    s.active = robot.active();
    s.u_h = human.effort(s.z);
    s.u_h_nominal = human.nominal(s.z);
    s.u_r = robot.effort(s.z);
    u_h_prev = s.u_h;
    s.f_meas = engine.f_meas();
    const bool is_output = k % stride == 0;
    const bool is_frame = next_frame < frames.size() && frames[next_frame] == k;
    if (is_output || is_frame) {
      s.q = engine.joint_positions();
      s.extras.clear();
      engine.extra_values(s.extras);
    }
    if (is_output) {
      positions.append(s.z.data());
      if (out.on_output) out.on_output(s);
    }
    while (next_frame < frames.size() && frames[next_frame] == k) {
      if (out.on_frame) out.on_frame(s);
      ++next_frame;
    }
    result.t_end = s.t;
    if (k == steps) break;
    if (stop_requested(out, s.t, result)) break;
    if (!s.u_h.allFinite() || !s.u_r.allFinite()) {
      result.ok = false;
      result.reason = "an effort became NaN or infinite at t = " + std::to_string(s.t);
      break;
    }
    costs.add_step(k, s.z, s.u_h, s.u_r, s.u_h_nominal);
    if (!engine.step(s.u_h, s.u_r)) {
      result.ok = false;
      result.reason = engine.failure_reason() + " (at t = " + std::to_string(s.t + dt) + ")";
      break;
    }
  }
  result.metrics.windows = costs.windows();
  result.metrics.E_u = costs.E_u_total();
  finish_metrics(result, positions, sc.output_dt(), engine.z());
  return result;
}

LoopResult run_closed_form(const Scenario& sc, const Game& game, const ControllerGains& robot,
                           const Human& human, const LoopOutputs& out) {
  const int n = game.dof(), nz = 2 * n;
  const double out_dt = sc.output_dt();
  const long samples = whole_steps(sc.sim.duration, out_dt, "sim.duration");
  const Mat& K_h = human.law_gain();
  const Vec& s_h = human.law_setpoint();
  // v = [z; 1], v' = Fv v with z' = A_cl z + B_h K_h s_h + B_r K_r s_r.
  Mat Fv = Mat::Zero(nz + 1, nz + 1);
  Fv.topLeftCorner(nz, nz) = game.A - game.Bh * K_h - game.Br * robot.K_r;
  Fv.topRightCorner(nz, 1) = game.Bh * K_h * s_h + game.Br * robot.K_r * robot.s_r;
  const Mat E = expm(Fv, out_dt);
  Vec v0(nz + 1);
  v0 << sc.task.z0, 1.0;

  LoopResult result;
  PositionRecord positions(n);
  Sample s;
  s.alpha = robot.alpha;
  s.active = static_cast<int>(robot.type);
  auto fill = [&](double t, const Vec& v) {
    s.t = t;
    s.z = v.head(nz);
    s.u_h = -K_h * (s.z - s_h);
    s.u_h_nominal = human.nominal(s.z);
    s.u_r = robot.u_r(s.z);
    s.f_meas = s.u_h;
  };
  Vec v = v0;
  for (long j = 0; j <= samples; ++j) {
    if (j > 0) v = E * v;  // exact: v(t_j) = exp(Fv t_j) v0, one factor per sample
    fill(static_cast<double>(j) * out_dt, v);
    if (!s.z.allFinite() || s.z.cwiseAbs().maxCoeff() > kDivergenceBound) {
      result.ok = false;
      result.reason = "diverged: |z| exceeded 1e6 at t = " + std::to_string(s.t);
      break;
    }
    positions.append(s.z.data());
    if (out.on_output) out.on_output(s);
    result.t_end = s.t;
    if (j < samples && stop_requested(out, s.t, result)) break;
  }
  for (double t : out.frame_times) {
    if (!out.on_frame || t > result.t_end) break;
    fill(t, expm(Fv, t) * v0);
    out.on_frame(s);
  }
  result.metrics.windows = closed_form_costs(game, robot, K_h, s_h, sc.task.z0, sc.metrics.windows);
  result.metrics.E_u = 0.0;  // the ideal human's effort is its nominal effort
  finish_metrics(result, positions, out_dt, s.z);
  if (!result.ok) result.metrics.final_state = s.z;
  return result;
}

}  // namespace phrisim
