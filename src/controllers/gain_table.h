// Gains of one controller type precomputed on an alpha grid and interpolated, so that a policy
// whose alpha moves every step never solves a Riccati equation in the loop.
#pragma once
#include <vector>

#include "controllers/controllers.h"

namespace phrisim {

// Where the nodes sit in [lo, hi] and how values between them are made.
enum class GainGrid {
  uniform,    // equal steps in alpha
  chebyshev,  // Chebyshev points of the second kind (clustered at the ends)
  logit,      // equal steps in log(alpha / (1 - alpha)): the gains' branch points at alpha = 0
              // and 1 move to infinity, so a local cubic has a near-uniform relative error
};
enum class GainInterp {
  linear,       // between the two neighbouring nodes
  cubic,        // Lagrange cubic through the four nearest nodes (local, C0)
  barycentric,  // the global polynomial through every node (chebyshev grid only)
};

struct GainTableOptions {
  GainGrid grid = GainGrid::chebyshev;
  GainInterp interp = GainInterp::barycentric;
  // Node spacing of the uniform grid in alpha (the range is cut into ceil((hi - lo) / step)
  // equal steps) and of the logit grid in logit units; or the number of Chebyshev nodes.
  double step = 0.01;
  double logit_step = 0.05;
  int chebyshev_nodes = 65;
  // With the Chebyshev grid and barycentric interpolation: resample that (spectrally
  // accurate) interpolant once, at construction, onto a logit grid of this step and
  // interpolate per step with the local cubic there (4 nodes per evaluation instead of all).
  // 0 keeps the global interpolant.
  double resample_logit_step = 0.0125;
};
// The default (chosen by measurement, see docs/beyond-the-paper.md): 65 Chebyshev solves,
// resampled onto a 0.0125 logit grid, local cubic per step.
GainTableOptions default_gain_table_options();

// The interpolated quantities of one controller: efforts u_i = -K_i (z - s_i).
struct InterpolatedGains {
  Mat K_h, K_r;  // n x 2n
  Vec s_h, s_r;  // 2n
};

class GainTable {
 public:
  // Solves `type`'s game at every node of [lo, hi] (0 < lo <= hi < 1) and at every alpha of
  // `exact` (which must lie in [lo, hi]); at those alphas eval() returns the direct solve
  // bitwise. lo == hi makes a table of that one alpha. Throws RunError naming the alpha and
  // the reason when a node cannot be solved, InputError for a bad range or options.
  GainTable(const Game& g, ControllerType type, double lo, double hi,
            const std::vector<double>& exact = {},
            const GainTableOptions& opt = default_gain_table_options());

  // Writes the gains at alpha (clamped to [lo, hi]) into `out`; allocates nothing once `out`
  // has the right sizes. Returns true when the value is an exact node (a direct solve).
  bool eval(double alpha, InterpolatedGains& out) const;
  // Only the robot's half (K_r, s_r): what a blended-out controller needs.
  void eval_robot(double alpha, Mat& K_r, Vec& s_r) const;
  // The full direct solve at an exact alpha (a node or one of `exact`), or nullptr.
  const ControllerGains* exact_gains(double alpha) const;
  // The references moved (task.ref_h_schedule): the set-points follow at every node, with no
  // solve (CGT: z_ref = G_h ref_h + G_r ref_r from the G_i stored per node, so eval() then
  // interpolates the z_ref of the new references; LQR, NCGT: s_i = ref_i). One pass over the
  // nodes; the gains are untouched.
  void set_references(const Vec& ref_h, const Vec& ref_r);

  ControllerType type() const { return type_; }
  double lo() const { return lo_; }
  double hi() const { return hi_; }
  // The interpolation nodes (after resampling: the logit grid, not direct solves).
  const std::vector<double>& nodes() const { return nodes_; }
  // The alphas solved directly (eval() is bitwise the solve there).
  const std::vector<double>& solved_alphas() const { return exact_alpha_; }
  int dof() const { return n_; }

 private:
  // Node weights for alpha: the first node index and up to nodes_.size() weights.
  int weights(double alpha, double* w) const;
  void combine(double alpha, double* packed, long rows) const;
  void resample(double logit_step);

  ControllerType type_;
  GainTableOptions opt_;
  double lo_, hi_;
  double logit_lo_ = 0, logit_hi_ = 0;
  int n_;
  std::vector<double> nodes_;  // interpolation nodes, increasing
  std::vector<double> bary_;   // barycentric weights (barycentric interpolation)
  // Packed [K_r(:); s_r; K_h(:); s_h] per node (column), the rows eval() interpolates; for CGT
  // followed by [G_h(:); G_r(:)] (resampled with the rest, read only by set_references).
  Mat data_;
  long step_rows_ = 0;
  std::vector<ControllerGains> exact_;  // direct solves at the nodes and the `exact` alphas
  std::vector<double> exact_alpha_;     // sorted, parallel to exact_
};

// Largest relative error of the table against direct solves at `alphas`: for each alpha,
// max over K_h, K_r, s_h, s_r of ||interp - direct||_F / max(||direct||_F, tiny).
struct TableError {
  double max_rel = 0;
  double at_alpha = 0;
  const char* worst = "";  // which quantity
};
TableError table_error(const GainTable& t, const Game& g, const std::vector<double>& alphas);

}  // namespace phrisim
