// Inverse optimal control: from a recorded run, the human's feedback gain and set-point, then
// the cost weights (Qhh diagonal, Rh) for which the assumed game produces that gain.
//
// Step (a), the gain: ordinary least squares of u_h on [z, 1] (u_h = -K z + c), with a
// condition check on the centred, column-standardised regressors; s = [K_x^-1 c; 0] (the
// set-point's velocity components are 0). With set-point changes (task.ref_h_schedule) each
// segment of rows gets its own intercept c_j, hence its own set-point, and K is shared.
// Step (b), the weights: the optimality conditions of the assumed game are linear in the
// unknowns (diag Qhh, Rh symmetric, P symmetric) once the gains are fixed:
//   LQR :  A'P + P A - K_h'R_h K_h + a Qhh + (1-a) Qrh = 0,            B_h'P = R_h K_h
//   NCGT:  Acl'P + P Acl + K_h'R_h K_h + a Qhh + (1-a) Qrh + K_r'R_hr K_r = 0,
//          B_h'P = R_h K_h,   Acl = A - B_h K_h - B_r K_r
//   CGT :  A'P + P A - a K_h'R_h K_h - (1-a) K_r'R_r K_r + Q_gt = 0,
//          B_h'P = a R_h K_h,  B_r'P = (1-a) R_r K_r,
//          Q_gt = a Qhh + (1-a) Qrh + a Qhr + (1-a) Qrr
// solved as one (row-equilibrated) linear least-squares problem. When the equations are
// homogeneous (LQR/NCGT without Qrh and cross weights) the scale is free and fixed by
// Qhh[0][0] = 1; otherwise (CGT: the robot's weights) the weights are absolute. Sign
// constraints diag Qhh >= 0 by an active set; Rh must come out positive definite, else the
// gain is not optimal for the assumed game and the fit fails with that reason.
// Standard errors: delta method, cov(weights) = J cov(K) J', J = d(weights)/d(K_h) by central
// differences of step (b) without the sign constraints (a weight the active set holds at 0
// still shows how poorly it is determined), cov(K) from the regression residual covariance
// (white residuals assumed: coloured effort noise makes them optimistic).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "controllers/game.h"

namespace phrisim {

// The columns of trajectory.csv that IOC uses; row i is sample i.
struct IocData {
  std::string source;  // file name, for messages
  int dof = 0;
  Vec t;    // N
  Mat z;    // N x 2n: [x_1..x_n, v_1..v_n]
  Mat u_h;  // N x n
  Mat u_r;  // N x n, or N x 0 when the file has no ur_* columns
  int rows() const { return static_cast<int>(t.size()); }
};

// Read from trajectory.csv by io/ioc_csv.h (read_ioc_csv).

struct IocOptions {
  int min_rows = 100;
  double max_condition = 1e8;  // of the centred, column-standardised regressors
  // CGT/NCGT need the robot's gain K_r: when empty, it is estimated from ur_* if the data
  // have them, else taken from the robot's controller solved on the scenario's game.
  Mat K_r;
  double fd_step = 1e-6;  // relative step of the finite differences for the standard errors
  // Times at which the human's set-point may change (task.ref_h_schedule): the rows from each
  // on get an intercept of their own in step (a); the gain is shared. Increasing; each must
  // leave rows on both sides.
  std::vector<double> setpoint_changes;
};

struct IocFit {
  ControllerType game = ControllerType::cgt;  // the game the fit assumed
  double alpha = 0.5;
  Mat gain;      // K_h (n x 2n), u_h = -K_h (z - s)
  Vec setpoint;  // s (2n), velocity components 0 (the first segment's)
  std::vector<std::pair<double, Vec>> setpoint_schedule;  // [t, s] from each set-point change on
  Mat Qhh;                                                // 2n x 2n, diagonal
  Mat Rh;                                                 // n x n
  Mat Qhh_std_error;                  // 2n x 2n diagonal (0 where fixed by the normalisation)
  Mat Rh_std_error;                   // n x n
  Mat K_r;                            // the robot gain the inverse problem used (empty for LQR)
  std::string K_r_source;             // "data" | "scenario" | "given" | "" (LQR)
  bool normalised = false;            // true when Qhh[0][0] = 1 fixed the scale
  double gain_residual = 0;           // ||U - [Z 1] Theta||_F / ||U||_F
  double weight_residual = 0;         // sum ||equation residuals||_F / sum of the terms' norms
  double condition = 0;               // of the standardised regression
  double reproduced_gain_error = -1;  // ||K_h(fitted weights) - gain|| / ||gain|| (-1: not run)
  long samples = 0;
  std::string source;  // where it was read from (read_ioc_fit), for messages
};

// (a) only: gain, set-point, residual and the covariance of vec(K_h) (column-major, n*2n).
struct GainFit {
  Mat K;
  Vec c;                        // the first segment's intercept
  std::vector<Vec> c_segments;  // one intercept per segment
  Vec setpoint;
  double residual = 0;
  double condition = 0;
  Mat cov_vecK;
};
// `segment_starts`: the rows at which a new intercept starts (increasing, inside (0, rows)).
GainFit fit_gain(const Mat& z, const Mat& u, const IocOptions& opt, const std::string& what,
                 const std::vector<long>& segment_starts = {});

// (b) only: the weights for which `game` (plant and the robot's weights) yields K_h. Throws
// RunError with the reason when no admissible weights exist.
struct WeightFit {
  Mat Qhh, Rh;
  double residual = 0;
  bool normalised = false;
};
WeightFit fit_weights(const Game& game, ControllerType type, double alpha, const Mat& K_h,
                      const Mat& K_r);

// The whole fit. Throws InputError (bad or too-short data) or RunError (no admissible weights).
IocFit fit_ioc(const IocData& data, const Game& game, ControllerType type, double alpha,
               const IocOptions& opt = {});
// Why the fitted gain is not identified by the data, or "" when it is: the weights do not
// reproduce the gain (reproduced_gain_error above 5 %, or not finite), or the regression is
// ill-conditioned (condition above 1e6: the data cannot tell some gains apart, e.g. the
// off-diagonal ones of a run that moved along one axis).
std::string identifiability_problem(const IocFit& fit);

// The CSV reader is io/ioc_csv.h; the fit file (write and read) scenario/ioc_fit_file.h; the
// fit of a whole scenario runner/from_scenario.h (fit_ioc_from_csv).

}  // namespace phrisim
