// Continuous algebraic Riccati equation 0 = A'P + P A - P B R^-1 B' P + Q.
#pragma once
#include <limits>
#include <string>

#include "common/types.h"

namespace phrisim {

enum class SolveStatus {
  ok,
  invalid_input,    // wrong sizes, non-finite entries, R not positive definite, Q not symmetric
  not_stabilising,  // no stabilising solution (not stabilisable / not detectable)
  no_convergence,   // an iteration hit its cap
  inaccurate,       // a solution was found but its relative residual is above tolerance
};
const char* to_string(SolveStatus s);

struct CareResult {
  Mat P;  // symmetric stabilising solution
  Mat K;  // R^-1 B' P
  // NaN when no candidate P was produced (a failed solve has no residual to report).
  double residual =
      std::numeric_limits<double>::quiet_NaN();  // ||A'P + PA - PBR^-1B'P + Q||_F /
                                                 // (||A'P||+||PA||+||PBR^-1B'P||+||Q||)
  bool stabilising = false;                      // A - B K Hurwitz
  SolveStatus status = SolveStatus::invalid_input;
  std::string message;  // why, when status != ok
  std::string method;   // which algorithm produced P (e.g. "slicot-sb02od", "schur+newton")
  bool ok() const { return status == SolveStatus::ok; }
};

// Which algorithm solve_care uses. automatic (chosen by measurement, see bench/controllers):
// structure-preserving doubling first (fastest), then the balanced ordered-Schur method, then
// SLICOT SB02OD, each followed by Newton refinement when its residual is above refine_below;
// the first stabilising result within residual_tol is returned, else the best of the three
// (stabilising first, then the smaller residual) with every path's reason in the message.
enum class CareMethod { automatic, schur_newton, slicot, sda };

struct CareOptions {
  double residual_tol = 1e-10;  // relative residual required for status ok
  int newton_steps = 2;         // Newton (Kleinman) refinement steps after the Schur solve
  // Newton steps are skipped once the relative residual is at or below this (rounding level).
  double refine_below = 1e-14;
  CareMethod method = CareMethod::automatic;
};

CareResult solve_care(const Mat& A, const Mat& B, const Mat& Q, const Mat& R,
                      const CareOptions& opt = {});

// Relative residual as defined in CareResult.
double care_residual(const Mat& A, const Mat& B, const Mat& Q, const Mat& R, const Mat& P);

// Stabilising means every eigenvalue of A - B K has real part below -1e3 eps ||A - B K||_F
// (a mode closer to the axis than rounding cannot be told from a marginal one).
bool is_hurwitz(const Mat& A_cl);

// Continuous Lyapunov equation A'X + X A + Q = 0 (A Hurwitz, Q symmetric) by Bartels-Stewart
// (LAPACK dgees + dtrsyl). Like solve_care it reports failure in a status, never throws:
// invalid_input for bad sizes, non-finite entries or a non-symmetric Q, no_convergence when the
// Schur form fails or the equation is singular (X empty then).
struct LyapunovResult {
  Mat X;
  SolveStatus status = SolveStatus::invalid_input;
  std::string message;  // why, when status != ok
  bool ok() const { return status == SolveStatus::ok; }
};
LyapunovResult solve_lyapunov(const Mat& A, const Mat& Q);

}  // namespace phrisim
