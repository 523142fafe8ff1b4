#include "human_models/ioc.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/bounded_read.h"
#include "common/error.h"
#include "common/numfmt.h"
#include "controllers/controllers.h"

namespace phrisim {

// ---------------------------------------------------------------------------------------------
// CSV reader
namespace {

constexpr size_t kMaxLineBytes = 1 << 20;
constexpr size_t kMaxCsvBytes = size_t{1} << 30;  // 1 GiB: hours of 1 kHz data

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

struct Field {
  std::string_view text;  // trimmed
  int col = 1;            // 1-based column of the field's first character
};

std::vector<Field> split_fields(std::string_view line) {
  std::vector<Field> out;
  size_t start = 0;
  while (true) {
    size_t comma = line.find(',', start);
    std::string_view raw =
        line.substr(start, comma == std::string_view::npos ? line.npos : comma - start);
    std::string_view t = trim(raw);
    int col = static_cast<int>(start + (t.empty() ? 0 : t.data() - raw.data())) + 1;
    out.push_back({t, col});
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

// A finite double taking the whole field; nullopt otherwise.
std::optional<double> parse_number(std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return std::nullopt;
  double v = 0;
  auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (res.ec == std::errc::result_out_of_range) return std::nullopt;
  if (res.ec != std::errc() || res.ptr != s.data() + s.size()) return std::nullopt;
  if (!std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace

IocData read_ioc_csv(const std::filesystem::path& csv) {
  const std::string file = csv.string();
  std::error_code ec;
  if (std::filesystem::is_directory(csv, ec))
    throw InputError(SourceLoc{file, 0, 0}, "is a directory, not a CSV file");
  // Limits enforced while reading: /dev/zero or a sparse file stops at the first limit.
  BoundedLineReader in(csv, kMaxLineBytes, kMaxCsvBytes);
  if (!in.is_open()) throw InputError(SourceLoc{file, 0, 0}, "cannot open the data file");

  std::string line;
  int line_no = 0;
  auto next_line = [&]() -> bool {
    if (!in.next(line)) {
      if (!in.error().empty())
        throw InputError(SourceLoc{file, static_cast<int>(in.line_number()), 1},
                         in.error() + " (expected a CSV of at most " +
                             byte_size_text(kMaxCsvBytes) + ", lines of at most " +
                             byte_size_text(kMaxLineBytes) + ")");
      return false;
    }
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_no == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    return true;
  };
  if (!next_line())
    throw InputError(SourceLoc{file, 1, 1},
                     "empty file (expected a header t,x_1..x_n,v_1..v_n,uh_1..uh_n)");
  if (line.find('\0') != std::string::npos)
    throw InputError(SourceLoc{file, 1, 1}, "binary data, not a CSV header");

  const std::vector<Field> header_fields = split_fields(line);
  struct Column {
    std::string name;
    int col;
  };
  std::vector<Column> header;  // owns the names: `line` is reused for the rows
  for (const Field& f : header_fields) header.push_back({std::string(f.text), f.col});
  std::map<std::string, int, std::less<>> index;
  for (size_t i = 0; i < header.size(); ++i) {
    const std::string& name = header[i].name;
    if (name.empty())
      throw InputError(SourceLoc{file, 1, header[i].col}, "empty column name in the header");
    if (!index.emplace(name, static_cast<int>(i)).second)
      throw InputError(SourceLoc{file, 1, header[i].col}, "duplicate column '" + name + "'");
  }
  auto has = [&](const std::string& n) { return index.count(n) > 0; };
  const std::string expected = " (expected columns t,x_1..x_n,v_1..v_n,uh_1..uh_n[,ur_1..ur_n])";
  if (!has("t")) throw InputError(SourceLoc{file, 1, 1}, "missing column 't'" + expected);
  int n = 0;
  while (has("x_" + std::to_string(n + 1))) ++n;
  if (n == 0) throw InputError(SourceLoc{file, 1, 1}, "missing column 'x_1'" + expected);
  if (n > 6) throw InputError(SourceLoc{file, 1, 1}, "more than 6 DOF (x_7 present)");
  for (const char* p : {"v_", "uh_", "ur_", "x_"}) {
    std::string extra = p + std::to_string(n + 1);
    if (has(extra))
      throw InputError(SourceLoc{file, 1, header[index.find(extra)->second].col},
                       "column '" + extra + "' but only " + std::to_string(n) +
                           " position column(s) x_1..x_" + std::to_string(n));
  }
  std::vector<int> cols;  // t, x, v, uh, [ur]
  cols.push_back(index.find("t")->second);
  for (const char* p : {"x_", "v_", "uh_"})
    for (int k = 1; k <= n; ++k) {
      std::string name = p + std::to_string(k);
      if (!has(name))
        throw InputError(SourceLoc{file, 1, 1}, "missing column '" + name + "'" + expected);
      cols.push_back(index.find(name)->second);
    }
  int n_ur = 0;
  for (int k = 1; k <= n; ++k) n_ur += has("ur_" + std::to_string(k)) ? 1 : 0;
  if (n_ur != 0 && n_ur != n)
    throw InputError(SourceLoc{file, 1, 1}, "ur_* columns must be all present (ur_1..ur_" +
                                                std::to_string(n) + ") or none");
  for (int k = 1; k <= n_ur; ++k) cols.push_back(index.find("ur_" + std::to_string(k))->second);

  const size_t n_fields = header.size();
  std::vector<std::vector<double>> values(cols.size());
  int blank_line = 0;
  double t_prev = -kInf;
  while (next_line()) {
    if (trim(line).empty()) {
      if (blank_line == 0) blank_line = line_no;
      continue;
    }
    if (blank_line != 0)
      throw InputError(SourceLoc{file, blank_line, 1}, "empty line inside the data");
    const std::vector<Field> f = split_fields(line);
    if (f.size() != n_fields)
      throw InputError(SourceLoc{file, line_no, f.size() > n_fields ? f[n_fields].col : 1},
                       "row has " + std::to_string(f.size()) + " fields, the header has " +
                           std::to_string(n_fields));
    for (size_t c = 0; c < cols.size(); ++c) {
      const Field& fld = f[cols[c]];
      std::optional<double> v = parse_number(fld.text);
      if (!v)
        throw InputError(SourceLoc{file, line_no, fld.col},
                         "'" + std::string(fld.text.substr(0, 40)) + "' in column '" +
                             header[cols[c]].name + "' is not a finite number");
      values[c].push_back(*v);
    }
    const double t = values[0].back();
    if (!(t > t_prev))
      throw InputError(
          SourceLoc{file, line_no, f[cols[0]].col},
          "t = " + fmt_double(t) + " does not increase (previous " + fmt_double(t_prev) + ")");
    t_prev = t;
  }

  const long N = static_cast<long>(values[0].size());
  IocData d;
  d.source = file;
  d.dof = n;
  d.t = Eigen::Map<const Vec>(values[0].data(), N);
  d.z.resize(N, 2 * n);
  d.u_h.resize(N, n);
  d.u_r.resize(N, n_ur);
  for (int k = 0; k < 2 * n; ++k) d.z.col(k) = Eigen::Map<const Vec>(values[1 + k].data(), N);
  for (int k = 0; k < n; ++k) d.u_h.col(k) = Eigen::Map<const Vec>(values[1 + 2 * n + k].data(), N);
  for (int k = 0; k < n_ur; ++k)
    d.u_r.col(k) = Eigen::Map<const Vec>(values[1 + 3 * n + k].data(), N);
  return d;
}

// ---------------------------------------------------------------------------------------------
// (a) gain and set-point
GainFit fit_gain(const Mat& z, const Mat& u, const IocOptions& opt, const std::string& what,
                 const std::vector<long>& segment_starts) {
  const long N = z.rows();
  const int nz = static_cast<int>(z.cols());
  const int nu = static_cast<int>(u.cols());
  if (N < opt.min_rows)
    throw InputError(what + ": error: " + std::to_string(N) + " rows, fewer than " +
                     std::to_string(opt.min_rows) + ": the data do not determine the gain");
  // Segment j = rows [starts[j], starts[j+1]): one intercept each (u = -K z + c_j), i.e. the
  // regression on data centred within each segment. One segment is the plain regression.
  std::vector<long> starts = {0};
  for (long r : segment_starts) {
    if (!(r > starts.back() && r < N))
      throw std::invalid_argument("fit_gain: segment starts must increase within (0, rows)");
    starts.push_back(r);
  }
  starts.push_back(N);
  const int m = static_cast<int>(starts.size()) - 1;
  Mat z_means(m, nz), u_means(m, nu);
  Mat Zs(N, nz), Uc(N, nu);
  for (int j = 0; j < m; ++j) {
    const long r0 = starts[static_cast<size_t>(j)], len = starts[static_cast<size_t>(j) + 1] - r0;
    z_means.row(j) = z.middleRows(r0, len).colwise().mean();
    u_means.row(j) = u.middleRows(r0, len).colwise().mean();
    Zs.middleRows(r0, len) = z.middleRows(r0, len).rowwise() - z_means.row(j);
    Uc.middleRows(r0, len) = u.middleRows(r0, len).rowwise() - u_means.row(j);
  }
  const Eigen::RowVectorXd z_mean = z.colwise().mean();  // the level, for the variation check
  Vec scale(nz);
  for (int j = 0; j < nz; ++j) {
    scale(j) = Zs.col(j).norm() / std::sqrt(static_cast<double>(N));
    const double level = std::abs(z_mean(j)) + scale(j);
    if (!(scale(j) > 1e-12 * level) || !(scale(j) > 0))
      throw InputError(what + ": error: state component " + std::to_string(j + 1) +
                       " does not vary: the regression is ill-conditioned and does not "
                       "determine the gain (excite the system)");
    Zs.col(j) /= scale(j);
  }
  const Mat G = Zs.transpose() * Zs;
  Eigen::SelfAdjointEigenSolver<Mat> eig(G);
  const double lmin = eig.eigenvalues().minCoeff(), lmax = eig.eigenvalues().maxCoeff();
  const double cond = lmin > 0 ? std::sqrt(lmax / lmin) : kInf;
  if (!(cond <= opt.max_condition))
    throw InputError(what + ": error: ill-conditioned regression (condition number " +
                     fmt_double(cond) + " > " + fmt_double(opt.max_condition) +
                     "): the state components are nearly collinear, the data do not "
                     "determine the gain");
  Eigen::ColPivHouseholderQR<Mat> qr(Zs);
  const Mat B = qr.solve(Uc);  // nz x nu, Uc ~ Zs B
  GainFit g;
  g.K = -(scale.cwiseInverse().asDiagonal() * B).transpose();
  for (int j = 0; j < m; ++j)
    g.c_segments.push_back(u_means.row(j).transpose() + g.K * z_means.row(j).transpose());
  g.c = g.c_segments.front();
  const Mat E = Uc - Zs * B;
  const double un = u.norm();
  g.residual = un > 0 ? E.norm() / un : 0.0;
  g.condition = cond;
  const double dof_left = std::max<double>(1.0, static_cast<double>(N - nz - m));
  const Mat Su = E.transpose() * E / dof_left;  // nu x nu
  const Mat Ginv = eig.eigenvectors() * eig.eigenvalues().cwiseInverse().asDiagonal() *
                   eig.eigenvectors().transpose();
  // vec(K) column-major: K(i, j) at i + nu * j; K(i, j) = -B(j, i) / scale(j).
  g.cov_vecK.resize(nu * nz, nu * nz);
  for (int j = 0; j < nz; ++j)
    for (int i = 0; i < nu; ++i)
      for (int l = 0; l < nz; ++l)
        for (int k = 0; k < nu; ++k)
          g.cov_vecK(i + nu * j, k + nu * l) = Su(i, k) * Ginv(j, l) / (scale(j) * scale(l));
  return g;
}

// ---------------------------------------------------------------------------------------------
// (b) the inverse problem
namespace {

// Unknowns x = [diag Q (ns), upper(R) (n(n+1)/2), upper(P) (ns(ns+1)/2)].
struct Layout {
  int n = 0, ns = 0;
  int nq() const { return ns; }
  int nr() const { return n * (n + 1) / 2; }
  int np() const { return ns * (ns + 1) / 2; }
  int size() const { return nq() + nr() + np(); }
};

Mat sym_from(const Vec& x, int off, int dim) {
  Mat S(dim, dim);
  int k = off;
  for (int i = 0; i < dim; ++i)
    for (int j = i; j < dim; ++j) S(i, j) = S(j, i) = x(k++);
  return S;
}

void append_upper(std::vector<double>& out, const Mat& S) {
  for (int i = 0; i < S.rows(); ++i)
    for (int j = i; j < S.cols(); ++j) out.push_back(S(i, j));
}
void append_all(std::vector<double>& out, const Mat& S) {
  for (int j = 0; j < S.cols(); ++j)
    for (int i = 0; i < S.rows(); ++i) out.push_back(S(i, j));
}

Mat or_zero(const Mat& m, int r, int c) { return m.size() == 0 ? Mat::Zero(r, c) : m; }

// The affine optimality conditions of the assumed game, evaluated at x.
struct Conditions {
  const Game& g;
  ControllerType type;
  double alpha;
  Mat K, K_r;
  Layout L;
  Mat F;      // the matrix of the Lyapunov part
  Mat known;  // the state-weight terms that do not depend on the unknowns

  Conditions(const Game& game, ControllerType t, double a, const Mat& Kh, const Mat& Kr)
      : g(game), type(t), alpha(a), K(Kh), K_r(Kr) {
    L.n = game.dof();
    L.ns = game.n_state();
    const int n = L.n, ns = L.ns;
    const Mat Qrh = or_zero(g.w.Qrh, ns, ns);
    F = g.A;
    known = (1 - alpha) * Qrh;
    if (type == ControllerType::ncgt) {
      F = g.A - g.Bh * K - g.Br * K_r;
      known += K_r.transpose() * or_zero(g.w.Rhr, n, n) * K_r;
    } else if (type == ControllerType::cgt) {
      known += alpha * or_zero(g.w.Qhr, ns, ns) + (1 - alpha) * or_zero(g.w.Qrr, ns, ns) -
               (1 - alpha) * K_r.transpose() * g.w.Rr * K_r;
    }
  }

  // Residual blocks and the sum of the Frobenius norms of their terms.
  std::vector<double> eval(const Vec& x, double* term_norms = nullptr) const {
    const Mat Q = x.head(L.nq()).asDiagonal();
    const Mat R = sym_from(x, L.nq(), L.n);
    const Mat P = sym_from(x, L.nq() + L.nr(), L.ns);
    const double cR = type == ControllerType::lqr    ? -1.0
                      : type == ControllerType::ncgt ? 1.0
                                                     : -alpha;
    const double cB = type == ControllerType::cgt ? alpha : 1.0;
    const Mat FP = F.transpose() * P, KRK = K.transpose() * R * K, BP = g.Bh.transpose() * P;
    const Mat E1 = FP + FP.transpose() + cR * KRK + alpha * Q + known;
    const Mat E2 = BP - cB * R * K;
    std::vector<double> out;
    append_upper(out, E1);
    append_all(out, E2);
    double norms = 2 * FP.norm() + std::abs(cR) * KRK.norm() + alpha * Q.norm() + known.norm() +
                   BP.norm() + cB * (R * K).norm();
    if (type == ControllerType::cgt) {
      const Mat BrP = g.Br.transpose() * P, RrKr = (1 - alpha) * g.w.Rr * K_r;
      append_all(out, BrP - RrKr);
      norms += BrP.norm() + RrKr.norm();
    }
    if (term_norms) *term_norms = norms;
    return out;
  }
};

struct LinearSystem {
  Mat G;  // rows: equations, cols: unknowns
  Vec g0;
};

LinearSystem build(const Conditions& c) {
  const int m = c.L.size();
  const Vec zero = Vec::Zero(m);
  std::vector<double> base = c.eval(zero);
  LinearSystem s;
  s.g0 = Eigen::Map<const Vec>(base.data(), static_cast<long>(base.size()));
  s.G.resize(static_cast<long>(base.size()), m);
  for (int j = 0; j < m; ++j) {
    Vec e = zero;
    e(j) = 1;
    std::vector<double> r = c.eval(e);
    s.G.col(j) = Eigen::Map<const Vec>(r.data(), static_cast<long>(r.size())) - s.g0;
  }
  return s;
}

struct Solution {
  Vec x;
  bool normalised = false;
  std::vector<int> zero_q;  // q components held at 0 by the active set
};

// Least squares of G x + g0 = 0 with x_q[0] = 1 (when normalised) and the q components of
// `zero_q` held at 0; rows and columns equilibrated.
Vec solve_with(const LinearSystem& s, const Layout& L, bool normalised,
               const std::vector<int>& zero_q, int* rank, int* n_free) {
  std::vector<int> free;
  for (int j = 0; j < L.size(); ++j) {
    if (normalised && j == 0) continue;
    if (j < L.nq() && std::find(zero_q.begin(), zero_q.end(), j) != zero_q.end()) continue;
    free.push_back(j);
  }
  Vec rhs = -s.g0;
  if (normalised) rhs -= s.G.col(0);
  Mat A(s.G.rows(), static_cast<long>(free.size()));
  for (size_t k = 0; k < free.size(); ++k) A.col(static_cast<long>(k)) = s.G.col(free[k]);
  // Row equilibration: each condition counts in relative terms.
  for (long i = 0; i < A.rows(); ++i) {
    const double rn = A.row(i).norm();
    if (rn > 0) {
      A.row(i) /= rn;
      rhs(i) /= rn;
    }
  }
  Vec cs(A.cols());
  for (long j = 0; j < A.cols(); ++j) {
    cs(j) = A.col(j).norm();
    if (cs(j) > 0) A.col(j) /= cs(j);
  }
  Eigen::ColPivHouseholderQR<Mat> qr(A);
  qr.setThreshold(1e-11);
  *rank = static_cast<int>(qr.rank());
  *n_free = static_cast<int>(A.cols());
  const Vec y = qr.solve(rhs);
  Vec x = Vec::Zero(L.size());
  if (normalised) x(0) = 1;
  for (size_t k = 0; k < free.size(); ++k)
    x(free[k]) =
        cs(static_cast<long>(k)) > 0 ? y(static_cast<long>(k)) / cs(static_cast<long>(k)) : 0.0;
  return x;
}

const char* game_name(ControllerType t) { return to_string(t); }

Solution solve_weights_system(const LinearSystem& s, const Layout& L, ControllerType type,
                              std::vector<int> zero_q, bool fixed_active_set) {
  Solution sol;
  sol.normalised = s.g0.cwiseAbs().maxCoeff() == 0.0;
  while (true) {
    int rank = 0, n_free = 0;
    sol.x = solve_with(s, L, sol.normalised, zero_q, &rank, &n_free);
    if (rank < n_free)
      throw RunError(std::string("the ") + game_name(type) +
                     " optimality conditions do not determine the weights (rank " +
                     std::to_string(rank) + " of " + std::to_string(n_free) + " unknowns)");
    if (fixed_active_set) break;
    // Active set for diag Qhh >= 0: hold the most negative at 0 and solve again.
    int worst = -1;
    double worst_val = 0;
    for (int j = 0; j < L.nq(); ++j)
      if (sol.x(j) < worst_val) {
        worst_val = sol.x(j);
        worst = j;
      }
    if (worst < 0) break;
    zero_q.push_back(worst);
  }
  sol.zero_q = zero_q;
  return sol;
}

Vec weights_vector(const Vec& x, const Layout& L) { return x.head(L.nq() + L.nr()); }

}  // namespace

WeightFit fit_weights(const Game& game, ControllerType type, double alpha, const Mat& K_h,
                      const Mat& K_r) {
  const int n = game.dof(), ns = game.n_state();
  if (K_h.rows() != n || K_h.cols() != ns)
    throw RunError("fit_weights: K_h must be " + std::to_string(n) + "x" + std::to_string(ns));
  if (type != ControllerType::lqr && (K_r.rows() != n || K_r.cols() != ns))
    throw RunError("fit_weights: the robot gain K_r must be " + std::to_string(n) + "x" +
                   std::to_string(ns));
  if (!(alpha > 0 && alpha < 1)) throw RunError("fit_weights: alpha must be in (0, 1)");
  const Conditions c(game, type, alpha, K_h, type == ControllerType::lqr ? Mat() : K_r);
  const LinearSystem s = build(c);
  const Solution sol = solve_weights_system(s, c.L, type, {}, false);
  WeightFit w;
  w.normalised = sol.normalised;
  w.Qhh = sol.x.head(c.L.nq()).asDiagonal();
  w.Rh = sym_from(sol.x, c.L.nq(), n);
  double terms = 0;
  const std::vector<double> r = c.eval(sol.x, &terms);
  w.residual =
      terms > 0 ? Eigen::Map<const Vec>(r.data(), static_cast<long>(r.size())).norm() / terms : 0.0;
  Eigen::SelfAdjointEigenSolver<Mat> er(w.Rh);
  if (!(er.eigenvalues().minCoeff() > 0))
    throw RunError(std::string("no positive definite R_h makes this gain optimal in the ") +
                   game_name(type) + " game (smallest eigenvalue of the least-squares R_h: " +
                   fmt_double(er.eigenvalues().minCoeff()) + ")");
  if (!w.Qhh.allFinite() || !w.Rh.allFinite())
    throw RunError("the inverse problem produced non-finite weights");
  return w;
}

namespace {

// Standard errors by the delta method (see ioc.h).
void standard_errors(const Game& game, ControllerType type, double alpha, const GainFit& gh,
                     const Mat& K_r, double step, IocFit& fit) {
  const Conditions c0(game, type, alpha, gh.K, K_r);
  const Layout L = c0.L;
  const int nk = static_cast<int>(gh.K.size());
  const int nw = L.nq() + L.nr();
  Mat J(nw, nk);
  const double kscale = gh.K.cwiseAbs().maxCoeff();
  for (int k = 0; k < nk; ++k) {
    Mat Kp = gh.K, Km = gh.K;
    const double h = step * std::max(std::abs(gh.K(k)), 1e-3 * kscale);
    Kp(k) += h;  // column-major linear index, the order of cov_vecK
    Km(k) -= h;
    const Conditions cp(game, type, alpha, Kp, K_r), cm(game, type, alpha, Km, K_r);
    // Without the sign constraints: a weight held at 0 by the active set still reports how
    // well the data determine it.
    const Vec xp = solve_weights_system(build(cp), L, type, {}, true).x;
    const Vec xm = solve_weights_system(build(cm), L, type, {}, true).x;
    J.col(k) = (weights_vector(xp, L) - weights_vector(xm, L)) / (2 * h);
  }
  const Mat cov = J * gh.cov_vecK * J.transpose();
  const Vec se = cov.diagonal().cwiseMax(0.0).cwiseSqrt();
  fit.Qhh_std_error = se.head(L.nq()).asDiagonal();
  fit.Rh_std_error = sym_from(se, L.nq(), L.n);
}

}  // namespace

IocFit fit_ioc(const IocData& data, const Game& game, ControllerType type, double alpha,
               const IocOptions& opt) {
  const int n = game.dof(), ns = game.n_state();
  if (data.dof != n)
    throw InputError(data.source + ": error: the data have " + std::to_string(data.dof) +
                     " DOF, the scenario " + std::to_string(n));
  if (!(alpha > 0 && alpha < 1))
    throw InputError("ioc: error: alpha must be in (0, 1) (got " + fmt_double(alpha) + ")");
  IocFit fit;
  fit.game = type;
  fit.alpha = alpha;
  fit.samples = data.rows();
  // Rows at or after a set-point change time start a new segment (the loop's rule: the first
  // sample at or after t is under the new target).
  std::vector<long> starts;
  for (double tc : opt.setpoint_changes) {
    const double tol = 1e-9 * std::max(1.0, std::abs(tc));
    long r = 0;
    while (r < data.rows() && data.t(r) < tc - tol) ++r;
    if (r == 0 || r >= data.rows() || (!starts.empty() && r <= starts.back()))
      throw InputError(data.source + ": error: the set-point change at t = " + fmt_double(tc) +
                       " s has no rows of its own in the data (t from " + fmt_double(data.t(0)) +
                       " to " + fmt_double(data.t(data.rows() - 1)) + " s)");
    starts.push_back(r);
  }
  const GainFit gh = fit_gain(data.z, data.u_h, opt, data.source + " (uh_*)", starts);
  fit.gain = gh.K;
  fit.gain_residual = gh.residual;
  fit.condition = gh.condition;
  // s = [K_x^-1 c; 0]: the set-point's velocity components are 0.
  const Mat Kx = gh.K.leftCols(n);
  Eigen::JacobiSVD<Mat> svd(Kx, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vec sv = svd.singularValues();
  if (!(sv.minCoeff() > 1e-12 * std::max(sv.maxCoeff(), 1e-300)))
    throw RunError(
        "the position block of the fitted gain is singular: the human's set-point "
        "is not determined by the data");
  fit.setpoint = Vec::Zero(ns);
  fit.setpoint.head(n) = svd.solve(gh.c);
  for (size_t j = 1; j < gh.c_segments.size(); ++j) {
    Vec s = Vec::Zero(ns);
    s.head(n) = svd.solve(gh.c_segments[j]);
    fit.setpoint_schedule.emplace_back(opt.setpoint_changes[j - 1], s);
  }

  if (type != ControllerType::lqr) {
    if (opt.K_r.size() != 0) {
      fit.K_r = opt.K_r;
      fit.K_r_source = "given";
    } else if (data.u_r.cols() == n) {
      fit.K_r = fit_gain(data.z, data.u_r, opt, data.source + " (ur_*)", starts).K;
      fit.K_r_source = "data";
    } else {
      const ControllerGains robot = solve_controller(game, type, alpha);
      if (!robot.ok())
        throw RunError(std::string("the robot's ") + to_string(type) +
                       " controller of the scenario cannot be solved: " + robot.message);
      fit.K_r = robot.K_r;
      fit.K_r_source = "scenario";
    }
  }
  const WeightFit w = fit_weights(game, type, alpha, gh.K, fit.K_r);
  fit.Qhh = w.Qhh;
  fit.Rh = w.Rh;
  fit.weight_residual = w.residual;
  fit.normalised = w.normalised;
  standard_errors(game, type, alpha, gh, fit.K_r, opt.fd_step, fit);

  // Forward check: the game solved with the fitted weights against the fitted gain.
  Game fitted = game;
  fitted.w.Qhh = fit.Qhh;
  fitted.w.Rh = fit.Rh;
  const ControllerGains again = solve_controller(fitted, type, alpha);
  fit.reproduced_gain_error = again.ok() ? (again.K_h - gh.K).norm() / gh.K.norm() : kInf;
  return fit;
}

IocFit fit_ioc_from_csv(const std::filesystem::path& csv, const Scenario& sc) {
  const std::string where = sc.source_file.empty() ? std::string("scenario") : sc.source_file;
  if (sc.controller.switching)
    throw InputError(where +
                     ": error: ioc needs a fixed game: controller.type must be cgt, "
                     "lqr or ncgt (got switching)");
  if (!sc.controller.alpha_schedule.empty() || sc.controller.arbitration.enabled)
    throw InputError(where + ": error: ioc needs a constant controller.alpha");
  const IocData data = read_ioc_csv(csv);
  const Game game = make_game(sc.plant, sc.weights, sc.task.ref_h, sc.task.ref_r);
  IocOptions opt;
  for (const auto& entry : sc.task.ref_h_schedule) opt.setpoint_changes.push_back(entry.first);
  return fit_ioc(data, game, sc.controller.type, sc.controller.alpha, opt);
}

// ---------------------------------------------------------------------------------------------
// Fit file
namespace {

std::string yaml_number(double x) {
  if (std::isnan(x)) return ".nan";
  if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
  return fmt_double(x);
}
std::string yaml_vec(const Vec& v) {
  std::string s = "[";
  for (long i = 0; i < v.size(); ++i) s += (i ? ", " : "") + yaml_number(v(i));
  return s + "]";
}
std::string yaml_mat(const Mat& m) {
  std::string s = "[";
  for (long i = 0; i < m.rows(); ++i) s += (i ? ", " : "") + yaml_vec(m.row(i).transpose());
  return s + "]";
}

}  // namespace

std::string ioc_fit_to_yaml(const IocFit& f) {
  std::ostringstream o;
  o << "# phrisim ioc fit: u_h = -gain (z - setpoint); weights for the assumed game\n";
  o << "ioc:\n";
  o << "  game: " << to_string(f.game) << "\n";
  o << "  alpha: " << yaml_number(f.alpha) << "\n";
  o << "  gain: " << yaml_mat(f.gain) << "\n";
  o << "  setpoint: " << yaml_vec(f.setpoint) << "\n";
  if (!f.setpoint_schedule.empty()) {
    o << "  setpoint_schedule: [";  // the set-point from t on (task.ref_h_schedule's times)
    for (size_t j = 0; j < f.setpoint_schedule.size(); ++j)
      o << (j ? ", " : "") << "[" << yaml_number(f.setpoint_schedule[j].first) << ", "
        << yaml_vec(f.setpoint_schedule[j].second) << "]";
    o << "]\n";
  }
  o << "  weights:\n";
  o << "    Qhh: " << yaml_mat(f.Qhh) << "\n";
  o << "    Rh: " << yaml_mat(f.Rh) << "\n";
  if (f.Qhh_std_error.size() && f.Rh_std_error.size()) {
    o << "  std_errors:  # delta method from the regression residual\n";
    o << "    Qhh: " << yaml_mat(f.Qhh_std_error) << "\n";
    o << "    Rh: " << yaml_mat(f.Rh_std_error) << "\n";
  }
  o << "  gain_residual: " << yaml_number(f.gain_residual) << "\n";
  o << "  weight_residual: " << yaml_number(f.weight_residual) << "\n";
  o << "  samples: " << f.samples << "\n";
  o << "  normalised: " << (f.normalised ? "true" : "false") << "\n";
  if (f.K_r.size()) {
    o << "  robot_gain: " << yaml_mat(f.K_r) << "\n";
    o << "  robot_gain_source: " << f.K_r_source << "\n";
  }
  o << "  condition: " << yaml_number(f.condition) << "\n";
  o << "  reproduced_gain_error: " << yaml_number(f.reproduced_gain_error) << "\n";
  return o.str();
}

namespace {

SourceLoc loc_of(const std::string& file, const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return SourceLoc{file, m.line + 1, m.column + 1};
}

// Map entries with duplicate detection (yaml-cpp 0.7 silently keeps the first).
std::vector<std::pair<std::string, YAML::Node>> entries(const std::string& file,
                                                        const YAML::Node& map,
                                                        const std::string& what) {
  if (!map.IsMap()) throw InputError(loc_of(file, map), what + " must be a mapping");
  std::vector<std::pair<std::string, YAML::Node>> out;
  std::set<std::string> seen;
  for (const auto& kv : map) {
    if (!kv.first.IsScalar())
      throw InputError(loc_of(file, kv.first), "keys of " + what + " must be names");
    std::string key = kv.first.Scalar();
    if (!seen.insert(key).second)
      throw InputError(loc_of(file, kv.first), "duplicate key '" + key + "' in " + what);
    out.emplace_back(key, kv.second);
  }
  return out;
}

double number_of(const std::string& file, const YAML::Node& n, const std::string& what,
                 bool finite = true) {
  if (!n.IsScalar()) throw InputError(loc_of(file, n), what + " must be a number");
  const std::string& s = n.Scalar();
  double v = 0;
  if (s == ".nan" || s == ".NaN" || s == "nan") {
    v = std::nan("");
  } else if (s == ".inf" || s == "inf" || s == "+.inf") {
    v = kInf;
  } else if (s == "-.inf" || s == "-inf") {
    v = -kInf;
  } else {
    std::optional<double> p = parse_number(s);
    if (!p) throw InputError(loc_of(file, n), what + " must be a number (got '" + s + "')");
    v = *p;
  }
  if (finite && !std::isfinite(v))
    throw InputError(loc_of(file, n), what + " must be finite (got '" + s + "')");
  return v;
}

Vec vector_of(const std::string& file, const YAML::Node& n, const std::string& what) {
  if (!n.IsSequence() || n.size() == 0)
    throw InputError(loc_of(file, n), what + " must be a non-empty list of numbers");
  if (n.size() > 12) throw InputError(loc_of(file, n), what + " has more than 12 entries");
  Vec v(static_cast<long>(n.size()));
  for (size_t i = 0; i < n.size(); ++i) v(static_cast<long>(i)) = number_of(file, n[i], what);
  return v;
}

// A matrix written as a list of rows, a diagonal list, or (when `square` > 0) a scalar times I.
Mat matrix_of(const std::string& file, const YAML::Node& n, const std::string& what, int square) {
  if (n.IsScalar()) {
    if (square <= 0) throw InputError(loc_of(file, n), what + " must be a matrix (list of rows)");
    return number_of(file, n, what) * Mat::Identity(square, square);
  }
  if (!n.IsSequence() || n.size() == 0)
    throw InputError(loc_of(file, n), what + " must be a matrix (list of rows) or a diagonal");
  if (n.size() > 12) throw InputError(loc_of(file, n), what + " has more than 12 rows");
  if (!n[0].IsSequence()) return vector_of(file, n, what).asDiagonal();
  const long rows = static_cast<long>(n.size());
  long cols = -1;
  Mat m;
  for (long i = 0; i < rows; ++i) {
    const YAML::Node row = n[static_cast<size_t>(i)];
    if (!row.IsSequence())
      throw InputError(loc_of(file, row), what + ": every row must be a list of numbers");
    Vec r = vector_of(file, row, what);
    if (cols < 0) {
      cols = r.size();
      m.resize(rows, cols);
    } else if (r.size() != cols) {
      throw InputError(loc_of(file, row), what + ": rows of different lengths");
    }
    m.row(i) = r.transpose();
  }
  return m;
}

void check_symmetric(const std::string& file, const YAML::Node& n, const Mat& m,
                     const std::string& what, bool definite) {
  if (m.rows() != m.cols()) throw InputError(loc_of(file, n), what + " must be square");
  const double scale = std::max(m.cwiseAbs().maxCoeff(), 1e-300);
  if ((m - m.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale)
    throw InputError(loc_of(file, n), what + " must be symmetric");
  Eigen::SelfAdjointEigenSolver<Mat> e(0.5 * (m + m.transpose()));
  const double lmin = e.eigenvalues().minCoeff();
  if (definite && !(lmin > 0))
    throw InputError(loc_of(file, n), what + " must be positive definite (smallest eigenvalue " +
                                          fmt_double(lmin) + ")");
  if (!definite && lmin < -1e-12 * scale)
    throw InputError(loc_of(file, n), what +
                                          " must be positive semidefinite (smallest "
                                          "eigenvalue " +
                                          fmt_double(lmin) + ")");
}

}  // namespace

IocFit read_ioc_fit(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(SourceLoc{file, 0, 0}, "is a directory, not a fit file");
  constexpr size_t kMaxFitBytes = 1 << 20;
  ReadFailure why = ReadFailure::none;
  const std::string text = read_file_bounded(path, kMaxFitBytes, &why);
  if (why != ReadFailure::none)
    throw InputError(SourceLoc{file, 0, 0},
                     "cannot read the IOC fit file: " + read_failure_text(why, kMaxFitBytes));
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(SourceLoc{file, e.mark.line + 1, e.mark.column + 1}, e.msg);
  }
  if (!root.IsDefined() || root.IsNull())
    throw InputError(SourceLoc{file, 1, 1}, "empty fit file (expected 'ioc:')");
  IocFit fit;
  fit.source = file;
  try {
    YAML::Node ioc;
    bool have_ioc = false;
    for (auto& [k, v] : entries(file, root, "the fit file")) {
      if (k != "ioc") throw InputError(loc_of(file, v), "unknown key '" + k + "' (expected ioc)");
      ioc = v;
      have_ioc = true;
    }
    if (!have_ioc) throw InputError(SourceLoc{file, 1, 1}, "missing 'ioc:'");
    // (a default YAML::Node converts to true: keep explicit flags)
    YAML::Node weights, std_errors, gain_node;
    bool have_weights = false, have_std_errors = false, have_gain = false, have_game = false;
    for (auto& [k, v] : entries(file, ioc, "ioc")) {
      if (k == "game") {
        const std::string g = v.IsScalar() ? v.Scalar() : "";
        if (g == "cgt")
          fit.game = ControllerType::cgt;
        else if (g == "lqr")
          fit.game = ControllerType::lqr;
        else if (g == "ncgt")
          fit.game = ControllerType::ncgt;
        else
          throw InputError(loc_of(file, v), "ioc.game must be cgt, lqr or ncgt");
        have_game = true;
      } else if (k == "alpha") {
        fit.alpha = number_of(file, v, "ioc.alpha");
        if (!(fit.alpha > 0 && fit.alpha < 1))
          throw InputError(loc_of(file, v), "ioc.alpha must be in (0, 1)");
      } else if (k == "gain") {
        fit.gain = matrix_of(file, v, "ioc.gain", 0);
        gain_node = v;
        have_gain = true;
      } else if (k == "setpoint") {
        fit.setpoint = vector_of(file, v, "ioc.setpoint");
      } else if (k == "setpoint_schedule") {
        if (!v.IsSequence())
          throw InputError(loc_of(file, v), "ioc.setpoint_schedule must be a list of [t, [...]]");
        for (const YAML::Node& e : v) {
          if (!e.IsSequence() || e.size() != 2)
            throw InputError(loc_of(file, e), "ioc.setpoint_schedule entries must be [t, [...]]");
          const double t = number_of(file, e[0], "ioc.setpoint_schedule t");
          if (!fit.setpoint_schedule.empty() && !(t > fit.setpoint_schedule.back().first))
            throw InputError(loc_of(file, e[0]), "ioc.setpoint_schedule times must increase");
          fit.setpoint_schedule.emplace_back(t, vector_of(file, e[1], "ioc.setpoint_schedule"));
        }
      } else if (k == "weights") {
        weights = v;
        have_weights = true;
      } else if (k == "std_errors") {
        std_errors = v;
        have_std_errors = true;
      } else if (k == "gain_residual" || k == "weight_residual" || k == "condition" ||
                 k == "reproduced_gain_error") {
        const double x = number_of(file, v, "ioc." + k, false);
        if (k == "gain_residual") fit.gain_residual = x;
        if (k == "weight_residual") fit.weight_residual = x;
        if (k == "condition") fit.condition = x;
        if (k == "reproduced_gain_error") fit.reproduced_gain_error = x;
      } else if (k == "samples") {
        const double x = number_of(file, v, "ioc.samples");
        if (x < 0 || x != std::floor(x) || x > 1e12)
          throw InputError(loc_of(file, v), "ioc.samples must be a whole number");
        fit.samples = static_cast<long>(x);
      } else if (k == "normalised") {
        if (!v.IsScalar() || (v.Scalar() != "true" && v.Scalar() != "false"))
          throw InputError(loc_of(file, v), "ioc.normalised must be true or false");
        fit.normalised = v.Scalar() == "true";
      } else if (k == "robot_gain") {
        fit.K_r = matrix_of(file, v, "ioc.robot_gain", 0);
      } else if (k == "robot_gain_source") {
        fit.K_r_source = v.IsScalar() ? v.Scalar() : "";
      } else {
        throw InputError(
            loc_of(file, v),
            "unknown key 'ioc." + k +
                "' (expected game, alpha, gain, setpoint, setpoint_schedule, weights, std_errors, "
                "gain_residual, weight_residual, samples, ...)");
      }
    }
    (void)have_game;
    if (!have_weights) throw InputError(loc_of(file, ioc), "missing ioc.weights {Qhh, Rh}");
    YAML::Node qn, rn;
    bool have_q = false, have_r = false;
    for (auto& [k, v] : entries(file, weights, "ioc.weights")) {
      if (k == "Qhh") {
        qn = v;
        have_q = true;
      } else if (k == "Rh") {
        rn = v;
        have_r = true;
      } else {
        throw InputError(loc_of(file, v), "unknown key 'ioc.weights." + k + "' (expected Qhh, Rh)");
      }
    }
    if (!have_q) throw InputError(loc_of(file, weights), "missing ioc.weights.Qhh");
    if (!have_r) throw InputError(loc_of(file, weights), "missing ioc.weights.Rh");
    fit.Qhh = matrix_of(file, qn, "ioc.weights.Qhh", 0);
    if (fit.Qhh.rows() % 2 != 0 || fit.Qhh.rows() != fit.Qhh.cols())
      throw InputError(loc_of(file, qn), "ioc.weights.Qhh must be 2n x 2n (z = [dx; v])");
    const int n = static_cast<int>(fit.Qhh.rows() / 2);
    fit.Rh = matrix_of(file, rn, "ioc.weights.Rh", n);
    if (fit.Rh.rows() != n || fit.Rh.cols() != n)
      throw InputError(loc_of(file, rn),
                       "ioc.weights.Rh must be " + std::to_string(n) + "x" + std::to_string(n) +
                           " (Qhh is " + std::to_string(2 * n) + "x" + std::to_string(2 * n) + ")");
    check_symmetric(file, qn, fit.Qhh, "ioc.weights.Qhh", false);
    check_symmetric(file, rn, fit.Rh, "ioc.weights.Rh", true);
    if (have_gain && (fit.gain.rows() != n || fit.gain.cols() != 2 * n))
      throw InputError(loc_of(file, gain_node),
                       "ioc.gain must be " + std::to_string(n) + "x" + std::to_string(2 * n));
    if (have_std_errors) {
      for (auto& [k, v] : entries(file, std_errors, "ioc.std_errors")) {
        if (k == "Qhh")
          fit.Qhh_std_error = matrix_of(file, v, "ioc.std_errors.Qhh", 2 * n);
        else if (k == "Rh")
          fit.Rh_std_error = matrix_of(file, v, "ioc.std_errors.Rh", n);
        else
          throw InputError(loc_of(file, v), "unknown key 'ioc.std_errors." + k + "'");
      }
    }
  } catch (const YAML::Exception& e) {
    throw InputError(SourceLoc{file, e.mark.line + 1, e.mark.column + 1}, e.msg);
  }
  return fit;
}

}  // namespace phrisim
