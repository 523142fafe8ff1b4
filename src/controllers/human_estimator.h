// Online estimation of the human's control law from what a robot sees (interface.md "What the
// robot knows about the human"): the state z, the measured human force f_meas and the robot's
// own effort u_r. The law estimated is u_h = -K_h z + c (set-point s_h = [K_x^-1 c; 0], K_x the
// position block of K_h), or for a moving reference u_h = -L_h (z - z_ref(t)) + c_b.
// Eigen only: an estimator sees vectors, never an engine or a scenario.
//
// Kinds:
//  rls      recursive least squares on u_h = -K_h z + c, regressor phi = [-z; 1], exponential
//           forgetting lambda, with a guard against covariance wind-up when the data stop
//           exciting (at rest): `directional` (default) forgets only along the direction each
//           sample informs (Kulhavy & Karny 1984), so the information in unexcited directions
//           is kept; otherwise uniform forgetting with P's eigenvalues held at or below the
//           initial covariance once trace(P) exceeds its initial value. With lambda = 1 both
//           are ordinary RLS: the ridge least-squares solution with the prior weighted 1/P0.
//           A human who changes its target moves c, not K_h: a prediction error above
//           `jump_threshold` times its running RMS is taken for such a jump, and c's covariance
//           is reset (c forgets, K_h keeps what it knew), so the estimate follows the new
//           target within a few samples without spoiling K_h. 0 = plain RLS.
//  observer Li et al. 2019: a state observer xh' = A xh + B (u_r + uh_est) - Gamma (xh - z),
//           uh_est = -L_h e + c_b, e = z - z_ref, and the gradient update Ph' = G (xh - z) e',
//           L_h = R_h^-1 B' Ph (R_h = I: Li's L_h = B' Ph), c_b' = -g_c B' (xh - z). Discretised
//           with the plant's exact zero-order hold (Phi = e^(A dt)), so on the linear engine the
//           observer error is exactly 0 at the true law. Ph is kept symmetric with its actuated
//           rows (those B reaches) authoritative, as Li's reference code does. `update` picks
//           Li's gradient, its normalised form, or a least-squares step on the same observer
//           error (ObserverUpdate).
//  force    the authors' baseline: the target moves along the integrated measured force,
//           s_x' = k_f f_meas; K_h stays the prior.
// Identifiability (rls, observer): the data's information matrix (no prior; forgotten like the
// estimate) of the regressors (rls: [-z; 1]; observer: [e; 1]) scaled to unit diagonal;
// identifiable while its smallest eigenvalue over its largest exceeds `identifiable_rcond`.
// force: identifiable once a non-zero force was measured (it estimates the target only).
#pragma once
#include <memory>
#include <string>

#include "common/problem.h"
#include "common/types.h"

namespace phrisim {

enum class EstimatorKind { rls, observer, force };
const char* to_string(EstimatorKind k);  // "rls" | "observer" | "force"

// How the observer adapts its estimate of the partner's law (docs/estimation.md).
//  gradient            Li et al. 2019: Ph' = G xt e'.
//  normalised_gradient Ph' = G xt e' / (1 + |e|^2): bounded steps for large errors.
//  least_squares       an information-weighted step (a deviation from Li): the observer's
//                      one-step prediction error xt_k+1 - (Phi - Gd) xt_k = Bd (uh_est - u_h)
//                      gives the effort error, and [L_h, c_b] take the recursive least-squares
//                      step on the regressor [-e; 1] (directional forgetting, intercept jump
//                      detection as rls). It uses the state only, like Li's observer.
enum class ObserverUpdate { gradient, normalised_gradient, least_squares };
const char* to_string(ObserverUpdate u);

struct EstimatorSpec {
  EstimatorKind kind = EstimatorKind::rls;
  double forgetting = 0.998;        // lambda in (0, 1] per sample (rls, and the information matrix)
  double initial_covariance = 1e4;  // rls: P0 = this * I
  bool directional = true;          // directional forgetting (rls and the information matrix)
  double jump_threshold = 10;       // rls: intercept-jump detection (0: off)
  // observer: the adaptation gain G = gamma * I (2n x 2n), or gamma_matrix when given.
  double gamma = 1.0;
  Mat gamma_matrix;
  Mat observer_gain;          // observer: Gamma (2n x 2n); empty = observer_pole * I
  double observer_pole = 20;  // 1/s
  double bias_gain = 0;       // observer: g_c (0: no intercept, Li's original law)
  ObserverUpdate update = ObserverUpdate::least_squares;  // observer
  // The partner's law is taken on the tracking error e = z - r(t) of the reference both know
  // (Li et al.'s setting): u = -K e + c. rls then regresses on [-e; 1]; the callers give the
  // observer Li's tracking law (EstimatorSetup::setpoint_law = false) and z_ref = r(t).
  bool tracking = false;
  double force_gain = 0.001;  // force: k_f, m/(N s)
  double identifiable_rcond = 1e-6;
};

// Keys relative to the estimator block (controller_check.cc): forgetting in (0, 1].
Problems check(const EstimatorSpec& e);

// The law as estimated: u_h = -K_h z + c.
struct HumanEstimate {
  Mat K_h;  // n x 2n
  Vec c;    // n
  Vec s_h;  // 2n: [K_x^-1 c; 0] (K_x: the position block; least squares if singular)
  Mat Ph;   // observer: the 2n x 2n estimate Ph_est (L_h = R_h^-1 B' Ph); empty otherwise
  bool identifiable = false;  // the information matrix is well conditioned now
  double rcond = 0;           // its scaled smallest / largest eigenvalue
  long samples = 0;
  long jumps = 0;  // rls: intercept jumps detected
};

class HumanEstimator {
 public:
  virtual ~HumanEstimator() = default;
  // One sample: over [t, t + dt) the human applied u_h (as measured: f_meas) at the state z,
  // the robot applied u_r. z_ref: the reference state the observer's error e = z - z_ref is
  // taken against (empty = zero; rls and force ignore it). Non-finite inputs are skipped.
  virtual void add(double t, const Vec& z, const Vec& u_h, const Vec& u_r,
                   const Vec& z_ref = Vec()) = 0;
  // The estimate after the samples so far (K_h and c at the prior before any).
  virtual const HumanEstimate& estimate() const = 0;
  virtual EstimatorKind kind() const = 0;
};

// The plant the estimator assumes (observer: z' = A z + B (u_h + u_r), exact ZOH with step dt)
// and its first guess. Throws std::invalid_argument for sizes that do not fit or a bad spec
// (forgetting outside (0, 1], non-positive covariance, gains, dt).
struct EstimatorSetup {
  Mat A, B;  // 2n x 2n, 2n x n
  Mat R_h;   // n x n, the observer's L_h = R_h^-1 B' Ph (empty = I)
  double dt = 0.001;
  Mat prior_K;  // n x 2n
  Vec prior_s;  // 2n: the prior set-point (c = K s)
  // observer: the law is a set-point law u_h = -K_h z + c whose intercept does not move with
  // z_ref (z_ref only centres the error e = z - z_ref, e.g. at the believed set-point, so that
  // a change of target at rest shows as a change of c, not of L_h); when z_ref moves, c_b is
  // re-based to keep the law. false: Li's tracking law u_h = -L_h (z - z_ref(t)) + c_b.
  bool setpoint_law = false;
};
std::unique_ptr<HumanEstimator> make_human_estimator(const EstimatorSpec& spec,
                                                     const EstimatorSetup& setup);

// [K_x^-1 c; 0] for a set-point law u = -K z + c (least squares when K_x is singular).
Vec law_setpoint(const Mat& K, const Vec& c);

// The human's cost implied by the observer's Ph (Li et al. 2019, sharing rule):
// Qh_est = -Ac' Ph - Ph Ac + Ph B R_h^-1 B' Ph with Ac = A - B L_r.
Mat implied_human_cost(const Mat& A, const Mat& B, const Mat& Ph, const Mat& L_r, const Mat& R_h);

}  // namespace phrisim
