// Run metrics: costs J_h, J_r (eqs. 5-6) on each window [0, T], E_u (eq. 18), settling time,
// overshoot, final state. Costs are integrated exactly for the impedance model: per step with
// the efforts held (StepCostIntegrator), or in one closed form for an LTI closed loop.
#pragma once
#include <cstdio>
#include <vector>

#include "controllers/controllers.h"

namespace phrisim {

struct WindowMetrics {
  double T = 0;
  double J_h = 0, J_r = 0;
  double E_u = 0;  // eq. 18 on [0, T]
};

struct RunMetrics {
  std::vector<WindowMetrics> windows;
  double E_u = 0;            // eq. 18 on [0, duration]
  double settling_time = 0;  // s: last leaving of the 2 % band around the final position
  double overshoot_pct = 0;  // % of the travel, beyond the final position
  Vec final_state;
};

// The augmented integrands of J_h and J_r as quadratic forms in w = [z; u_h; u_r; 1].
struct CostForms {
  Mat S_h, S_r;
};
CostForms cost_forms(const Game& g);

// Integrates J_h, J_r and E_u step by step: over [t_k, t_k + dt) the efforts are held and the
// state follows the impedance model, so each step's integral is the exact w_k' W w_k.
class StepCostIntegrator {
 public:
  StepCostIntegrator(const Game& g, double dt, const std::vector<double>& windows);
  // Adds step k (t_k = k dt) with state z_k, applied efforts and the nominal human effort.
  // Returns the step's integrals of the J_h and J_r integrands over [t_k, t_k + dt).
  struct StepCosts {
    double J_h, J_r;
  };
  StepCosts add_step(long k, const Vec& z, const Vec& u_h, const Vec& u_r, const Vec& u_h_nominal);
  // The human's target is ref_h for the steps added from now on (eqs. 5-6 with r_h(t)).
  void set_ref_h(const Vec& ref_h);
  // Both targets (moving references: called every step, the targets held over the step).
  void set_refs(const Vec& ref_h, const Vec& ref_r);
  // Completed windows; windows not reached (a run stopped early) keep what was integrated.
  std::vector<WindowMetrics> windows() const;
  // E_u over everything added so far.
  double E_u_total() const;

 private:
  struct Window {
    double T;
    long full_steps;  // steps entirely inside [0, T]
    double frac;      // length of the partial step at the end (0 when T is on the grid)
    Mat W_h_part, W_r_part;
    double J_h = 0, J_r = 0, du = 0, umax = 0;
  };
  void build_step_forms();  // W_h_, W_r_ and the windows' partial steps, for g_'s references

  Game g_;
  Mat F_;  // held-effort dynamics of w
  double dt_;
  int n_;
  Mat W_h_, W_r_;
  Vec w_;
  std::vector<Window> windows_;
  double du_total_ = 0, umax_total_ = 0;
};

// Costs of the LTI closed loop z' = A_cl z + c (noise-free ideal human, fixed gains), exact on
// each window: one block exponential per window.
std::vector<WindowMetrics> closed_form_costs(const Game& g, const ControllerGains& robot,
                                             const Mat& K_h, const Vec& s_h, const Vec& z0,
                                             const std::vector<double>& windows);

// One piece of a piecewise affine closed loop (the references change, the gains do not): from
// t0, where the state is z0, until the next segment's t0. Efforts u_h = -K_h (z - s_h),
// u_r = -K_r (z - s_r); the costs' r_h is ref_h (r_r stays the game's).
struct AffineSegment {
  double t0 = 0;
  Vec z0, ref_h;
  Mat K_h, K_r;
  Vec s_h, s_r;
};
// The same, exact on each window [0, T] for segments in increasing t0 (the first at 0): per
// segment one block exponential (Van Loan) over its part of the window, summed.
std::vector<WindowMetrics> closed_form_costs(const Game& g, const std::vector<AffineSegment>& segs,
                                             const std::vector<double>& windows);

// Settling time (2 % band around the final position) and overshoot (% of the travel) from the
// sampled positions; `pos` holds n values per sample, samples at t = j * out_dt.
void settling_and_overshoot(const std::vector<double>& pos, int n, double out_dt,
                            double& settling_time, double& overshoot_pct);

// The sampled positions of a run (n per output sample), for the settling time and overshoot,
// which need the final position and so a second pass. Kept in memory up to kChunk values, then
// spilled chunk by chunk to an anonymous temporary file (tmpfile), so that the memory of a long
// run stays bounded (1 h at 1 kHz is 29 MB per DOF otherwise). A chunk that cannot be spilled
// stays in memory: the result is exact either way.
class PositionRecord {
 public:
  explicit PositionRecord(int n) : n_(n) {}
  ~PositionRecord();
  PositionRecord(const PositionRecord&) = delete;
  PositionRecord& operator=(const PositionRecord&) = delete;

  void append(const double* p);  // n values
  int dof() const { return n_; }
  size_t samples() const { return samples_; }
  const std::vector<double>& first() const { return first_; }  // the first sample's n values
  const std::vector<double>& last() const { return last_; }
  // Calls f(values, count) on consecutive runs of samples, in order (n * count values). Returns
  // false when spilled data could not be read back.
  template <class F>
  bool for_each_chunk(F&& f) const;

  static constexpr size_t kChunk = size_t{1} << 16;  // doubles per chunk (512 kB)

 private:
  struct Chunk {
    long offset = -1;  // in the spill file, or -1: `data` holds the values
    size_t values = 0;
    std::vector<double> data;
  };
  void spill_current();
  bool read_chunk(const Chunk& c, std::vector<double>& buf) const;

  int n_;
  size_t samples_ = 0;
  std::vector<Chunk> chunks_;    // complete chunks, in order
  std::vector<double> current_;  // the chunk being filled
  std::vector<double> first_, last_;
  std::FILE* spill_ = nullptr;
  bool spill_tried_ = false;
};

template <class F>
bool PositionRecord::for_each_chunk(F&& f) const {
  std::vector<double> buf;
  for (const Chunk& c : chunks_) {
    if (c.offset < 0) {
      f(c.data.data(), c.values / static_cast<size_t>(n_));
      continue;
    }
    if (!read_chunk(c, buf)) return false;
    f(buf.data(), c.values / static_cast<size_t>(n_));
  }
  if (!current_.empty()) f(current_.data(), current_.size() / static_cast<size_t>(n_));
  return true;
}

// The same from a record (one pass over it). NaN for both when spilled data are unreadable.
void settling_and_overshoot(const PositionRecord& pos, double out_dt, double& settling_time,
                            double& overshoot_pct);

}  // namespace phrisim
