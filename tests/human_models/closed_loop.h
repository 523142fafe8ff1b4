// Test helpers: games and an exact per-step closed-loop simulation (zero-order hold of both
// efforts, plant propagated with the matrix exponential of the augmented system).
#pragma once
#include <unsupported/Eigen/MatrixFunctions>
#include "support/games.h"

#include <functional>

#include "controllers/controllers.h"
#include "human_models/ioc.h"

namespace phrisim::test {

inline Vec v2(double a, double b) {
  Vec v(2);
  v << a, b;
  return v;
}

using support::paper_game;  // one copy, in tests/support/games.h

// 1 DOF with weights the data determine well (a velocity weight that matters).
inline Plant identifiable_plant_1dof() {
  return Plant{Mat::Constant(1, 1, 2), Mat::Constant(1, 1, 2), Mat::Constant(1, 1, 1)};
}
inline Game identifiable_game_1dof() {
  const Plant p = identifiable_plant_1dof();
  Weights w;
  w.Qhh = v2(1, 0.5).asDiagonal();
  w.Qhr = Mat::Zero(2, 2);
  w.Qrh = Mat::Zero(2, 2);
  w.Qrr = v2(1, 0.2).asDiagonal();
  w.Rh = Mat::Constant(1, 1, 0.05);
  w.Rr = Mat::Constant(1, 1, 0.05);
  return make_game(p, w, v2(1, 0), v2(0.5, 0));
}

// 2 DOF, coupled inertia/damping/stiffness, full Rh.
inline Game game_2dof() {
  Mat M(2, 2), D(2, 2), K(2, 2);
  M << 2, 0.2, 0.2, 1.5;
  D << 2, 0.3, 0.3, 1.5;
  K << 1, 0.2, 0.2, 0.8;
  Weights w;
  w.Qhh = Eigen::Vector4d(1, 2, 0.5, 0.4).asDiagonal();
  w.Qhr = Mat::Zero(4, 4);
  w.Qrh = Mat::Zero(4, 4);
  w.Qrr = Eigen::Vector4d(1.5, 0.5, 0.2, 0.3).asDiagonal();
  w.Rh.resize(2, 2);
  w.Rh << 0.05, 0.01, 0.01, 0.08;
  w.Rr = v2(0.05, 0.06).asDiagonal();
  Vec rh(4), rr(4);
  rh << 1, -0.5, 0, 0;
  rr << 0.5, 0.2, 0, 0;
  return make_game(Plant{M, D, K}, w, rh, rr);
}

struct Discrete {
  Mat Ad, Bhd, Brd;
};
inline Discrete discretise(const Game& g, double dt) {
  const int ns = g.n_state(), n = g.dof();
  Mat aug = Mat::Zero(ns + 2 * n, ns + 2 * n);
  aug.topLeftCorner(ns, ns) = g.A;
  aug.block(0, ns, ns, n) = g.Bh;
  aug.block(0, ns + n, ns, n) = g.Br;
  const Mat E = (aug * dt).exp();
  return {E.topLeftCorner(ns, ns), E.block(0, ns, ns, n), E.block(0, ns + n, ns, n)};
}

// Appends `steps` samples of the closed loop with u_h = -K_h (z - s_h) + noise(k) and
// u_r = -K_r (z - s_r), efforts held over each step; t continues from the last sample.
inline void simulate(const Game& g, const Mat& K_h, const Vec& s_h, const Mat& K_r, const Vec& s_r,
                     const Vec& z0, int steps, double dt, const std::function<Vec(int)>& noise,
                     IocData& out) {
  const Discrete d = discretise(g, dt);
  const int n = g.dof(), ns = g.n_state();
  const long start = out.rows();
  const double t0 = start == 0 ? 0.0 : out.t(start - 1) + 1.0;
  out.dof = n;
  out.t.conservativeResize(start + steps);
  out.z.conservativeResize(start + steps, ns);
  out.u_h.conservativeResize(start + steps, n);
  out.u_r.conservativeResize(start + steps, n);
  Vec z = z0;
  for (int k = 0; k < steps; ++k) {
    Vec uh = -K_h * (z - s_h);
    if (noise) uh += noise(k);
    const Vec ur = -K_r * (z - s_r);
    out.t(start + k) = t0 + k * dt;
    out.z.row(start + k) = z.transpose();
    out.u_h.row(start + k) = uh.transpose();
    out.u_r.row(start + k) = ur.transpose();
    z = d.Ad * z + d.Bhd * uh + d.Brd * ur;
  }
}

inline double rel(const Mat& a, const Mat& b) { return (a - b).norm() / b.norm(); }

}  // namespace phrisim::test
