// The robot's three controllers (math.md): CGT, LQR and NCGT, as free functions returning the
// gains of both players. Efforts are u_i = -K_i (z - s_i).
#pragma once
#include <string>
#include <vector>

#include "controllers/care.h"
#include "controllers/game.h"

namespace phrisim {

struct ControllerGains {
  ControllerType type = ControllerType::cgt;
  double alpha = 0.5;
  Mat K_h, K_r;  // n x 2n each: full blocks
  Vec s_h, s_r;  // set-points: z_ref for CGT (both), ref_h / ref_r for LQR and NCGT
  Vec z_ref;     // CGT only: the shared reference (empty otherwise)
  Mat G_h, G_r;  // CGT only: z_ref = G_h ref_h + G_r ref_r, G_i = pinv(Q_gt) Q_i (independent
                 // of the references, so the set-points can follow them without a solve)
  std::vector<int> z_ref_undetermined;  // CGT: components of z_ref in the null space of Q_gt
  Mat P_h, P_r;                         // Riccati solutions (CGT: the joint P in P_h, P_r empty)
  Mat A_cl;                             // A - B_h K_h - B_r K_r
  CVec eig_closed_loop;
  double residual = 0;  // largest relative residual of the Riccati equation(s) solved
  int iterations = 0;   // NCGT: iterations used
  SolveStatus status = SolveStatus::invalid_input;
  std::string message;  // why, when status != ok
  bool ok() const { return status == SolveStatus::ok; }

  // Efforts at state z.
  Vec u_h(const Vec& z) const { return -K_h * (z - s_h); }
  Vec u_r(const Vec& z) const { return -K_r * (z - s_r); }

  // The references moved (the gains do not depend on them): CGT z_ref = s_h = s_r =
  // G_h ref_h + G_r ref_r; LQR and NCGT s_h = ref_h, s_r = ref_r. Throws std::invalid_argument
  // for CGT gains without G_h, G_r (interpolated gains: the gain table moves those) or for
  // references of the wrong size.
  void set_references(const Vec& ref_h, const Vec& ref_r);
};

struct NcgtOptions {
  int max_iterations = 200;  // Lyapunov (Gauss-Seidel) iterations from the LQR gains
  int max_newton = 50;       // Newton iterations on the coupled equations if those fail
  double residual_tol = 1e-10;
  // Optional starting point (both or neither; 2n x 2n symmetric) instead of the LQR solutions,
  // used to check that different starts reach the same Nash solution.
  Mat initial_Ph, initial_Pr;
  bool newton_only = false;  // skip the Riccati iteration, start Newton at the initial point
};

// Relative residuals of the two coupled NCGT equations (each defined like the CARE one: the
// Frobenius norm of the equation over the sum of the norms of its terms), given P_h, P_r.
struct NcgtResiduals {
  double human = 0, robot = 0;
  double max() const { return human > robot ? human : robot; }
};
NcgtResiduals ncgt_residuals(const Game& g, double alpha, const Mat& P_h, const Mat& P_r);

// Joint LQR with B = [B_h B_r], R_gt = blkdiag(alpha R_h, (1-alpha) R_r), Q_gt; full K blocks;
// z_ref = pinv(Q_gt) (Q_h ref_h + Q_r ref_r).
ControllerGains solve_cgt(const Game& g, double alpha);
// Each player's own LQR on (A, B_i, Q_i, R_i) towards its own reference.
ControllerGains solve_lqr(const Game& g, double alpha);
// Feedback Nash: coupled AREs; iterate from the LQR gains, Newton fallback; requires the
// residual <= tol and A_cl Hurwitz, otherwise status != ok with the reason.
ControllerGains solve_ncgt(const Game& g, double alpha, const NcgtOptions& opt = {});
ControllerGains solve_controller(const Game& g, ControllerType type, double alpha);

}  // namespace phrisim
