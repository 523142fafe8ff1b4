#include "controllers/arbitration.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/error.h"
#include "common/numfmt.h"

namespace phrisim {
namespace {

// gains_ for `table` at alpha: the complete direct solve where the table holds one, else the
// interpolated blocks (the solver's by-products left empty).
void set_gains(const GainTable& table, double alpha, InterpolatedGains& scratch,
               ControllerGains& out) {
  if (const ControllerGains* e = table.exact_gains(alpha)) {
    out = *e;
    return;
  }
  table.eval(alpha, scratch);
  out.type = table.type();
  out.alpha = alpha;
  out.K_h = scratch.K_h;
  out.K_r = scratch.K_r;
  out.s_h = scratch.s_h;
  out.s_r = scratch.s_r;
  if (table.type() == ControllerType::cgt)
    out.z_ref = scratch.s_h;
  else
    out.z_ref.resize(0);
  out.G_h.resize(0, 0);  // not interpolated: the table moves the set-points (set_references)
  out.G_r.resize(0, 0);
  out.P_h.resize(0, 0);
  out.P_r.resize(0, 0);
  out.A_cl.resize(0, 0);
  out.eig_closed_loop.resize(0);
  out.residual = 0;
  out.iterations = 0;
  out.status = SolveStatus::ok;
  out.message.clear();
}

const SwitchingSpec& checked(const SwitchingSpec& spec) {
  throw_problems_of("switching rule", check(spec));
  return spec;
}

GainTable make_table(const Game& g, ControllerType type, const AlphaSource& s,
                     const GainTableOptions& opt) {
  return GainTable(g, type, s.lo(), s.hi(), s.held_values(), opt);
}

}  // namespace

// ---- AlphaSource ---------------------------------------------------------------------------

AlphaSource AlphaSource::constant(double alpha) {
  if (!(alpha > 0 && alpha < 1))
    throw InputError("alpha must be in (0, 1) (got " + fmt_double(alpha) + ")");
  AlphaSource s;
  s.alpha0_ = s.alpha_ = s.lo_ = s.hi_ = alpha;
  return s;
}

AlphaSource AlphaSource::schedule(std::vector<std::pair<double, double>> points) {
  AlphaSource s;
  s.kind_ = Kind::schedule;
  s.lo_ = s.hi_ = points.front().second;
  for (const auto& p : points) {
    s.lo_ = std::min(s.lo_, p.second);
    s.hi_ = std::max(s.hi_, p.second);
  }
  s.points_ = std::move(points);
  s.alpha0_ = s.alpha_ = s.update(0, 0.0, Vec());
  return s;
}

namespace {
// Unit vector from ref_r's position part to ref_h's (zero when they coincide).
Vec push_direction(const Vec& ref_h, const Vec& ref_r) {
  const Eigen::Index n = ref_h.size() / 2;
  const Vec d = ref_h.head(n) - ref_r.head(n);
  const double norm = d.norm();
  return norm > 0 ? Vec(d / norm) : Vec(Vec::Zero(n));
}
}  // namespace

AlphaSource AlphaSource::force_law(const ArbitrationSpec& law, double alpha0, const Game& g,
                                   double dt, const std::vector<Vec>& later_ref_h) {
  throw_problems_of("arbitration law", check(law));
  if (!(dt > 0 && std::isfinite(dt))) throw InputError("arbitration: dt must be positive");
  if (!std::isfinite(alpha0)) throw InputError("arbitration law: alpha must be finite");
  AlphaSource s;
  s.kind_ = Kind::force;
  s.alpha0_ = s.alpha_ = std::clamp(alpha0, law.alpha_min, law.alpha_max);
  s.lo_ = law.alpha_min;
  s.hi_ = law.alpha_max;
  s.gain_ = law.gain;
  s.rate_limit_ = law.rate_limit;
  s.dt_ = dt;
  s.direction_ = push_direction(g.ref_h, g.ref_r);
  bool can_push = !s.direction_.isZero(0);
  for (const Vec& r : later_ref_h) {
    if (r.size() != g.ref_r.size())
      throw InputError("arbitration law: a later human target of wrong size");
    can_push = can_push || !push_direction(r, g.ref_r).isZero(0);
  }
  // A law that cannot move alpha is a constant.
  if (s.gain_ == 0 || s.rate_limit_ == 0 || !can_push) s.lo_ = s.hi_ = s.alpha0_;
  return s;
}

void AlphaSource::set_references(const Vec& ref_h, const Vec& ref_r) {
  if (kind_ == Kind::force) direction_ = push_direction(ref_h, ref_r);
}

double AlphaSource::update(long k, double t, const Vec& u_h_prev) {
  switch (kind_) {
    case Kind::constant:
      break;
    case Kind::schedule: {
      const auto it = std::upper_bound(points_.begin(), points_.end(), t,
                                       [](double x, const auto& p) { return x < p.first; });
      if (it == points_.begin()) {
        alpha_ = points_.front().second;
      } else if (it == points_.end()) {
        alpha_ = points_.back().second;
      } else {
        const auto& [t0, a0] = *(it - 1);
        const auto& [t1, a1] = *it;
        alpha_ = a0 + (a1 - a0) * ((t - t0) / (t1 - t0));
        alpha_ = std::clamp(alpha_, std::min(a0, a1), std::max(a0, a1));  // rounding
      }
      break;
    }
    case Kind::force: {
      if (k == 0) {
        alpha_ = alpha0_;
        break;
      }
      if (lo_ == hi_) break;
      const double rate = std::clamp(gain_ * direction_.dot(u_h_prev), -rate_limit_, rate_limit_);
      if (std::isfinite(rate)) alpha_ = std::clamp(alpha_ + dt_ * rate, lo_, hi_);
      break;
    }
  }
  return alpha_;
}

std::vector<double> AlphaSource::held_values() const {
  std::vector<double> v{alpha0_};
  if (kind_ == Kind::schedule)
    for (const auto& p : points_) v.push_back(p.second);
  if (kind_ == Kind::force && lo_ < hi_) {
    v.push_back(lo_);
    v.push_back(hi_);
  }
  return v;
}

// ---- ArbitratedPolicy ----------------------------------------------------------------------

ArbitratedPolicy::ArbitratedPolicy(const Game& g, ControllerType type, AlphaSource alpha,
                                   const GainTableOptions& opt)
    : source_(std::move(alpha)), table_(make_table(g, type, source_, opt)) {
  set_gains(table_, source_.initial(), scratch_, gains_);
}

void ArbitratedPolicy::update(long k, double t, const Vec&, const Vec& u_h_prev) {
  const double a = source_.update(k, t, u_h_prev);
  changed_ = a != gains_.alpha;
  if (changed_) set_gains(table_, a, scratch_, gains_);
}

void ArbitratedPolicy::set_references(const Vec& ref_h, const Vec& ref_r) {
  source_.set_references(ref_h, ref_r);
  table_.set_references(ref_h, ref_r);
  set_gains(table_, gains_.alpha, scratch_, gains_);
  changed_ = true;
}

Vec ArbitratedPolicy::effort(const Vec& z) const { return gains_.u_r(z); }

// ---- SwitchingPolicy -----------------------------------------------------------------------

SwitchingPolicy::SwitchingPolicy(const Game& g, const SwitchingSpec& spec, AlphaSource alpha,
                                 const GainTableOptions& opt)
    : spec_(checked(spec)),
      source_(std::move(alpha)),
      human_table_(make_table(g, spec.human_leads, source_, opt)),
      robot_table_(make_table(g, spec.robot_leads, source_, opt)) {
  human_leads_at_start_ = human_leads_ = leading_type(spec, source_.initial()) == spec.human_leads;
  set_gains(table_of(human_leads_), source_.initial(), scratch_, gains_);
}

void SwitchingPolicy::update(long k, double t, const Vec&, const Vec& u_h_prev) {
  const double a = source_.update(k, t, u_h_prev);
  bool switched = false;
  if (k == 0) {
    switched = human_leads_ != human_leads_at_start_;
    human_leads_ = human_leads_at_start_;
    weight_at_switch_ = weight_now_ = 0;
    switches_.clear();
  } else if (human_leads_ ? a <= spec_.threshold - spec_.hysteresis
                          : a >= spec_.threshold + spec_.hysteresis) {
    const ControllerType from = active_type();
    human_leads_ = !human_leads_;
    switches_.push_back({t, from, active_type()});
    // The outgoing controller keeps the share of the effort it has now; that share then falls
    // linearly to zero over `blend` (a switch mid-blend stays continuous).
    weight_at_switch_ = 1 - weight_now_;
    switch_t_ = t;
    switched = true;
  }
  weight_now_ =
      spec_.blend > 0 ? weight_at_switch_ * std::max(0.0, 1 - (t - switch_t_) / spec_.blend) : 0.0;
  if (weight_now_ <= 0) weight_at_switch_ = weight_now_ = 0;
  changed_ = switched || a != gains_.alpha;
  if (changed_) set_gains(table_of(human_leads_), a, scratch_, gains_);
  blended_out_robot(a);
}

void SwitchingPolicy::blended_out_robot(double alpha) {
  if (weight_now_ > 0) table_of(!human_leads_).eval_robot(alpha, K_prev_, s_prev_);
}

void SwitchingPolicy::set_references(const Vec& ref_h, const Vec& ref_r) {
  source_.set_references(ref_h, ref_r);
  human_table_.set_references(ref_h, ref_r);
  robot_table_.set_references(ref_h, ref_r);
  set_gains(table_of(human_leads_), gains_.alpha, scratch_, gains_);
  blended_out_robot(gains_.alpha);
  changed_ = true;
}

Vec SwitchingPolicy::effort(const Vec& z) const {
  if (weight_now_ <= 0) return gains_.u_r(z);
  return (1 - weight_now_) * gains_.u_r(z) - weight_now_ * (K_prev_ * (z - s_prev_));
}

// ---- factory -------------------------------------------------------------------------------

AlphaSource alpha_source(const ControllerSpec& c, const Game& g, double dt,
                         const std::vector<Vec>& later_ref_h) {
  throw_problems_of("controller spec", check(c, dt));  // e.g. a law with an alpha schedule
  if (c.arbitration.enabled) {
    return AlphaSource::force_law(c.arbitration, c.alpha, g, dt, later_ref_h);
  }
  if (!c.alpha_schedule.empty()) return AlphaSource::schedule(c.alpha_schedule);
  return AlphaSource::constant(c.alpha);
}

std::unique_ptr<RobotPolicy> make_robot_policy(const ControllerSpec& c, const Game& g, double dt,
                                               const std::vector<Vec>& later_ref_h,
                                               const GainTableOptions& opt) {
  AlphaSource src = alpha_source(c, g, dt, later_ref_h);
  if (src.is_constant()) {
    const double a = src.initial();
    const ControllerType type = c.switching ? leading_type(c.switch_spec, a) : c.type;
    ControllerGains gains = solve_controller(g, type, a);
    if (!gains.ok())
      throw RunError(std::string(to_string(type)) + " controller (alpha " + fmt_double(a) +
                     "): " + to_string(gains.status) + ": " + gains.message);
    return std::make_unique<FixedPolicy>(std::move(gains));
  }
  if (c.switching) return std::make_unique<SwitchingPolicy>(g, c.switch_spec, std::move(src), opt);
  return std::make_unique<ArbitratedPolicy>(g, c.type, std::move(src), opt);
}

}  // namespace phrisim
