// The differential game of math.md: plant matrices, the players' weights and references.
#pragma once
#include <optional>
#include <string>
#include <string_view>

#include "common/types.h"

namespace phrisim {

enum class ControllerType { cgt, lqr, ncgt };
const char* to_string(ControllerType t);  // "cgt" | "lqr" | "ncgt"
// The inverse of to_string; nullopt for any other text.
std::optional<ControllerType> controller_type_from_string(std::string_view s);

// Cartesian impedance plant M a + D v + K dx = u_h + u_r with n = M.rows() DOF.
struct Plant {
  Mat M, D, K;  // n x n
  int dof() const { return static_cast<int>(M.rows()); }
};

// Cost weights (eqs. 5-6). Q_* are 2n x 2n on z = [dx; v]; R_* are n x n.
// R_hr, R_rh are NCGT's optional cross weights (each player's cost of the other's effort);
// empty or zero means none.
struct Weights {
  Mat Qhh, Qhr, Qrh, Qrr;
  Mat Rh, Rr;
  Mat Rhr, Rrh;
};

// The game the controllers solve: z' = A z + B_h u_h + B_r u_r.
struct Game {
  Mat A, Bh, Br;  // 2n x 2n, 2n x n, 2n x n
  Weights w;
  Vec ref_h, ref_r;  // 2n each
  int n_state() const { return static_cast<int>(A.rows()); }
  int dof() const { return static_cast<int>(Bh.cols()); }
};

// The plant as z' = A z + B u with u = u_h + u_r: A = [[0, I], [-M^-1 K, -M^-1 D]],
// B = [[0], [M^-1]] (M^-1 by Cholesky). Throws std::invalid_argument naming the matrix whose
// size does not fit, or when M is not symmetric positive definite.
struct PlantStateSpace {
  Mat A, B;  // 2n x 2n, 2n x n
};
PlantStateSpace plant_state_space(const Plant& plant);

// The game on that plant: B_h = B_r = B.
Game make_game(const Plant& plant, const Weights& w, const Vec& ref_h, const Vec& ref_r);

// Q_h = alpha Q_hh + (1-alpha) Q_rh, Q_r = alpha Q_hr + (1-alpha) Q_rr, Q_gt = Q_h + Q_r.
struct CombinedWeights {
  Mat Q_h, Q_r, Q_gt;
};
CombinedWeights combine_weights(const Weights& w, double alpha);

}  // namespace phrisim
