// Stability of the interaction loop as it is stepped (an analysis, not a simulation; Eigen
// only). The sampled loop of a run with fixed gains is linear in the stacked state
//   X_k = [z_k; e_{k-1}; ...; e_{k-d}; y_{k-1}; p_k]
// with e_j = -s K_h z_j the human's law on the state it perceives (delay d steps), y the lag
// filter's output (human.lag, pole a = e^{-dt/lag}) and p the force the admittance reads when
// it reads the measurement of the previous step (the UR5's sensor, with its first-order filter
// gain g). Per step:
//   h_k = e_{k-d} (d > 0) or -s K_h z_k,   u_k = a y_{k-1} + (1 - a) h_k   (u_k = h_k without lag)
//   f_k = p_k (sensor lag) or u_k,          z_{k+1} = Phi z_k + Gamma (f_k - K_r z_k)   (ZOH)
//   p_{k+1} = p_k + g (u_k - p_k)
// The set-points only add a constant and do not change stability; the rate limit, saturation,
// noise and deadband are left out (they are not linear). The loop is stable iff the spectral
// radius of the stacked matrix is < 1.
#pragma once
#include <complex>
#include <optional>

#include "common/types.h"

namespace phrisim {

struct SampledLoop {
  Mat A, B;      // the plant the loop steps (2n x 2n, 2n x n; with human.arm_mass)
  Mat K_h, K_r;  // the human's law gain (unscaled) and the robot's gain (n x 2n)
  double dt = 0.001;
  int delay_steps = 0;
  double lag_pole = 0;       // e^{-dt/lag}; 0 = no lag
  bool sensor_lag = false;   // the admittance reads the force measured over the previous step
  double sensor_gain = 1.0;  // the sensor filter's gain -expm1(-dt/tau); 1 = no filter
};

// The stacked closed-loop matrix for gain scale s (the layout above).
Mat sampled_loop_matrix(const SampledLoop& L, double gain_scale);

// The spectral radius of the sampled loop at gain scale s. DOFs that do not couple in A, B,
// K_h, K_r (entries below 1e-12 of the matrix's largest) are analysed as separate loops (the
// same eigenvalues; a 6-DOF diagonal task with a delay is six small problems).
double sampled_spectral_radius(const SampledLoop& L, double gain_scale);

// The smallest s >= 0 at which the sampled loop's spectral radius reaches 1: the largest
// human.gain_scale the loop stays stable for. 0 when the loop is unstable without the human;
// nullopt when it stays stable up to 1e6. A 1-DOF group (every diagonal task) is solved on the
// unit circle: the first s at which 1 + s g(e^{j th}) = 0 for the loop function g of the
// delayed, filtered human (a scan of th with bisection to the last bit; no eigenvalues); a
// coupled group by the dense search below.
std::optional<double> max_gain_scale_sampled(const SampledLoop& L);
// The same by eigenvalues of the stacked matrix: a grid from s = 1e-3 by factors of 2 up to
// 1e6, refined by bisection to 1e-10 relative (the reference the fast path is checked against).
std::optional<double> max_gain_scale_sampled_dense(const SampledLoop& L);

// The ideal continuous loop z' = (A - B (s K_h + K_r)) z: its eigenvalues at scale s, and the
// smallest s >= 0 at which an eigenvalue reaches Re >= 0 (the same search); nullopt = none.
Eigen::VectorXcd continuous_eigenvalues(const SampledLoop& L, double gain_scale);
std::optional<double> max_gain_scale_continuous(const SampledLoop& L);

// Positive realness of the robot side seen by the human: G(jw) = C (jw I - A + B K_r)^-1 B from
// u_h to the handle velocity v (C = [0 I]). `min_re` is the minimum over w in [w_lo, w_hi] of
// the smallest eigenvalue of (G + G^H) / 2 (a log grid of 400 points refined by golden-section
// search), reached at `omega`; passive means min_re >= 0 and A - B K_r stable.
struct PositiveRealResult {
  double min_re = 0;
  double omega = 0;  // rad/s
  bool stable = true;
  bool passive() const { return stable && min_re >= -1e-12; }
};
PositiveRealResult positive_real_check(const Mat& A, const Mat& B, const Mat& K_r, double w_lo,
                                       double w_hi);
// The same on the whole n x n G(jw) at every frequency (positive_real_check splits G into the
// DOF groups that do not couple, as the stability analysis does; the reference for tests).
PositiveRealResult positive_real_check_dense(const Mat& A, const Mat& B, const Mat& K_r,
                                             double w_lo, double w_hi);
// The smallest eigenvalue of the Hermitian part of G(jw).
double hermitian_part_min(const Mat& A, const Mat& B, const Mat& K_r, double omega);

}  // namespace phrisim
