#include "sim/loop.h"

#include <cmath>
#include <cstring>

#include "common/error.h"
#include "sim/energy.h"
#include "sim/linear_engine.h"

namespace phrisim {

long whole_steps(double duration, double dt, const char* what) {
  if (!whole_multiple(duration, dt))  // the grid test of the loader's check_step_grid
    throw InputError(std::string(what) + " is not a whole number of steps (" +
                     std::to_string(duration) + " / " + std::to_string(dt) + ")");
  return std::lround(duration / dt);
}

std::vector<RefChange> ref_h_changes(const SimSetup& sc) {
  if (sc.task.ref_h_schedule.empty()) return {};
  (void)whole_steps(sc.sim.duration, sc.sim.dt, "sim.duration");
  throw_problems("", check_ref_h_schedule(sc));
  std::vector<RefChange> changes;
  Vec in_force = sc.task.ref_h;
  for (const auto& [t, r] : sc.task.ref_h_schedule) {
    if (r.size() == in_force.size() &&
        std::memcmp(r.data(), in_force.data(), sizeof(double) * r.size()) == 0)
      continue;
    changes.push_back({ref_h_schedule_step(t, sc.sim.dt), r});
    in_force = r;
  }
  return changes;
}

namespace {

// Step indices nearest to the frame times.
std::vector<long> frame_steps(const std::vector<double>& times, double dt) {
  std::vector<long> steps;
  steps.reserve(times.size());
  for (double t : times) steps.push_back(std::lround(t / dt));
  return steps;
}

void set_shared_ref(Sample& s, const ControllerGains& g) {
  if (g.type == ControllerType::cgt)
    s.shared_ref = g.s_r;
  else
    s.shared_ref.resize(0);
}

// A closed-form output sample at v = [z; 1]: the laws' products write into s's vectors through
// the scratch `dz` (ControllerGains::u_h/u_r's operations, without a heap allocation per sample:
// the samples are most of a closed-form run's work).
void fill_sample(Sample& s, Vec& dz, double t, const Vec& v, const Mat& K_h, const Vec& s_h,
                 const ControllerGains& robot, const Vec& ref_h) {
  s.t = t;
  s.z = v.head(dz.size());
  dz = s.z - s_h;
  s.u_h.noalias() = -K_h * dz;
  dz = s.z - robot.s_h;
  s.u_h_nominal.noalias() = -robot.K_h * dz;  // the ideal human's nominal: the robot game's u_h
  dz = s.z - robot.s_r;
  s.u_r.noalias() = -robot.K_r * dz;
  s.f_meas = s.u_h;
  s.ref_h = ref_h;
  set_shared_ref(s, robot);
}

// The closed form's divergence check (the stepped loop's is the engine's): |z| beyond
// kDivergenceBound or not finite ends the run `diverged` at s.t.
bool diverged_at(const Sample& s, LoopResult& r) {
  if (s.z.allFinite() && s.z.cwiseAbs().maxCoeff() <= kDivergenceBound) return false;
  r.ok = false;
  r.diverged = true;
  r.reason = "diverged: |z| exceeded 1e6 at t = " + std::to_string(s.t);
  return true;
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

LoopResult run_stepped(const SimSetup& sc, const Game& game, const ControllerGains& robot,
                       Human& human, Engine& engine, const LoopOutputs& out) {
  FixedPolicy policy(robot);
  return run_stepped(sc, game, policy, human, engine, out);
}

Stepper::Stepper(const SimSetup& sc, const Game& game, RobotPolicy& robot, Human& human,
                 Engine& engine, const LoopOutputs& out)
    : sc_(sc),
      game_(game),
      robot_(robot),
      human_(human),
      engine_(engine),
      out_(out),
      steps_(whole_steps(sc.sim.duration, sc.sim.dt, "sim.duration")),
      stride_(whole_steps(sc.output_dt(), sc.sim.dt, "sim.output_dt")),
      costs_(game, sc.sim.dt, sc.metrics.windows),
      frames_(frame_steps(out.frame_times, sc.sim.dt)),
      changes_(ref_h_changes(sc)),
      positions_(engine.dof()),
      u_h_prev_(Vec::Zero(engine.dof())) {
  s_.ref_h = game.ref_h;
  moving_ = sc.task.moving();
  if (moving_) {
    const Mat Rh_inv = game.w.Rh.inverse(), Rr_inv = game.w.Rr.inverse();
    S_h_ = Rh_inv * (Rh_inv + Rr_inv).inverse();
  }
  prepare();
}

// The robot's set-points for the references (rh, rr): set_references is linear in them, so
// the set-points' derivatives are the set-points of the references' derivatives.
static void set_points_of(RobotPolicy& robot, const Vec& rh, const Vec& rr, Vec& s_h, Vec& s_r) {
  robot.set_references(rh, rr);
  s_h = robot.gains().s_h;
  s_r = robot.gains().s_r;
}

void Stepper::move_references(double t) {
  const TaskSpec& task = sc_.task;
  const Plant& pl = sc_.plant;
  const int n = engine_.dof();
  auto at = [](const std::optional<RefTrajectory>& tr, const Vec& fixed, double time, Vec& z,
               Vec& dz) {
    if (!tr) {
      z = fixed;
      dz = Vec::Zero(fixed.size());
      return;
    }
    const RefPoint q = eval_ref(*tr, time);
    z.resize(2 * q.p.size());
    z << q.p, q.v;
    dz.resize(2 * q.p.size());
    dz << q.v, q.a;
  };
  Vec rh, rr, drh, drr;
  const double c = task.feedforward.value_or(1.0);
  Vec ff_h = Vec::Zero(n), ff_r = Vec::Zero(n);
  if (c != 0) {
    const double tm = t + 0.5 * sc_.sim.dt;
    at(task.ref_h_traj, task.ref_h, tm, rh, drh);
    at(task.ref_r_traj, task.ref_r, tm, rr, drr);
    Vec ds_h, ds_r, sh, sr;
    set_points_of(robot_, drh, drr, ds_h, ds_r);
    set_points_of(robot_, rh, rr, sh, sr);
    auto inverse_dynamics = [&](const Vec& s, const Vec& ds) -> Vec {
      return pl.M * ds.tail(n) + pl.D * s.tail(n) + pl.K * s.head(n);
    };
    ff_h = c * (S_h_ * inverse_dynamics(sh, ds_h));
    ff_r = c * (inverse_dynamics(sr, ds_r) - S_h_ * inverse_dynamics(sr, ds_r));
  }
  at(task.ref_h_traj, task.ref_h, t, rh, drh);
  at(task.ref_r_traj, task.ref_r, t, rr, drr);
  robot_.set_references(rh, rr);
  human_.set_references(rh, robot_.gains());
  human_.set_feedforward(ff_h);
  costs_.set_refs(rh, rr);
  s_.ref_h = rh;
  s_.ref_r = rr;
  u_r_ff_ = ff_r;
}

void Stepper::prepare() {
  Sample& s = s_;
  s.t = static_cast<double>(k_) * sc_.sim.dt;
  s.z = engine_.z();
  robot_.sense(engine_.f_meas());
  robot_.update(k_, s.t, s.z, u_h_prev_);
  if (moving_) {
    if (robot_.gains_changed()) human_.set_robot_gains(robot_.gains());
    move_references(s.t);
  } else if (next_change_ < changes_.size() && changes_[next_change_].step == k_) {
    s.ref_h = changes_[next_change_++].ref_h;
    robot_.set_references(s.ref_h, game_.ref_r);
    human_.set_references(s.ref_h, robot_.gains());
    costs_.set_ref_h(s.ref_h);
  } else if (robot_.gains_changed()) {
    human_.set_robot_gains(robot_.gains());
  }
  s.alpha = robot_.alpha();
  s.active = robot_.active();
  s.u_h = human_.effort(s.z);
  s.u_h_nominal = human_.nominal(s.z);
  s.u_r = robot_.effort(s.z);
  if (moving_) s.u_r += u_r_ff_;
  if (const RobotBelief* b = robot_.belief()) {  // controller.human_model: estimated
    s.refh_est = b->ref_h;
    s.kh_est = b->K_h;
    s.kr = b->K_r;
  }
  u_h_prev_ = s.u_h;
  s.f_meas = engine_.f_meas();
}

bool Stepper::advance(const Vec& u_r) {
  Sample& s = s_;
  if (&u_r != &s.u_r) s.u_r = u_r;
  human_.observe_robot(s.u_r);  // human.belief.source: estimated learns from it
  const long k = k_;
  const bool is_output = k % stride_ == 0;
  const bool is_frame = next_frame_ < frames_.size() && frames_[next_frame_] == k;
  if (is_output || is_frame) {
    s.q = engine_.joint_positions();
    s.extras.clear();
    engine_.extra_values(s.extras);
    robot_.extra_values(s.extras);  // the policy's columns (none for most)
  }
  if (is_frame) set_shared_ref(s, robot_.gains());
  if (out_.monitor) out_.monitor->row(s);
  if (is_output) {
    positions_.append(s.z.data());
    if (out_.on_output) out_.on_output(s);
  }
  while (next_frame_ < frames_.size() && frames_[next_frame_] == k) {
    if (out_.on_frame) out_.on_frame(s);
    ++next_frame_;
  }
  result_.t_end = s.t;
  last_J_r_ = 0;
  done_ = true;
  if (k == steps_) return false;
  if (stop_requested(out_, s.t, result_)) return false;
  if (!s.u_h.allFinite() || !s.u_r.allFinite()) {
    result_.ok = false;
    result_.reason = "an effort became NaN or infinite at t = " + std::to_string(s.t);
    return false;
  }
  last_J_r_ = costs_.add_step(k, s.z, s.u_h, s.u_r, s.u_h_nominal).J_r;
  if (out_.monitor) out_.monitor->step(s);
  if (!engine_.step(s.u_h, s.u_r)) {
    result_.ok = false;
    result_.diverged = engine_.diverged();
    result_.reason =
        engine_.failure_reason() + " (at t = " + std::to_string(s.t + sc_.sim.dt) + ")";
    return false;
  }
  done_ = false;
  ++k_;
  prepare();
  return true;
}

LoopResult Stepper::result() const {
  LoopResult r = result_;
  r.metrics.windows = costs_.windows();
  r.metrics.E_u = costs_.E_u_total();
  finish_metrics(r, positions_, sc_.output_dt(), engine_.z());
  return r;
}

LoopResult run_stepped(const SimSetup& sc, const Game& game, RobotPolicy& robot, Human& human,
                       Engine& engine, const LoopOutputs& out) {
  Stepper stepper(sc, game, robot, human, engine, out);
  while (stepper.advance(stepper.current().u_r)) {
  }
  return stepper.result();
}

LoopResult run_closed_form(const SimSetup& sc, const Game& game, const ControllerGains& robot,
                           Human& human, const LoopOutputs& out) {
  if (sc.task.moving())
    throw InputError(
        "run_closed_form: moving references (task.ref_h / ref_r trajectories) are "
        "run by the stepped loop");
  const int n = game.dof(), nz = 2 * n;
  const double out_dt = sc.output_dt();
  const long samples = whole_steps(sc.sim.duration, out_dt, "sim.duration");
  // One segment per target in force: from step `step` on, v = [z; 1] follows v' = Fv v with
  // z' = A_cl z + B_h K_h s_h + B_r K_r s_r.
  struct Segment {
    long step = 0;
    double t0 = 0;
    Vec ref_h;
    ControllerGains robot;
    Mat K_h;  // the human's law
    Vec s_h;
    Mat Fv;
    Vec v0;  // the state at t0, once reached
  };
  std::vector<Segment> segs;
  auto add_segment = [&](long step, const Vec& ref_h, const ControllerGains& gains) {
    Segment sg;
    sg.step = step;
    sg.t0 = static_cast<double>(step) * sc.sim.dt;
    sg.ref_h = ref_h;
    sg.robot = gains;
    sg.K_h = human.law_gain();
    sg.s_h = human.law_setpoint();
    sg.Fv = Mat::Zero(nz + 1, nz + 1);
    sg.Fv.topLeftCorner(nz, nz) = game.A - game.Bh * sg.K_h - game.Br * gains.K_r;
    sg.Fv.topRightCorner(nz, 1) = game.Bh * sg.K_h * sg.s_h + game.Br * gains.K_r * gains.s_r;
    segs.push_back(std::move(sg));
  };
  add_segment(0, game.ref_h, robot);
  const std::vector<RefChange> changes = ref_h_changes(sc);
  const long stride = changes.empty() ? 1 : whole_steps(out_dt, sc.sim.dt, "sim.output_dt");
  for (const RefChange& c : changes) {
    ControllerGains gains = robot;
    gains.set_references(c.ref_h, game.ref_r);
    human.set_references(c.ref_h, gains);
    add_segment(c.step, c.ref_h, gains);
  }
  segs[0].v0 = Vec(nz + 1);
  segs[0].v0 << sc.task.z0, 1.0;

  LoopResult result;
  PositionRecord positions(n);
  Sample s;
  s.alpha = robot.alpha;
  s.active = robot.type;
  Vec dz(nz);
  auto fill = [&](double t, const Vec& v, const Segment& sg) {
    fill_sample(s, dz, t, v, sg.K_h, sg.s_h, sg.robot, sg.ref_h);
  };
  size_t cur = 0;
  Mat E = expm(segs[0].Fv, out_dt);
  auto enter = [&](size_t i, const Vec& v_at) {
    cur = i;
    segs[i].v0 = v_at;
    E = expm(segs[i].Fv, out_dt);
  };
  Vec v = segs[0].v0, v_next(nz + 1);
  for (long j = 0; j <= samples; ++j) {
    if (j > 0) {
      // exact: one factor per sample within a segment; a change between two samples is
      // reached exactly at its step time and continued from there.
      const long k = j * stride;
      const double t = static_cast<double>(j) * out_dt;
      double t_from = static_cast<double>(j - 1) * out_dt;
      bool whole = true;
      while (cur + 1 < segs.size() && segs[cur + 1].step < k) {
        v = expm(segs[cur].Fv, segs[cur + 1].t0 - t_from) * v;
        t_from = segs[cur + 1].t0;
        whole = false;
        enter(cur + 1, v);
      }
      if (whole) {
        v_next.noalias() = E * v;
        v.swap(v_next);
      } else {
        v = Vec(expm(segs[cur].Fv, t - t_from) * v);
      }
      if (cur + 1 < segs.size() && segs[cur + 1].step == k) enter(cur + 1, v);
    }
    fill(static_cast<double>(j) * out_dt, v, segs[cur]);
    if (diverged_at(s, result)) break;
    positions.append(s.z.data());
    if (out.monitor) out.monitor->row(s);
    if (out.on_output) out.on_output(s);
    if (out.monitor) out.monitor->step(s);
    result.t_end = s.t;
    if (j < samples && stop_requested(out, s.t, result)) break;
  }
  const Vec z_last = s.z;
  // Segments a stopped run did not reach still count in the costs (as without a schedule).
  for (size_t i = 1; i < segs.size(); ++i)
    if (segs[i].v0.size() == 0)
      segs[i].v0 = expm(segs[i - 1].Fv, segs[i].t0 - segs[i - 1].t0) * segs[i - 1].v0;
  for (double t : out.frame_times) {
    if (!out.on_frame || t > result.t_end) break;
    size_t i = 0;
    while (i + 1 < segs.size() && segs[i + 1].t0 <= t) ++i;
    fill(t, expm(segs[i].Fv, t - segs[i].t0) * segs[i].v0, segs[i]);
    out.on_frame(s);
    if (result.ok && stop_requested(out, t, result)) break;  // a long video stops promptly too
  }
  std::vector<AffineSegment> cost_segs;
  for (const Segment& sg : segs)
    cost_segs.push_back(
        {sg.t0, sg.v0.head(nz), sg.ref_h, sg.K_h, sg.robot.K_r, sg.s_h, sg.robot.s_r});
  result.metrics.windows = closed_form_costs(game, cost_segs, sc.metrics.windows);
  if (out.monitor) result.closed_form_segments = cost_segs;
  result.metrics.E_u = 0.0;  // the ideal human's effort is its nominal effort
  finish_metrics(result, positions, out_dt, z_last);
  if (!result.ok) result.metrics.final_state = z_last;
  return result;
}

}  // namespace phrisim
