#include "sim/metrics.h"

#include <cmath>
#include <limits>

#include "controllers/costs.h"

namespace phrisim {

namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
}  // namespace

CostForms cost_forms(const Game& g) {
  const int n = g.dof(), nz = 2 * n, m = 4 * n + 1;
  // Selectors: z - r = Pz w - r * w_last, u_h = Ph w, u_r = Pr w.
  auto offset = [&](const Vec& r) {
    Mat P = Mat::Zero(nz, m);
    P.leftCols(nz).setIdentity();
    P.col(m - 1) = -r;
    return P;
  };
  Mat Ph = Mat::Zero(n, m), Pr = Mat::Zero(n, m);
  Ph.block(0, nz, n, n).setIdentity();
  Pr.block(0, nz + n, n, n).setIdentity();
  const Mat Zh = offset(g.ref_h), Zr = offset(g.ref_r);
  CostForms f;
  f.S_h =
      Zh.transpose() * g.w.Qhh * Zh + Zr.transpose() * g.w.Qhr * Zr + Ph.transpose() * g.w.Rh * Ph;
  f.S_r =
      Zh.transpose() * g.w.Qrh * Zh + Zr.transpose() * g.w.Qrr * Zr + Pr.transpose() * g.w.Rr * Pr;
  return f;
}

namespace {
// w' = F w for w = [z; u_h; u_r; 1] with the efforts held: the impedance model.
Mat held_effort_dynamics(const Game& g) {
  const int n = g.dof(), nz = 2 * n, m = 4 * n + 1;
  Mat F = Mat::Zero(m, m);
  F.topLeftCorner(nz, nz) = g.A;
  F.block(0, nz, nz, n) = g.Bh;
  F.block(0, nz + n, nz, n) = g.Br;
  return F;
}
}  // namespace

StepCostIntegrator::StepCostIntegrator(const Game& g, double dt, const std::vector<double>& windows)
    : g_(g), F_(held_effort_dynamics(g)), dt_(dt), n_(g.dof()), w_(Vec::Zero(4 * g.dof() + 1)) {
  for (double T : windows) {
    Window w;
    w.T = T;
    // Steps fully inside [0, T]; tolerate T a rounding error away from the grid.
    const double steps = T / dt;
    const double rounded = std::round(steps);
    if (std::abs(steps - rounded) <= 1e-9 * std::max(1.0, steps)) {
      w.full_steps = static_cast<long>(rounded);
      w.frac = 0;
    } else {
      w.full_steps = static_cast<long>(std::floor(steps));
      w.frac = T - static_cast<double>(w.full_steps) * dt;
    }
    windows_.push_back(std::move(w));
  }
  build_step_forms();
}

void StepCostIntegrator::build_step_forms() {
  const CostForms forms = cost_forms(g_);
  W_h_ = quadratic_integral(F_, forms.S_h, dt_);
  W_r_ = quadratic_integral(F_, forms.S_r, dt_);
  for (Window& w : windows_) {
    if (w.frac == 0) continue;
    w.W_h_part = quadratic_integral(F_, forms.S_h, w.frac);
    w.W_r_part = quadratic_integral(F_, forms.S_r, w.frac);
  }
}

void StepCostIntegrator::set_ref_h(const Vec& ref_h) {
  g_.ref_h = ref_h;
  build_step_forms();
}

void StepCostIntegrator::set_refs(const Vec& ref_h, const Vec& ref_r) {
  g_.ref_h = ref_h;
  g_.ref_r = ref_r;
  build_step_forms();
}

StepCostIntegrator::StepCosts StepCostIntegrator::add_step(long k, const Vec& z, const Vec& u_h,
                                                           const Vec& u_r, const Vec& u_h_nominal) {
  const int nz = 2 * n_;
  w_.head(nz) = z;
  w_.segment(nz, n_) = u_h;
  w_.segment(nz + n_, n_) = u_r;
  w_(4 * n_) = 1.0;
  const double jh = w_.dot(W_h_ * w_), jr = w_.dot(W_r_ * w_);
  const double du = (u_h - u_h_nominal).norm();
  const double unom = u_h_nominal.norm();
  du_total_ += du * dt_;
  umax_total_ = std::max(umax_total_, unom);
  for (Window& win : windows_) {
    if (k < win.full_steps) {
      win.J_h += jh;
      win.J_r += jr;
      win.du += du * dt_;
      win.umax = std::max(win.umax, unom);
    } else if (k == win.full_steps && win.frac > 0) {
      win.J_h += w_.dot(win.W_h_part * w_);
      win.J_r += w_.dot(win.W_r_part * w_);
      win.du += du * win.frac;
      win.umax = std::max(win.umax, unom);
    }
  }
  return {jh, jr};
}

namespace {
double normalised_effort_error(double du, double umax) { return umax > 0 ? du / umax : 0.0; }
}  // namespace

std::vector<WindowMetrics> StepCostIntegrator::windows() const {
  std::vector<WindowMetrics> out;
  for (const Window& w : windows_)
    out.push_back({w.T, w.J_h, w.J_r, normalised_effort_error(w.du, w.umax)});
  return out;
}

double StepCostIntegrator::E_u_total() const {
  return normalised_effort_error(du_total_, umax_total_);
}

std::vector<WindowMetrics> closed_form_costs(const Game& g, const ControllerGains& robot,
                                             const Mat& K_h, const Vec& s_h, const Vec& z0,
                                             const std::vector<double>& windows) {
  return closed_form_costs(g, {AffineSegment{0.0, z0, g.ref_h, K_h, robot.K_r, s_h, robot.s_r}},
                           windows);
}

std::vector<WindowMetrics> closed_form_costs(const Game& g, const std::vector<AffineSegment>& segs,
                                             const std::vector<double>& windows) {
  const int n = g.dof(), nz = 2 * n, m = 4 * n + 1;
  const Mat Fw = held_effort_dynamics(g).topRows(nz);
  std::vector<WindowMetrics> out;
  double last_T = -kInfinity;
  for (double T : windows) {
    out.push_back({T, 0.0, 0.0, 0.0});
    last_T = std::max(last_T, T);
  }
  Game gs = g;
  for (size_t i = 0; i < segs.size(); ++i) {
    const AffineSegment& sg = segs[i];
    if (!(sg.t0 < last_T)) break;  // starts after every window
    // With u_h = -K_h (z - s_h) and u_r = -K_r (z - s_r), v = [z; 1] maps to
    // w = [z; u_h; u_r; 1] by a constant matrix L, and v' = Fv v.
    Mat L = Mat::Zero(m, nz + 1);
    L.topLeftCorner(nz, nz).setIdentity();
    L.block(nz, 0, n, nz) = -sg.K_h;
    L.block(nz, nz, n, 1) = sg.K_h * sg.s_h;
    L.block(nz + n, 0, n, nz) = -sg.K_r;
    L.block(nz + n, nz, n, 1) = sg.K_r * sg.s_r;
    L(m - 1, nz) = 1.0;
    Mat Fv = Mat::Zero(nz + 1, nz + 1);
    Fv.topRows(nz) = Fw * L;
    gs.ref_h = sg.ref_h;
    const CostForms forms = cost_forms(gs);
    const Mat Sh = L.transpose() * forms.S_h * L, Sr = L.transpose() * forms.S_r * L;
    Vec v(nz + 1);
    v << sg.z0, 1.0;
    const double t1 = i + 1 < segs.size() ? segs[i + 1].t0 : kInfinity;
    for (WindowMetrics& w : out) {
      if (!(w.T > sg.t0)) continue;  // the window ends before this segment
      const double len = std::min(w.T, t1) - sg.t0;
      w.J_h += v.dot(quadratic_integral(Fv, Sh, len) * v);
      w.J_r += v.dot(quadratic_integral(Fv, Sr, len) * v);
    }
  }
  return out;
}

void settling_and_overshoot(const std::vector<double>& pos, int n, double out_dt,
                            double& settling_time, double& overshoot_pct) {
  settling_time = 0;
  overshoot_pct = 0;
  const size_t samples = pos.size() / static_cast<size_t>(n);
  if (samples < 2) return;
  const Eigen::Map<const Mat> P(pos.data(), n, static_cast<Eigen::Index>(samples));
  const Vec p0 = P.col(0), pf = P.col(P.cols() - 1);
  const double travel = (pf - p0).norm();
  if (!(travel > 0)) return;
  const Vec dir = (pf - p0) / travel;
  const double band = 0.02 * travel;
  double beyond = 0;
  Eigen::Index last_out = -1;
  for (Eigen::Index j = 0; j < P.cols(); ++j) {
    if ((P.col(j) - pf).norm() > band) last_out = j;
    beyond = std::max(beyond, (P.col(j) - p0).dot(dir) - travel);
  }
  settling_time = last_out < 0 ? 0.0 : static_cast<double>(last_out + 1) * out_dt;
  overshoot_pct = 100.0 * beyond / travel;
}

PositionRecord::~PositionRecord() {
  if (spill_) std::fclose(spill_);
}

void PositionRecord::append(const double* p) {
  // Chunks hold whole samples: kChunk rounded down to a multiple of n.
  const size_t per_chunk = kChunk - kChunk % static_cast<size_t>(n_);
  if (current_.capacity() == 0) current_.reserve(per_chunk);
  current_.insert(current_.end(), p, p + n_);
  if (samples_ == 0) first_.assign(p, p + n_);
  last_.assign(p, p + n_);
  ++samples_;
  if (current_.size() >= per_chunk) spill_current();
}

void PositionRecord::spill_current() {
  if (!spill_tried_) {
    spill_tried_ = true;
    spill_ = std::tmpfile();
  }
  Chunk c;
  c.values = current_.size();
  if (spill_) {
    const long offset = std::ftell(spill_);
    if (offset >= 0 && std::fwrite(current_.data(), sizeof(double), c.values, spill_) == c.values) {
      c.offset = offset;
    } else {  // keep this chunk in memory; later chunks go to memory too
      std::fclose(spill_);
      spill_ = nullptr;
    }
  }
  if (c.offset < 0) c.data = current_;
  chunks_.push_back(std::move(c));
  current_.clear();
}

bool PositionRecord::read_chunk(const Chunk& c, std::vector<double>& buf) const {
  buf.resize(c.values);
  return spill_ && std::fflush(spill_) == 0 && std::fseek(spill_, c.offset, SEEK_SET) == 0 &&
         std::fread(buf.data(), sizeof(double), c.values, spill_) == c.values &&
         std::fseek(spill_, 0, SEEK_END) == 0;
}

void settling_and_overshoot(const PositionRecord& pos, double out_dt, double& settling_time,
                            double& overshoot_pct) {
  settling_time = 0;
  overshoot_pct = 0;
  const int n = pos.dof();
  if (pos.samples() < 2) return;
  const Vec p0 = Eigen::Map<const Vec>(pos.first().data(), n);
  const Vec pf = Eigen::Map<const Vec>(pos.last().data(), n);
  const double travel = (pf - p0).norm();
  if (!(travel > 0)) return;
  const Vec dir = (pf - p0) / travel;
  const double band = 0.02 * travel;
  double beyond = 0;
  long last_out = -1, j = 0;
  const bool read = pos.for_each_chunk([&](const double* v, size_t count) {
    const Eigen::Map<const Mat> P(v, n, static_cast<Eigen::Index>(count));
    for (Eigen::Index k = 0; k < P.cols(); ++k, ++j) {
      if ((P.col(k) - pf).norm() > band) last_out = j;
      beyond = std::max(beyond, (P.col(k) - p0).dot(dir) - travel);
    }
  });
  if (!read) {
    settling_time = overshoot_pct = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  settling_time = last_out < 0 ? 0.0 : static_cast<double>(last_out + 1) * out_dt;
  overshoot_pct = 100.0 * beyond / travel;
}

}  // namespace phrisim
