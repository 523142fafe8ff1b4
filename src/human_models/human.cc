#include "human_models/human.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "common/error.h"
#include "common/gaussian.h"
#include "common/numfmt.h"

namespace phrisim {

Problems check(const HumanSpec& s) {
  auto bad = [](const char* key, const std::string& what) { return Problems{{key, what}}; };
  if (s.model != "ideal" && s.model != "ioc")
    return bad("model", "model must be ideal or ioc (got '" + s.model + "')");
  if (s.model == "ioc" && s.fit.empty())
    return bad("model",
               "model: ioc needs fit (expected the path of a fit file written by `phrisim ioc`)");
  if (!(s.noise.std >= 0) || !std::isfinite(s.noise.std))
    return bad("noise.std", "noise.std must be >= 0");
  if (s.noise.kind == NoiseSpec::Kind::ou && !(s.noise.tau > 0 && std::isfinite(s.noise.tau)))
    return bad("noise.tau", "noise.tau must be > 0");
  if (!(s.delay >= 0) || !std::isfinite(s.delay)) return bad("delay", "delay must be >= 0");
  if (!(s.lag >= 0) || !std::isfinite(s.lag)) return bad("lag", "lag must be >= 0");
  if (!(s.saturation > 0)) return bad("saturation", "saturation must be > 0");
  if (!(s.rate_limit > 0)) return bad("rate_limit", "rate_limit must be > 0");
  if (s.belief.alpha && !(*s.belief.alpha > 0 && *s.belief.alpha < 1))
    return bad("belief.alpha", "belief.alpha must be in (0, 1)");
  if (!(s.gain_scale > 0) || !std::isfinite(s.gain_scale))
    return bad("gain_scale", "gain_scale must be > 0");
  for (size_t i = 0; i < s.gain_scale_schedule.size(); ++i) {
    const auto& [t, g] = s.gain_scale_schedule[i];
    if (!(t >= 0) || !std::isfinite(t) || !(g > 0) || !std::isfinite(g) ||
        (i > 0 && !(t > s.gain_scale_schedule[i - 1].first)))
      return bad("gain_scale", "gain_scale schedule: times >= 0 strictly increasing, values > 0");
  }
  if (s.belief.update_period &&
      (!(*s.belief.update_period > 0) || !std::isfinite(*s.belief.update_period)))
    return bad("belief.update_period", "belief.update_period must be > 0");
  if (s.arm_mass && (!(*s.arm_mass >= 0) || !std::isfinite(*s.arm_mass)))
    return bad("arm_mass", "arm_mass must be >= 0");
  return {};
}

Problems check_delay(const HumanSpec& s, double dt) {
  if (!(dt > 0) || !std::isfinite(dt)) return {{"", "the time step dt must be positive"}};
  if (s.delay / dt > 1e7)  // what the sampled loop can hold
    return {{"delay", "delay = " + fmt_short(s.delay) +
                          " s is more than 1e7 steps of the time step dt (expected delay <= " +
                          fmt_short(1e7 * dt) + " s)"}};
  return {};
}

Problems check_belief_prior(const BeliefSpec& b, int n) {
  const std::vector<double>& g = b.prior_gain;
  if (!g.empty() && g.size() != static_cast<size_t>(2 * n * n))
    return {{"belief.prior.gain", "belief.prior.gain must be n x 2n = " + std::to_string(n) +
                                      " x " + std::to_string(2 * n) + " (got " +
                                      std::to_string(g.size()) + " numbers)"}};
  return {};
}

double gain_scale_at(const HumanSpec& h, double t) {
  const auto& sch = h.gain_scale_schedule;
  if (sch.empty()) return h.gain_scale;
  if (t <= sch.front().first) return sch.front().second;
  if (t >= sch.back().first) return sch.back().second;
  const auto it = std::upper_bound(sch.begin(), sch.end(), t,
                                   [](double x, const auto& p) { return x < p.first; });
  const auto& [t1, s1] = *it;
  const auto& [t0, s0] = *(it - 1);
  return s0 + (s1 - s0) * (t - t0) / (t1 - t0);
}

struct Human::Impl {
  HumanSpec spec;
  Game game;  // the human's own weights (fitted ones for model: ioc)
  ControllerGains robot;
  double dt = 0;

  // The law u = -K (z - s) and the game it was solved for.
  Mat K;
  Vec s;
  ControllerType law_type = ControllerType::cgt;
  double law_alpha = 0;
  ControllerGains own;  // the human's last own solve (its law when it does not play the robot's)

  int delay = 0;  // steps
  Mat history;    // 2n x (delay + 1) ring of true states
  long step = 0;  // calls of effort() so far

  Gaussian gauss;
  bool noise_on = false, ou = false;
  double ou_a = 0, ou_b = 0;
  Vec ou_x;

  bool lag_on = false;
  double lag_a = 0;
  Vec lag_y;

  bool rate_on = false;
  double rate_step = 0;
  Vec rate_y;

  bool sat_on = false;
  bool scale_on = false;  // gain_scale other than 1 or a schedule
  Vec ff;                 // feedforward (moving references); empty = none
  Vec u;                  // work

  // belief.source: estimated: the robot's law as the human estimates it, and the last sample.
  std::unique_ptr<HumanEstimator> est;
  long est_period = 10;  // steps between re-solves
  Mat Kr_solved;         // the estimated K_r of the last best response
  Vec z_prev, ur_prev, uh_prev, s_prev;
  bool have_prev = false, have_ur = false;
  long est_updates = 0, est_failed = 0;

  explicit Impl(const HumanSpec& sp) : spec(sp), gauss(sp.noise.seed) {}

  ControllerType belief_type() const { return spec.belief.type.value_or(robot.type); }
  double belief_alpha() const { return spec.belief.alpha.value_or(robot.alpha); }
  bool plays_robot_game() const {
    return spec.model == "ideal" && !est && belief_type() == robot.type &&
           belief_alpha() == robot.alpha;
  }

  // The best response to the robot's law with gain Kr: the CARE on the loop Kr leaves, aiming
  // at the human's own target. False (the law kept) when it has no stabilising solution.
  bool best_response(const Mat& Kr) {
    if (!Kr.allFinite()) return false;
    const CombinedWeights cw = combine_weights(game.w, belief_alpha());
    const Mat Rhr = game.w.Rhr.size() ? game.w.Rhr : Mat::Zero(Kr.rows(), Kr.rows());
    const Mat Aa = game.A - game.Br * Kr;
    const CareResult c = solve_care(Aa, game.Bh, cw.Q_h + Kr.transpose() * Rhr * Kr, game.w.Rh);
    if (!c.ok() || !is_hurwitz(Aa - game.Bh * c.K)) return false;
    K = c.K;
    s = game.ref_h;
    Kr_solved = Kr;
    return true;
  }
  void start_estimating() {
    const BeliefSpec& b = spec.belief;
    const int n = game.dof(), ns = game.n_state();
    Mat Kr0(n, ns);
    if (b.prior_gain.empty()) {  // the symmetric guess: the robot's LQR gain of Qhh, Rh
      const CareResult c = solve_care(game.A, game.Br, game.w.Qhh, game.w.Rh);
      if (!c.ok()) throw RunError("human.belief.prior: the LQR gain of Qhh, Rh: " + c.message);
      Kr0 = c.K;
    } else {
      throw_problems("human", check_belief_prior(b, n));
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < ns; ++j) Kr0(i, j) = b.prior_gain[static_cast<size_t>(i * ns + j)];
    }
    EstimatorSetup setup;
    setup.A = game.A;
    setup.B = game.Br;
    setup.R_h = game.w.Rh;  // the robot's R_r is not known: the human's own
    setup.dt = dt;
    setup.prior_K = Kr0;
    setup.prior_s = game.ref_h;                  // the human assumes the robot agrees with it
    setup.setpoint_law = !b.estimator.tracking;  // tracking: Li's law on z - r(t)
    try {
      est = make_human_estimator(b.estimator, setup);
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("human: error: human.belief.estimator: ") + e.what());
    }
    est_period = std::max(1L, std::lround(b.update_period.value_or(0.01) / dt));
    if (!best_response(Kr0))
      throw RunError("the human's best response to its prior of the robot cannot be solved");
    law_type = ControllerType::ncgt;
    law_alpha = belief_alpha();
  }
  // One step of the human's estimate of the robot (the previous step's sample), and every
  // est_period steps its best response to the estimate when it moved.
  void learn() {
    // tracking: the robot's law on the error from the reference of the last step (s_prev).
    if (have_prev && have_ur)
      est->add((step - 1) * dt, z_prev, ur_prev, uh_prev,
               spec.belief.estimator.tracking ? s_prev : s);
    if (step == 0 || step % est_period != 0) return;
    const HumanEstimate& e = est->estimate();
    if (!e.identifiable) return;
    if ((e.K_h - Kr_solved).norm() <= 1e-6 * Kr_solved.norm()) return;
    if (best_response(e.K_h))
      ++est_updates;
    else
      ++est_failed;
  }

  void update_law(bool force) {
    if (est) return;  // the best response to the estimate
    if (plays_robot_game()) {
      K = robot.K_h;
      s = robot.s_h;
      law_type = robot.type;
      law_alpha = robot.alpha;
      return;
    }
    const ControllerType t = belief_type();
    const double a = belief_alpha();
    if (!force && t == law_type && a == law_alpha) return;
    ControllerGains solved = solve_controller(game, t, a);
    if (!solved.ok())
      throw RunError(std::string("the human's own ") + to_string(t) + " game (alpha " +
                     fmt_double(a) + ") cannot be solved: " + solved.message);
    own = std::move(solved);
    K = own.K_h;
    s = own.s_h;
    law_type = t;
    law_alpha = a;
  }

  void set_references(const Vec& ref_h, const ControllerGains& r) {
    robot = r;
    if (est) {  // the best response's gain does not depend on the target
      game.ref_h = ref_h;
      s = ref_h;
      return;
    }
    if (plays_robot_game()) {
      game.ref_h = ref_h;
      update_law(false);
      return;
    }
    // The own law moves its set-point without a solve when it is the last own solve; a law
    // taken over from the robot's game (the same game then) is solved for the new target.
    const bool from_own = own.ok() && own.type == law_type && own.alpha == law_alpha &&
                          belief_type() == law_type && belief_alpha() == law_alpha;
    if (!from_own) {
      const Vec old = game.ref_h;
      game.ref_h = ref_h;
      try {
        update_law(true);
      } catch (...) {
        game.ref_h = old;
        throw;
      }
      return;
    }
    game.ref_h = ref_h;
    own.set_references(ref_h, game.ref_r);
    s = own.s_h;
  }
};

Human::Human(const HumanSpec& spec, const Game& game, const ControllerGains& robot, double dt,
             const std::optional<FittedWeights>& fitted)
    : impl_(std::make_unique<Impl>(spec)) {
  throw_problems("human", check(spec));
  throw_problems("human", check_delay(spec, dt));
  Impl& m = *impl_;
  m.game = game;
  m.robot = robot;
  m.dt = dt;
  const int n = game.dof(), ns = game.n_state();
  if (spec.model == "ioc") {
    if (!fitted) throw InputError("human: error: human.model: ioc needs the fitted weights");
    if (fitted->Rh.rows() != n || fitted->Qhh.rows() != 2 * n)
      throw InputError(SourceLoc{fitted->source, 0, 0},
                       "the fit has " + std::to_string(fitted->Rh.rows()) + " DOF, the scenario " +
                           std::to_string(n));
    m.game.w.Qhh = fitted->Qhh;
    m.game.w.Rh = fitted->Rh;
  }
  if (spec.belief.estimated)
    m.start_estimating();
  else
    m.update_law(true);

  m.delay = static_cast<int>(std::lround(spec.delay / dt));
  m.history = Mat::Zero(ns, m.delay + 1);

  m.noise_on = spec.noise.std > 0;
  m.ou = spec.noise.kind == NoiseSpec::Kind::ou;
  if (m.ou) {
    m.ou_a = std::exp(-dt / spec.noise.tau);
    m.ou_b = spec.noise.std * std::sqrt(-std::expm1(-2 * dt / spec.noise.tau));
  }
  m.ou_x = Vec::Zero(n);

  m.lag_on = spec.lag > 0;
  m.lag_a = m.lag_on ? std::exp(-dt / spec.lag) : 0.0;
  m.lag_y = Vec::Zero(n);

  m.rate_on = std::isfinite(spec.rate_limit);
  m.rate_step = m.rate_on ? spec.rate_limit * dt : 0.0;
  m.rate_y = Vec::Zero(n);

  m.sat_on = std::isfinite(spec.saturation);
  m.scale_on = spec.gain_scale != 1.0 || !spec.gain_scale_schedule.empty();
  m.u = Vec::Zero(n);
}

Human::~Human() = default;
Human::Human(Human&&) noexcept = default;
Human& Human::operator=(Human&&) noexcept = default;

Vec Human::effort(const Vec& z_true) {
  Impl& m = *impl_;
  const long n = m.u.size();
  if (m.est) m.learn();
  // Perceive: the state of step k - d (the initial state before that).
  if (m.delay == 0) {
    m.u.noalias() = -m.K * (z_true - m.s);
  } else {
    const long slots = m.delay + 1;
    m.history.col(m.step % slots) = z_true;
    const long seen = m.step >= m.delay ? (m.step - m.delay) % slots : 0;
    m.u.noalias() = -m.K * (m.history.col(seen) - m.s);
  }
  // gain_scale stiffens the feedback law (K_h); the feedforward is no gain and is not scaled.
  if (m.scale_on) m.u *= gain_scale_at(m.spec, static_cast<double>(m.step) * m.dt);
  if (m.ff.size()) m.u += m.ff;
  if (m.noise_on) {
    const double sd = m.spec.noise.std;
    if (!m.ou) {
      for (long i = 0; i < n; ++i) m.u(i) += sd * m.gauss();
    } else {
      for (long i = 0; i < n; ++i) {
        m.ou_x(i) = m.step == 0 ? sd * m.gauss() : m.ou_a * m.ou_x(i) + m.ou_b * m.gauss();
        m.u(i) += m.ou_x(i);
      }
    }
  }
  if (m.lag_on) {
    m.lag_y = m.lag_a * m.lag_y + (1 - m.lag_a) * m.u;
    m.u = m.lag_y;
  }
  if (m.rate_on) {
    for (long i = 0; i < n; ++i)
      m.rate_y(i) += std::clamp(m.u(i) - m.rate_y(i), -m.rate_step, m.rate_step);
    m.u = m.rate_y;
  }
  if (m.sat_on) {
    const double b = m.spec.saturation;
    for (long i = 0; i < n; ++i) m.u(i) = std::clamp(m.u(i), -b, b);
  }
  if (m.est) {
    m.z_prev = z_true;
    m.uh_prev = m.u;
    m.s_prev = m.s;
    m.have_prev = true;
    m.have_ur = false;
  }
  ++m.step;
  return m.u;
}

void Human::observe_robot(const Vec& u_r) {
  if (!impl_->est) return;
  impl_->ur_prev = u_r;
  impl_->have_ur = true;
}

const HumanEstimate* Human::robot_estimate() const {
  return impl_->est ? &impl_->est->estimate() : nullptr;
}
long Human::belief_updates() const { return impl_->est_updates; }
long Human::belief_failed_updates() const { return impl_->est_failed; }

Vec Human::nominal(const Vec& z_true) const {
  if (impl_->ff.size()) return impl_->robot.u_h(z_true) + impl_->ff;
  return impl_->robot.u_h(z_true);
}

void Human::set_feedforward(const Vec& u_ff) {
  if (u_ff.size() && (u_ff.size() != impl_->u.size() || !u_ff.allFinite()))
    throw InputError("human: the feedforward must be a finite vector of " +
                     std::to_string(impl_->u.size()) + " entries");
  impl_->ff = u_ff;
}

void Human::set_robot_gains(const ControllerGains& robot) {
  impl_->robot = robot;
  impl_->update_law(false);  // on failure the previous law stays (assigned only on success)
}

void Human::set_references(const Vec& ref_h, const ControllerGains& robot) {
  if (ref_h.size() != impl_->game.ref_r.size() || !ref_h.allFinite())
    throw InputError("human: the target must be a finite vector of " +
                     std::to_string(impl_->game.ref_r.size()) + " entries");
  impl_->set_references(ref_h, robot);
}

bool Human::is_ideal() const {
  const Impl& m = *impl_;
  return m.plays_robot_game() && !m.noise_on && m.delay == 0 && !m.lag_on && !m.rate_on &&
         !m.sat_on && !m.scale_on;
}

const Mat& Human::law_gain() const { return impl_->K; }
const Vec& Human::law_setpoint() const { return impl_->s; }
int Human::delay_steps() const { return impl_->delay; }
double Human::lag_pole() const { return impl_->lag_a; }
double Human::gain_scale(double t) const {
  return impl_->scale_on ? gain_scale_at(impl_->spec, t) : 1.0;
}

}  // namespace phrisim
