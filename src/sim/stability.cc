#include "sim/stability.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <Eigen/Eigenvalues>

#include "sim/linear_engine.h"

namespace phrisim {

namespace {

constexpr double kScaleLo = 1e-3, kScaleHi = 1e6;

double max_abs_eig(const Mat& T) {
  if (T.rows() == 0) return 0;
  if (!T.allFinite()) throw std::runtime_error("the sampled loop matrix is not finite");
  Eigen::EigenSolver<Mat> es(T, false);
  if (es.info() != Eigen::Success)
    throw std::runtime_error("the eigenvalues of the sampled loop did not converge");
  return es.eigenvalues().cwiseAbs().maxCoeff();
}

// The DOF groups that couple (connected components), each a sorted list of DOF indices.
std::vector<std::vector<int>> coupled_groups(const SampledLoop& L) {
  const int n = static_cast<int>(L.B.cols());
  auto tol = [](const Mat& M) { return 1e-12 * std::max(M.cwiseAbs().maxCoeff(), 1e-300); };
  const double tA = tol(L.A), tB = tol(L.B), tH = tol(L.K_h), tR = tol(L.K_r);
  std::vector<int> parent(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) parent[static_cast<size_t>(i)] = i;
  std::function<int(int)> root = [&](int i) {
    while (parent[static_cast<size_t>(i)] != i) i = parent[static_cast<size_t>(i)];
    return i;
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      bool c = false;
      for (int a : {i, n + i})
        for (int b : {j, n + j}) c = c || std::abs(L.A(a, b)) > tA;
      for (int a : {i, n + i}) c = c || std::abs(L.B(a, j)) > tB;
      for (int b : {j, n + j}) c = c || std::abs(L.K_h(i, b)) > tH || std::abs(L.K_r(i, b)) > tR;
      if (c) parent[static_cast<size_t>(root(i))] = root(j);
    }
  std::vector<std::vector<int>> groups;
  std::vector<int> index(static_cast<size_t>(n), -1);
  for (int i = 0; i < n; ++i) {
    const int r = root(i);
    if (index[static_cast<size_t>(r)] < 0) {
      index[static_cast<size_t>(r)] = static_cast<int>(groups.size());
      groups.emplace_back();
    }
    groups[static_cast<size_t>(index[static_cast<size_t>(r)])].push_back(i);
  }
  return groups;
}

SampledLoop restrict_to(const SampledLoop& L, const std::vector<int>& dofs) {
  const int n = static_cast<int>(L.B.cols()), m = static_cast<int>(dofs.size());
  std::vector<int> st;
  for (int i : dofs) st.push_back(i);
  for (int i : dofs) st.push_back(n + i);
  SampledLoop r = L;
  r.A = Mat(2 * m, 2 * m);
  r.B = Mat(2 * m, m);
  r.K_h = Mat(m, 2 * m);
  r.K_r = Mat(m, 2 * m);
  for (int a = 0; a < 2 * m; ++a) {
    for (int b = 0; b < 2 * m; ++b)
      r.A(a, b) = L.A(st[static_cast<size_t>(a)], st[static_cast<size_t>(b)]);
    for (int j = 0; j < m; ++j)
      r.B(a, j) = L.B(st[static_cast<size_t>(a)], dofs[static_cast<size_t>(j)]);
  }
  for (int i = 0; i < m; ++i)
    for (int b = 0; b < 2 * m; ++b) {
      r.K_h(i, b) = L.K_h(dofs[static_cast<size_t>(i)], st[static_cast<size_t>(b)]);
      r.K_r(i, b) = L.K_r(dofs[static_cast<size_t>(i)], st[static_cast<size_t>(b)]);
    }
  return r;
}

// Equal sizes and entries (Eigen's == asserts equal sizes; groups may differ in size).
bool equal(const Mat& a, const Mat& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && a == b;
}

// The precomputed ZOH of one group, so the search does one exponential per group.
struct Prepared {
  SampledLoop L;
  Mat Phi, Gam;
};

std::vector<Prepared> prepare(const SampledLoop& L) {
  std::vector<Prepared> out;
  const auto groups = coupled_groups(L);
  for (const auto& g : groups) {
    Prepared p;
    p.L = groups.size() == 1 ? L : restrict_to(L, g);
    // A group equal to an earlier one (x, y, z of a diagonal task) has its eigenvalues.
    const bool seen = std::any_of(out.begin(), out.end(), [&](const Prepared& q) {
      return equal(q.L.A, p.L.A) && equal(q.L.B, p.L.B) && equal(q.L.K_h, p.L.K_h) &&
             equal(q.L.K_r, p.L.K_r);
    });
    if (seen) continue;
    ZohSystem d = zoh_discretise(p.L.A, p.L.B, p.L.dt);
    p.Phi = std::move(d.Ad);
    p.Gam = std::move(d.Bd);
    out.push_back(std::move(p));
  }
  return out;
}

Mat stacked(const SampledLoop& L, const Mat& Phi, const Mat& Gam, double s) {
  const int n = static_cast<int>(L.B.cols()), nz = 2 * n, d = std::max(L.delay_steps, 0);
  const bool lag = L.lag_pole > 0, sensor = L.sensor_lag;
  const int ie = nz, iy = nz + n * d, ip = iy + (lag ? n : 0);
  const int N = ip + (sensor ? n : 0);
  Mat T = Mat::Zero(N, N);
  // h_k and u_k as rows over X.
  Mat H = Mat::Zero(n, N);
  if (d > 0)
    H.block(0, ie + n * (d - 1), n, n).setIdentity();
  else
    H.leftCols(nz) = -s * L.K_h;
  Mat U = lag ? Mat((1 - L.lag_pole) * H) : H;
  if (lag) U.block(0, iy, n, n) += L.lag_pole * Mat::Identity(n, n);
  Mat F = Mat::Zero(n, N);
  if (sensor)
    F.block(0, ip, n, n).setIdentity();
  else
    F = U;
  T.topLeftCorner(nz, nz) = Phi - Gam * L.K_r;
  T.topRows(nz) += Gam * F;
  if (d > 0) {
    T.block(ie, 0, n, nz) = -s * L.K_h;
    for (int i = 1; i < d; ++i) T.block(ie + n * i, ie + n * (i - 1), n, n).setIdentity();
  }
  if (lag) T.middleRows(iy, n) = U;
  if (sensor) {
    T.middleRows(ip, n) = L.sensor_gain * U;
    T.block(ip, ip, n, n) += (1 - L.sensor_gain) * Mat::Identity(n, n);
  }
  return T;
}

double radius(const Prepared& p, double s);

double radius(const std::vector<Prepared>& ps, double s) {
  double r = 0;
  for (const Prepared& p : ps) r = std::max(r, radius(p, s));
  return r;
}

double radius(const Prepared& p, double s) { return max_abs_eig(stacked(p.L, p.Phi, p.Gam, s)); }

// The loop function of a 1-DOF group on the unit circle: the stacked loop at scale s has the
// eigenvalue z (|z| = 1) iff 1 + s g(z) = 0, with g(z) = F(z) K_h (zI - Acl)^-1 Gam,
// Acl = Phi - Gam K_r and F(z) = z^-d [(1 - a) z / (z - a)] [g_s / (z - 1 + g_s)] the delay,
// lag and sensor filter (determinant lemma on the rank-1 human row of the stacked matrix).
struct SisoLoopFunction {
  double a11, a12, a21, a22, b1, b2, k1, k2, lag, gs;
  int d;
  bool sensor;
  // z = e^{j th}; exactly +-1 at th = 0, pi so that g is real there.
  std::complex<double> operator()(double th) const {
    using C = std::complex<double>;
    const bool end0 = th == 0.0, endpi = th == std::numbers::pi;
    const C z = end0 ? C(1, 0) : endpi ? C(-1, 0) : std::polar(1.0, th);
    const C zd = end0 ? C(1, 0) : endpi ? C(d % 2 ? -1.0 : 1.0, 0) : std::polar(1.0, -d * th);
    const C m11 = z - a11, m22 = z - a22, det = m11 * m22 - a12 * a21;
    C g = (k1 * (m22 * b1 + a12 * b2) + k2 * (a21 * b1 + m11 * b2)) / det * zd;
    if (lag > 0) g *= (1 - lag) * z / (z - lag);
    if (sensor) g *= gs / (z - (1 - gs));
    return g;
  }
};

// Sample points on [0, pi]: a uniform grid fine against the delay's phase (d turns) and, around
// each pole and zero q of g near the circle, points at |arg q| +- dist * 2^j (dist = ||q| - 1|),
// where the phase turns by up to pi over a few dist. Sorted, unique.
std::vector<double> crossing_grid(const SisoLoopFunction& f, const Eigen::Matrix2d& Acl) {
  const double pi = std::numbers::pi, h = pi / (8.0 * (f.d + 4));
  std::vector<double> th;
  for (int i = 0; i * h < pi; ++i) th.push_back(i * h);
  th.push_back(pi);
  std::vector<std::complex<double>> qs;
  const Eigen::EigenSolver<Eigen::Matrix2d> es(Acl, false);
  for (int i = 0; i < 2; ++i) qs.push_back(es.eigenvalues()(i));
  if (f.lag > 0) qs.emplace_back(f.lag, 0);
  if (f.sensor) qs.emplace_back(1 - f.gs, 0);
  const double c1 = f.k1 * f.b1 + f.k2 * f.b2;  // K_h adj(zI - Acl) Gam = c1 z - c0
  const double c0 = f.k1 * (f.a22 * f.b1 - f.a12 * f.b2) + f.k2 * (f.a11 * f.b2 - f.a21 * f.b1);
  if (c1 != 0) qs.emplace_back(c0 / c1, 0);
  for (const auto& q : qs) {
    const double dist = std::abs(std::abs(q) - 1.0), at = std::abs(std::arg(q));
    if (!(dist < 0.5)) continue;
    for (double step = std::max(dist, 1e-300) / 8; step < 2 * h; step *= 2)
      for (double t : {at - step, at + step})
        if (t > 0 && t < pi) th.push_back(t);
    th.push_back(at);
  }
  std::sort(th.begin(), th.end());
  th.erase(std::unique(th.begin(), th.end()), th.end());
  return th;
}

// The smallest s > 0 at which a 1-DOF group's sampled loop has an eigenvalue on the unit circle
// (the first crossing from s = 0): min of -1 / g(e^{j th}) over the th where g is real and
// negative. Between samples whose phase differs by more than 0.5 rad the interval is halved, so
// no sign change of Im g is skipped; each sign change is refined by bisection to the last bit.
// 0 when the loop without the human is unstable; nullopt when no crossing is below 1e6.
std::optional<double> siso_first_crossing(const Prepared& p) {
  const Eigen::Matrix2d Acl = p.Phi - p.Gam * p.L.K_r;
  if (max_abs_eig(Acl) >= 1.0) return 0.0;
  const SisoLoopFunction f{Acl(0, 0),
                           Acl(0, 1),
                           Acl(1, 0),
                           Acl(1, 1),
                           p.Gam(0, 0),
                           p.Gam(1, 0),
                           p.L.K_h(0, 0),
                           p.L.K_h(0, 1),
                           p.L.lag_pole,
                           p.L.sensor_lag ? p.L.sensor_gain : 1.0,
                           std::max(p.L.delay_steps, 0),
                           p.L.sensor_lag};
  double best = INFINITY;
  auto take = [&](const std::complex<double>& g) {
    if (g.real() < 0) best = std::min(best, -1.0 / g.real());
  };
  // Scans [t0, t1] (values g0, g1): halves while the phase turns by more than 0.5 rad.
  std::function<void(double, std::complex<double>, double, std::complex<double>, int)> scan =
      [&](double t0, std::complex<double> g0, double t1, std::complex<double> g1, int depth) {
        if (depth < 60 && std::abs(std::arg(g1 / g0)) > 0.5) {
          const double tm = 0.5 * (t0 + t1);
          if (tm > t0 && tm < t1) {
            const std::complex<double> gm = f(tm);
            scan(t0, g0, tm, gm, depth + 1);
            scan(tm, gm, t1, g1, depth + 1);
            return;
          }
        }
        if (!((g0.imag() < 0 && g1.imag() > 0) || (g0.imag() > 0 && g1.imag() < 0))) return;
        const bool neg0 = g0.imag() < 0;
        for (int it = 0; it < 200; ++it) {
          const double tm = 0.5 * (t0 + t1);
          if (!(tm > t0 && tm < t1)) break;
          ((f(tm).imag() < 0) == neg0 ? t0 : t1) = tm;
        }
        take(f(0.5 * (t0 + t1)));
      };
  const std::vector<double> th = crossing_grid(f, Acl);
  std::vector<std::complex<double>> g(th.size());
  for (size_t i = 0; i < th.size(); ++i) {
    g[i] = f(th[i]);
    if (g[i].imag() == 0) take(g[i]);
  }
  for (size_t i = 0; i + 1 < th.size(); ++i) scan(th[i], g[i], th[i + 1], g[i + 1], 0);
  if (!(best <= kScaleHi)) return std::nullopt;
  return best;
}

double continuous_abscissa(const SampledLoop& L, double s) {
  const Mat Acl = L.A - L.B * (s * L.K_h + L.K_r);
  Eigen::EigenSolver<Mat> es(Acl, false);
  if (es.info() != Eigen::Success) throw std::runtime_error("eigenvalues did not converge");
  return es.eigenvalues().real().maxCoeff();
}

// The smallest s >= 0 with unstable(s): a grid from kScaleLo by factors of 2, then bisection.
std::optional<double> first_unstable(const std::function<bool(double)>& unstable) {
  if (unstable(0.0)) return 0.0;
  double lo = 0.0;
  for (double s = kScaleLo; s <= kScaleHi * 1.0000001; s *= 2.0) {
    if (unstable(s)) {
      double hi = s;
      while (hi - lo > 1e-10 * hi) {
        const double mid = 0.5 * (lo + hi);
        (unstable(mid) ? hi : lo) = mid;
      }
      return 0.5 * (lo + hi);
    }
    lo = s;
  }
  return std::nullopt;
}

void check_loop(const SampledLoop& L) {
  const auto n = L.B.cols();
  if (L.A.rows() != 2 * n || L.A.cols() != 2 * n || L.B.rows() != 2 * n || L.K_h.rows() != n ||
      L.K_h.cols() != 2 * n || L.K_r.rows() != n || L.K_r.cols() != 2 * n)
    throw std::invalid_argument("stability: the plant and gain sizes do not fit");
  if (!(L.dt > 0)) throw std::invalid_argument("stability: dt must be > 0");
}

}  // namespace

Mat sampled_loop_matrix(const SampledLoop& L, double gain_scale) {
  check_loop(L);
  const ZohSystem d = zoh_discretise(L.A, L.B, L.dt);
  return stacked(L, d.Ad, d.Bd, gain_scale);
}

double sampled_spectral_radius(const SampledLoop& L, double gain_scale) {
  check_loop(L);
  return radius(prepare(L), gain_scale);
}

std::optional<double> max_gain_scale_sampled(const SampledLoop& L) {
  check_loop(L);
  std::optional<double> best;
  for (const Prepared& p : prepare(L)) {
    const std::optional<double> s =
        p.L.B.cols() == 1 ? siso_first_crossing(p)
                          : first_unstable([&](double x) { return radius(p, x) >= 1.0; });
    if (s && (!best || *s < *best)) best = s;
  }
  return best;
}

std::optional<double> max_gain_scale_sampled_dense(const SampledLoop& L) {
  check_loop(L);
  const auto ps = prepare(L);
  return first_unstable([&](double s) { return radius(ps, s) >= 1.0; });
}

Eigen::VectorXcd continuous_eigenvalues(const SampledLoop& L, double gain_scale) {
  check_loop(L);
  Eigen::EigenSolver<Mat> es(L.A - L.B * (gain_scale * L.K_h + L.K_r), false);
  return es.eigenvalues();
}

std::optional<double> max_gain_scale_continuous(const SampledLoop& L) {
  check_loop(L);
  return first_unstable([&](double s) { return continuous_abscissa(L, s) >= 0.0; });
}

double hermitian_part_min(const Mat& A, const Mat& B, const Mat& K_r, double omega) {
  using CMat = Eigen::MatrixXcd;
  const auto nz = A.rows(), n = B.cols();
  CMat Mw = -(A - B * K_r).cast<std::complex<double>>();
  Mw.diagonal().array() += std::complex<double>(0, omega);
  const CMat X = Mw.partialPivLu().solve(B.cast<std::complex<double>>());
  const CMat G = X.bottomRows(n);  // C = [0 I]
  (void)nz;
  const CMat He = 0.5 * (G + G.adjoint());
  Eigen::SelfAdjointEigenSolver<CMat> es(He, Eigen::EigenvaluesOnly);
  return es.eigenvalues().minCoeff();
}

namespace {

// The minimum of he(w) over [w_lo, w_hi]: a log grid of 400 points, then golden section.
PositiveRealResult positive_real_search(const std::function<double(double)>& he, double w_lo,
                                        double w_hi) {
  PositiveRealResult r;
  constexpr int kGrid = 400;
  const double l0 = std::log(w_lo), l1 = std::log(w_hi);
  auto f = [&](double lw) { return he(std::exp(lw)); };
  int best = 0;
  r.min_re = f(l0);
  for (int i = 1; i < kGrid; ++i) {
    const double v = f(l0 + (l1 - l0) * i / (kGrid - 1));
    if (v < r.min_re) {
      r.min_re = v;
      best = i;
    }
  }
  // Golden-section search on the bracket around the best grid point.
  const double h = (l1 - l0) / (kGrid - 1);
  double a = l0 + h * std::max(best - 1, 0), b = l0 + h * std::min(best + 1, kGrid - 1);
  const double g = (std::sqrt(5.0) - 1) / 2;
  double c = b - g * (b - a), d = a + g * (b - a), fc = f(c), fd = f(d);
  for (int it = 0; it < 60; ++it) {
    if (fc < fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - g * (b - a);
      fc = f(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + g * (b - a);
      fd = f(d);
    }
  }
  const double lw = fc < fd ? c : d, v = std::min(fc, fd);
  if (v < r.min_re) {
    r.min_re = v;
    r.omega = std::exp(lw);
  } else {
    r.omega = std::exp(l0 + h * best);
  }
  return r;
}

}  // namespace

PositiveRealResult positive_real_check_dense(const Mat& A, const Mat& B, const Mat& K_r,
                                             double w_lo, double w_hi) {
  PositiveRealResult r =
      positive_real_search([&](double w) { return hermitian_part_min(A, B, K_r, w); }, w_lo, w_hi);
  Eigen::EigenSolver<Mat> es(A - B * K_r, false);
  r.stable = es.eigenvalues().real().maxCoeff() < 0;
  return r;
}

// G is block diagonal over the DOF groups that do not couple, so the smallest eigenvalue of its
// Hermitian part is the smallest over the distinct groups; a 1-DOF group's is Re G in closed
// form, G = [0 1] (jw I - Acl)^-1 b.
PositiveRealResult positive_real_check(const Mat& A, const Mat& B, const Mat& K_r, double w_lo,
                                       double w_hi) {
  SampledLoop L;
  L.A = A;
  L.B = B;
  L.K_h = Mat::Zero(K_r.rows(), K_r.cols());
  L.K_r = K_r;
  check_loop(L);
  std::vector<SampledLoop> groups;
  for (const auto& g : coupled_groups(L)) {
    SampledLoop q = g.size() == static_cast<size_t>(B.cols()) ? L : restrict_to(L, g);
    const bool seen = std::any_of(groups.begin(), groups.end(), [&](const SampledLoop& o) {
      return equal(o.A, q.A) && equal(o.B, q.B) && equal(o.K_r, q.K_r);
    });
    if (!seen) groups.push_back(std::move(q));
  }
  std::vector<Mat> acl;
  for (const SampledLoop& q : groups) acl.push_back(q.A - q.B * q.K_r);
  auto he = [&](double w) {
    double m = INFINITY;
    for (size_t i = 0; i < groups.size(); ++i) {
      const Mat& Ac = acl[i];
      const Mat& b = groups[i].B;
      if (b.cols() != 1) {
        m = std::min(m, hermitian_part_min(groups[i].A, b, groups[i].K_r, w));
        continue;
      }
      using C = std::complex<double>;
      const C m11(-Ac(0, 0), w), m22(-Ac(1, 1), w);  // jw I - Acl
      const C det = m11 * m22 - Ac(0, 1) * Ac(1, 0);
      m = std::min(m, ((Ac(1, 0) * b(0, 0) + m11 * b(1, 0)) / det).real());
    }
    return m;
  };
  PositiveRealResult r = positive_real_search(he, w_lo, w_hi);
  Eigen::EigenSolver<Mat> es(A - B * K_r, false);
  r.stable = es.eigenvalues().real().maxCoeff() < 0;
  return r;
}

}  // namespace phrisim
