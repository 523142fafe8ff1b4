// Costs of eqs. 5-6, integrated exactly on a linear plant (Van Loan block exponential).
#pragma once
#include "controllers/game.h"

namespace phrisim {

// Instantaneous integrands of J_h and J_r (math.md "Costs on a window").
double cost_rate_h(const Game& g, const Vec& z, const Vec& u_h);
double cost_rate_r(const Game& g, const Vec& z, const Vec& u_r);

// Integral of w(s)' S w(s) ds over [0, h] for w' = F w (F square): returns the symmetric W
// with integral = w(0)' W w(0). Computed exactly with one block matrix exponential.
Mat quadratic_integral(const Mat& F, const Mat& S, double h);

}  // namespace phrisim
