#include "controllers/gain_table.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "common/error.h"
#include "common/numfmt.h"

namespace phrisim {
namespace {

std::vector<double> make_nodes(double lo, double hi, const GainTableOptions& opt) {
  if (lo == hi) return {lo};
  std::vector<double> x;
  if (opt.grid == GainGrid::uniform) {
    const long steps = std::max(1L, static_cast<long>(std::ceil((hi - lo) / opt.step - 1e-9)));
    for (long i = 0; i <= steps; ++i)
      x.push_back(lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(steps));
  } else if (opt.grid == GainGrid::logit) {
    const double a = std::log(lo / (1 - lo)), b = std::log(hi / (1 - hi));
    const long steps = std::max(1L, static_cast<long>(std::ceil((b - a) / opt.logit_step - 1e-9)));
    for (long i = 0; i <= steps; ++i) {
      const double s = a + (b - a) * static_cast<double>(i) / static_cast<double>(steps);
      x.push_back(1 / (1 + std::exp(-s)));
    }
  } else {
    const int m = opt.chebyshev_nodes;
    for (int i = 0; i < m; ++i)
      x.push_back(0.5 * (lo + hi) - 0.5 * (hi - lo) * std::cos(std::numbers::pi * i / (m - 1)));
  }
  x.front() = lo;
  x.back() = hi;
  return x;
}

// Packs [K_r(:); s_r; K_h(:); s_h] (column-major K) into `col`, then for CGT [G_h(:); G_r(:)].
void pack(const ControllerGains& g, double* col) {
  long i = 0;
  for (const double v : g.K_r.reshaped()) col[i++] = v;
  for (const double v : g.s_r) col[i++] = v;
  for (const double v : g.K_h.reshaped()) col[i++] = v;
  for (const double v : g.s_h) col[i++] = v;
  if (g.type != ControllerType::cgt) return;
  for (const double v : g.G_h.reshaped()) col[i++] = v;
  for (const double v : g.G_r.reshaped()) col[i++] = v;
}

double rel_diff(const Mat& a, const Mat& b) {
  const double nb = b.norm();
  return (a - b).norm() / std::max(nb, std::numeric_limits<double>::min());
}

}  // namespace

GainTable::GainTable(const Game& g, ControllerType type, double lo, double hi,
                     const std::vector<double>& exact, const GainTableOptions& opt)
    : type_(type), opt_(opt), lo_(lo), hi_(hi), n_(g.dof()) {
  if (!(lo > 0 && hi < 1 && lo <= hi))
    throw InputError("gain table: alpha range must satisfy 0 < lo <= hi < 1 (got [" +
                     fmt_double(lo) + ", " + fmt_double(hi) + "])");
  if (opt.grid == GainGrid::uniform && !(opt.step > 0 && std::isfinite(opt.step)))
    throw InputError("gain table: step must be positive (got " + fmt_double(opt.step) + ")");
  if (!(opt.resample_logit_step >= 0 && std::isfinite(opt.resample_logit_step)))
    throw InputError("gain table: resample_logit_step must be >= 0");
  if (opt.grid == GainGrid::logit && !(opt.logit_step > 0 && std::isfinite(opt.logit_step)))
    throw InputError("gain table: logit_step must be positive (got " + fmt_double(opt.logit_step) +
                     ")");
  if (opt.grid == GainGrid::chebyshev && opt.chebyshev_nodes < 2)
    throw InputError("gain table: at least 2 Chebyshev nodes are needed");
  if (opt.interp == GainInterp::barycentric && opt.grid != GainGrid::chebyshev)
    throw InputError("gain table: barycentric interpolation needs the Chebyshev grid");
  for (const double a : exact)
    if (!(a >= lo && a <= hi))
      throw InputError("gain table: exact alpha " + fmt_double(a) + " is outside [" +
                       fmt_double(lo) + ", " + fmt_double(hi) + "]");

  nodes_ = make_nodes(lo, hi, opt);
  logit_lo_ = std::log(lo / (1 - lo));
  logit_hi_ = std::log(hi / (1 - hi));
  if (nodes_.size() > 100000) throw InputError("gain table: more than 1e5 nodes");
  const long ns = 2L * n_;
  step_rows_ = 2 * (n_ * ns + ns);
  const long rows = step_rows_ + (type == ControllerType::cgt ? 2 * ns * ns : 0);
  data_.resize(rows, static_cast<long>(nodes_.size()));

  std::vector<double> all = nodes_;
  all.insert(all.end(), exact.begin(), exact.end());
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  for (const double a : all) {
    ControllerGains c = solve_controller(g, type, a);
    if (!c.ok())
      throw RunError(std::string(to_string(type)) + " controller (alpha " + fmt_double(a) +
                     ", a node of the gain table): " + to_string(c.status) + ": " + c.message);
    exact_alpha_.push_back(a);
    exact_.push_back(std::move(c));
  }
  for (size_t j = 0; j < nodes_.size(); ++j) pack(*exact_gains(nodes_[j]), data_.col(j).data());

  if (opt.interp == GainInterp::barycentric) {
    const size_t m = nodes_.size();
    bary_.resize(m);
    for (size_t j = 0; j < m; ++j)
      bary_[j] = (j % 2 ? -1.0 : 1.0) * (j == 0 || j + 1 == m ? 0.5 : 1);
    if (opt.resample_logit_step > 0 && nodes_.size() > 1) resample(opt.resample_logit_step);
  }
}

GainTableOptions default_gain_table_options() { return GainTableOptions{}; }

void GainTable::resample(double logit_step) {
  GainTableOptions fine = opt_;
  fine.grid = GainGrid::logit;
  fine.logit_step = logit_step;
  const std::vector<double> x = make_nodes(lo_, hi_, fine);
  Mat data(data_.rows(), static_cast<long>(x.size()));
  for (size_t j = 0; j < x.size(); ++j) {
    const auto hit = std::find(nodes_.begin(), nodes_.end(), x[j]);
    if (hit != nodes_.end())
      data.col(static_cast<long>(j)) = data_.col(hit - nodes_.begin());
    else
      combine(x[j], data.col(static_cast<long>(j)).data(), data_.rows());
  }
  nodes_ = x;
  data_ = std::move(data);
  bary_.clear();
  opt_ = fine;
  opt_.interp = GainInterp::cubic;
}

const ControllerGains* GainTable::exact_gains(double alpha) const {
  const auto it = std::lower_bound(exact_alpha_.begin(), exact_alpha_.end(), alpha);
  if (it == exact_alpha_.end() || *it != alpha) return nullptr;
  return &exact_[static_cast<size_t>(it - exact_alpha_.begin())];
}

void GainTable::set_references(const Vec& ref_h, const Vec& ref_r) {
  const long ns = 2L * n_, k = n_ * ns;
  if (ref_h.size() != ns || ref_r.size() != ns)
    throw InputError("gain table: references of " + std::to_string(ns) + " entries expected");
  for (ControllerGains& e : exact_) e.set_references(ref_h, ref_r);
  for (long j = 0; j < data_.cols(); ++j) {
    auto col = data_.col(j);
    Vec s_h = ref_h, s_r = ref_r;
    if (type_ == ControllerType::cgt) {
      const Eigen::Map<const Mat> G_h(col.data() + step_rows_, ns, ns);
      const Eigen::Map<const Mat> G_r(col.data() + step_rows_ + ns * ns, ns, ns);
      s_h = G_h * ref_h + G_r * ref_r;
      s_r = s_h;
    }
    col.segment(k, ns) = s_r;
    col.segment(2 * k + ns, ns) = s_h;
  }
}

int GainTable::weights(double x, double* w) const {
  const int m = static_cast<int>(nodes_.size());
  if (m == 1) {
    w[0] = 1;
    return 0;
  }
  if (opt_.interp == GainInterp::barycentric) {
    double sum = 0;
    for (int j = 0; j < m; ++j) {
      w[j] = bary_[j] / (x - nodes_[j]);  // x is not a node here (exact nodes return early)
      sum += w[j];
    }
    for (int j = 0; j < m; ++j) w[j] /= sum;
    return 0;
  }
  // The interval [x_i, x_i+1] holding x.
  int i;
  if (opt_.grid == GainGrid::uniform) {
    i = static_cast<int>((x - lo_) / (hi_ - lo_) * (m - 1));
  } else if (opt_.grid == GainGrid::logit) {
    i = static_cast<int>((std::log(x / (1 - x)) - logit_lo_) / (logit_hi_ - logit_lo_) * (m - 1));
    // Rounding of the node positions: step to the interval that really holds x.
    i = std::clamp(i, 0, m - 2);
    if (x < nodes_[i] && i > 0) --i;
    if (x > nodes_[i + 1] && i < m - 2) ++i;
  } else {
    i = static_cast<int>(std::upper_bound(nodes_.begin(), nodes_.end(), x) - nodes_.begin()) - 1;
  }
  i = std::clamp(i, 0, m - 2);
  const int p = opt_.interp == GainInterp::linear ? 2 : std::min(4, m);
  const int first = std::clamp(i - (p - 2) / 2, 0, m - p);
  for (int a = 0; a < p; ++a) {
    double l = 1;
    const double xa = nodes_[first + a];
    for (int b = 0; b < p; ++b)
      if (b != a) l *= (x - nodes_[first + b]) / (xa - nodes_[first + b]);
    w[a] = l;
  }
  return first;
}

void GainTable::combine(double alpha, double* packed, long rows) const {
  double w[64];
  const bool global = opt_.interp == GainInterp::barycentric;
  std::vector<double> wide;
  double* wp = w;
  if (global && nodes_.size() > 64) {
    wide.resize(nodes_.size());
    wp = wide.data();
  }
  const int first = weights(alpha, wp);
  const int p = nodes_.size() == 1                  ? 1
                : global                            ? static_cast<int>(nodes_.size())
                : opt_.interp == GainInterp::linear ? 2
                                                    : std::min<int>(4, nodes_.size());
  Eigen::Map<Vec> out(packed, rows);
  out = data_.col(first).head(rows) * wp[0];
  for (int a = 1; a < p; ++a) out += data_.col(first + a).head(rows) * wp[a];
}

bool GainTable::eval(double alpha, InterpolatedGains& out) const {
  alpha = std::clamp(alpha, lo_, hi_);
  const long ns = 2L * n_;
  out.K_h.resize(n_, ns);
  out.K_r.resize(n_, ns);
  out.s_h.resize(ns);
  out.s_r.resize(ns);
  if (const ControllerGains* e = exact_gains(alpha)) {
    out.K_h = e->K_h;
    out.K_r = e->K_r;
    out.s_h = e->s_h;
    out.s_r = e->s_r;
    return true;
  }
  // Packed layout matches pack(): K_r, s_r, K_h, s_h; the four are separate arrays in `out`,
  // so combine into a small stack buffer and copy out.
  const long rows = step_rows_;
  double buf[2 * (6 * 12 + 12)];
  std::vector<double> heap;
  double* p = buf;
  if (rows > static_cast<long>(sizeof buf / sizeof buf[0])) {
    heap.resize(static_cast<size_t>(rows));
    p = heap.data();
  }
  combine(alpha, p, rows);
  const long k = n_ * ns;
  std::copy(p, p + k, out.K_r.data());
  std::copy(p + k, p + k + ns, out.s_r.data());
  std::copy(p + k + ns, p + 2 * k + ns, out.K_h.data());
  std::copy(p + 2 * k + ns, p + 2 * k + 2 * ns, out.s_h.data());
  if (type_ != ControllerType::cgt) {  // the players' own references: constant in alpha
    out.s_r = exact_.front().s_r;
    out.s_h = exact_.front().s_h;
  }
  return false;
}

void GainTable::eval_robot(double alpha, Mat& K_r, Vec& s_r) const {
  alpha = std::clamp(alpha, lo_, hi_);
  const long ns = 2L * n_;
  K_r.resize(n_, ns);
  s_r.resize(ns);
  if (const ControllerGains* e = exact_gains(alpha)) {
    K_r = e->K_r;
    s_r = e->s_r;
    return;
  }
  const long rows = n_ * ns + ns;
  double buf[6 * 12 + 12];
  std::vector<double> heap;
  double* p = buf;
  if (rows > static_cast<long>(sizeof buf / sizeof buf[0])) {
    heap.resize(static_cast<size_t>(rows));
    p = heap.data();
  }
  combine(alpha, p, rows);
  std::copy(p, p + n_ * ns, K_r.data());
  if (type_ != ControllerType::cgt)
    s_r = exact_.front().s_r;
  else
    std::copy(p + n_ * ns, p + rows, s_r.data());
}

TableError table_error(const GainTable& t, const Game& g, const std::vector<double>& alphas) {
  TableError worst;
  InterpolatedGains ig;
  for (const double a : alphas) {
    const ControllerGains d = solve_controller(g, t.type(), a);
    if (!d.ok())
      throw RunError("table_error: direct solve failed at alpha " + fmt_double(a) + ": " +
                     d.message);
    t.eval(a, ig);
    const std::pair<double, const char*> e[] = {{rel_diff(ig.K_h, d.K_h), "K_h"},
                                                {rel_diff(ig.K_r, d.K_r), "K_r"},
                                                {rel_diff(ig.s_h, d.s_h), "s_h"},
                                                {rel_diff(ig.s_r, d.s_r), "s_r"}};
    for (const auto& [v, what] : e)
      if (v > worst.max_rel) worst = {v, a, what};
  }
  return worst;
}

}  // namespace phrisim
