#include "sim/energy.h"

#include <algorithm>

#include "controllers/costs.h"

namespace phrisim {

double EnergyTotals::balance_error() const {
  const double scale = std::abs(E_h) + std::abs(E_r) + std::abs(dE_kinetic) +
                       std::abs(dE_potential) + std::abs(E_dissipated);
  const double r = E_h + E_r - dE_kinetic - dE_potential - E_dissipated;
  return scale > 0 ? r / scale : 0.0;
}

void stored_energy_change(const Plant& p, const Vec& z0, const Vec& z1, EnergyTotals& e) {
  const int n = p.dof();
  auto kin = [&](const Vec& z) { return 0.5 * z.tail(n).dot(p.M * z.tail(n)); };
  auto pot = [&](const Vec& z) { return 0.5 * z.head(n).dot(p.K * z.head(n)); };
  e.dE_kinetic = kin(z1) - kin(z0);
  e.dE_potential = pot(z1) - pot(z0);
}

EnergyMonitor::EnergyMonitor(const Plant& plant, double h, bool measured_force)
    : plant_(plant), h_(h), measured_(measured_force) {
  const int n = plant.dof(), nz = 2 * n;
  const PlantStateSpace ss = plant_state_space(plant);
  // w = [z; u] with u = the total effort, held over the step.
  Mat F = Mat::Zero(nz + n, nz + n);
  F.topLeftCorner(nz, nz) = ss.A;
  F.block(0, nz, nz, n) = ss.B;
  Mat Pv = Mat::Zero(n, nz + n);
  Pv.block(0, n, n, n).setIdentity();
  W_d_ = quadratic_integral(F, Pv.transpose() * plant.D * Pv, h);
  W_d_ = 0.5 * (W_d_ + W_d_.transpose()).eval();
  w_ = Vec::Zero(nz + n);
  Wd_w_ = Vec::Zero(nz + n);
}

void EnergyMonitor::row(Sample& s) {
  s.safety.resize(tank_ ? 2 : 1);
  s.safety[0] = E_obs_;
  if (tank_) s.safety[1] = *tank_;
}

void EnergyMonitor::step(const Sample& s) {
  const int n = plant_.dof();
  const Vec& fh = measured_ ? s.f_meas : s.u_h;
  if (!started_) {
    z0_ = s.z;
    started_ = true;
  } else {  // expressions only: no temporary vector per step
    e_.E_h += fh_prev_.dot(s.z.head(n) - x_prev_);
    e_.E_r += ur_prev_.dot(s.z.head(n) - x_prev_);
  }
  if (tank_) tank_min_ = std::min(tank_min_, *tank_);
  x_prev_ = s.z.head(n);
  fh_prev_ = fh;
  ur_prev_ = s.u_r;
  w_.head(2 * n) = s.z;
  w_.tail(n) = fh + s.u_r;
  Wd_w_.noalias() = W_d_.selfadjointView<Eigen::Upper>() * w_;
  e_.E_dissipated += w_.dot(Wd_w_);
  E_obs_ += h_ * fh.dot(s.z.tail(n));
  E_obs_min_ = std::min(E_obs_min_, E_obs_);
}

EnergyTotals EnergyMonitor::totals(const Vec& z_end) const {
  EnergyTotals e = e_;
  if (!started_) return e;
  const int n = plant_.dof();
  const Vec dx = z_end.head(n) - x_prev_;
  e.E_h += fh_prev_.dot(dx);
  e.E_r += ur_prev_.dot(dx);
  stored_energy_change(plant_, z0_, z_end, e);
  return e;
}

EnergyTotals closed_form_energy(const Game& g, const Plant& plant,
                                const std::vector<AffineSegment>& segs, double t_end,
                                const Vec& z_end) {
  const int n = g.dof(), nz = 2 * n;
  EnergyTotals e;
  Mat Pv = Mat::Zero(n, nz + 1);
  Pv.block(0, n, n, n).setIdentity();
  for (size_t i = 0; i < segs.size(); ++i) {
    const AffineSegment& sg = segs[i];
    const double t1 = i + 1 < segs.size() ? std::min(segs[i + 1].t0, t_end) : t_end;
    if (!(t1 > sg.t0)) continue;
    Mat Fv = Mat::Zero(nz + 1, nz + 1);
    Fv.topLeftCorner(nz, nz) = g.A - g.Bh * sg.K_h - g.Br * sg.K_r;
    Fv.topRightCorner(nz, 1) = g.Bh * sg.K_h * sg.s_h + g.Br * sg.K_r * sg.s_r;
    Mat Uh(n, nz + 1), Ur(n, nz + 1);
    Uh << -sg.K_h, sg.K_h * sg.s_h;
    Ur << -sg.K_r, sg.K_r * sg.s_r;
    auto sym = [](const Mat& M) { return Mat(0.5 * (M + M.transpose())); };
    Vec w0(nz + 1);
    w0 << sg.z0, 1.0;
    const double len = t1 - sg.t0;
    e.E_h += w0.dot(quadratic_integral(Fv, sym(Uh.transpose() * Pv), len) * w0);
    e.E_r += w0.dot(quadratic_integral(Fv, sym(Ur.transpose() * Pv), len) * w0);
    e.E_dissipated += w0.dot(quadratic_integral(Fv, Pv.transpose() * plant.D * Pv, len) * w0);
  }
  if (!segs.empty()) stored_energy_change(plant, segs.front().z0, z_end, e);
  return e;
}

}  // namespace phrisim
