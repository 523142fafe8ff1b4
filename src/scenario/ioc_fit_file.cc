#include "scenario/ioc_fit_file.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "common/bounded_read.h"
#include "common/error.h"
#include "common/numfmt.h"
#include "common/paths.h"
#include "scenario/yaml_tree.h"

namespace phrisim {

namespace {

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
  o << "  identifiable: " << (identifiability_problem(f).empty() ? "true" : "false") << "\n";
  return o.str();
}

namespace {

// An error at a position of the fit file; read_ioc_fit turns it into an InputError with the
// source line and a caret under the column, as the scenario loader's errors have.
struct FitError {
  FitError(SourceLoc where, std::string message)
      : loc(std::move(where)), what(std::move(message)) {}
  SourceLoc loc;
  std::string what;
};

SourceLoc loc_of(const std::string& file, const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return SourceLoc{file, m.line + 1, m.column + 1};
}

// Map entries with duplicate detection (yaml-cpp 0.7 silently keeps the first).
std::vector<std::pair<std::string, YAML::Node>> entries(const std::string& file,
                                                        const YAML::Node& map,
                                                        const std::string& what) {
  if (!map.IsMap()) throw FitError(loc_of(file, map), what + " must be a mapping");
  std::vector<std::pair<std::string, YAML::Node>> out;
  std::set<std::string> seen;
  for (const auto& kv : map) {
    if (!kv.first.IsScalar())
      throw FitError(loc_of(file, kv.first), "keys of " + what + " must be names");
    std::string key = kv.first.Scalar();
    if (!seen.insert(key).second)
      throw FitError(loc_of(file, kv.first), "duplicate key '" + key + "' in " + what);
    out.emplace_back(key, kv.second);
  }
  return out;
}

double number_of(const std::string& file, const YAML::Node& n, const std::string& what,
                 bool finite = true) {
  if (!n.IsScalar()) throw FitError(loc_of(file, n), what + " must be a number");
  const std::string& s = n.Scalar();
  double v = 0;
  if (s == ".nan" || s == ".NaN" || s == "nan") {
    v = std::nan("");
  } else if (s == ".inf" || s == "inf" || s == "+.inf") {
    v = kInf;
  } else if (s == "-.inf" || s == "-inf") {
    v = -kInf;
  } else {
    std::optional<double> p = parse_finite_double(s);
    if (!p) throw FitError(loc_of(file, n), what + " must be a number (got '" + s + "')");
    v = *p;
  }
  if (finite && !std::isfinite(v))
    throw FitError(loc_of(file, n), what + " must be finite (got '" + s + "')");
  return v;
}

Vec vector_of(const std::string& file, const YAML::Node& n, const std::string& what) {
  if (!n.IsSequence() || n.size() == 0)
    throw FitError(loc_of(file, n), what + " must be a non-empty list of numbers");
  if (n.size() > 12) throw FitError(loc_of(file, n), what + " has more than 12 entries");
  Vec v(static_cast<long>(n.size()));
  for (size_t i = 0; i < n.size(); ++i) v(static_cast<long>(i)) = number_of(file, n[i], what);
  return v;
}

// A matrix written as a list of rows, a diagonal list, or (when `square` > 0) a scalar times I.
Mat matrix_of(const std::string& file, const YAML::Node& n, const std::string& what, int square) {
  if (n.IsScalar()) {
    if (square <= 0) throw FitError(loc_of(file, n), what + " must be a matrix (list of rows)");
    return number_of(file, n, what) * Mat::Identity(square, square);
  }
  if (!n.IsSequence() || n.size() == 0)
    throw FitError(loc_of(file, n), what + " must be a matrix (list of rows) or a diagonal");
  if (n.size() > 12) throw FitError(loc_of(file, n), what + " has more than 12 rows");
  if (!n[0].IsSequence()) return vector_of(file, n, what).asDiagonal();
  const long rows = static_cast<long>(n.size());
  long cols = -1;
  Mat m;
  for (long i = 0; i < rows; ++i) {
    const YAML::Node row = n[static_cast<size_t>(i)];
    if (!row.IsSequence())
      throw FitError(loc_of(file, row), what + ": every row must be a list of numbers");
    Vec r = vector_of(file, row, what);
    if (cols < 0) {
      cols = r.size();
      m.resize(rows, cols);
    } else if (r.size() != cols) {
      throw FitError(loc_of(file, row), what + ": rows of different lengths");
    }
    m.row(i) = r.transpose();
  }
  return m;
}

void check_symmetric(const std::string& file, const YAML::Node& n, const Mat& m,
                     const std::string& what, bool definite) {
  if (m.rows() != m.cols()) throw FitError(loc_of(file, n), what + " must be square");
  const double scale = std::max(m.cwiseAbs().maxCoeff(), 1e-300);
  if ((m - m.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale)
    throw FitError(loc_of(file, n), what + " must be symmetric");
  Eigen::SelfAdjointEigenSolver<Mat> e(0.5 * (m + m.transpose()));
  const double lmin = e.eigenvalues().minCoeff();
  if (definite && !(lmin > 0))
    throw FitError(loc_of(file, n), what + " must be positive definite (smallest eigenvalue " +
                                        fmt_double(lmin) + ")");
  if (!definite && lmin < -1e-12 * scale)
    throw FitError(loc_of(file, n), what +
                                        " must be positive semidefinite (smallest "
                                        "eigenvalue " +
                                        fmt_double(lmin) + ")");
}

}  // namespace

namespace {

// The text of a fit file; InputError for a missing, unreadable or oversized file.
std::string read_fit_text(const std::filesystem::path& path) {
  (void)open_input_file(path, "fit file", "IOC fit file");  // a directory or a missing file
  constexpr size_t kMaxFitBytes = 1 << 20;
  ReadFailure why = ReadFailure::none;
  std::string text = read_file_bounded(path, kMaxFitBytes, &why);  // /dev/zero stops at 1 MiB
  if (why != ReadFailure::none)
    throw InputError(SourceLoc{path.string(), 0, 0},
                     "cannot read the IOC fit file: " + read_failure_text(why, kMaxFitBytes));
  return text;
}

// The parsed document of a fit file (not empty); FitError for bad YAML.
YAML::Node load_fit_document(const std::string& file, const std::string& text) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw FitError(SourceLoc{file, e.mark.line + 1, e.mark.column + 1}, e.msg);
  }
  if (!root.IsDefined() || root.IsNull())
    throw FitError(SourceLoc{file, 1, 1}, "empty fit file (expected 'ioc:')");
  return root;
}

// The sections of `ioc:` read after its other keys (they need the DOF of the weights).
// (A default YAML::Node converts to true: keep explicit flags.)
struct FitSections {
  YAML::Node weights, std_errors, gain;
  bool have_weights = false, have_std_errors = false, have_gain = false;
};

void read_setpoint_schedule(const std::string& file, const YAML::Node& v, IocFit& fit) {
  if (!v.IsSequence())
    throw FitError(loc_of(file, v), "ioc.setpoint_schedule must be a list of [t, [...]]");
  for (const YAML::Node& e : v) {
    if (!e.IsSequence() || e.size() != 2)
      throw FitError(loc_of(file, e), "ioc.setpoint_schedule entries must be [t, [...]]");
    const double t = number_of(file, e[0], "ioc.setpoint_schedule t");
    if (!fit.setpoint_schedule.empty() && !(t > fit.setpoint_schedule.back().first))
      throw FitError(loc_of(file, e[0]), "ioc.setpoint_schedule times must increase");
    fit.setpoint_schedule.emplace_back(t, vector_of(file, e[1], "ioc.setpoint_schedule"));
  }
}

// The diagnostics: numbers that may be .inf or .nan (a failed forward check).
bool read_diagnostic(const std::string& file, const std::string& k, const YAML::Node& v,
                     IocFit& fit) {
  double* field = k == "gain_residual"           ? &fit.gain_residual
                  : k == "weight_residual"       ? &fit.weight_residual
                  : k == "condition"             ? &fit.condition
                  : k == "reproduced_gain_error" ? &fit.reproduced_gain_error
                                                 : nullptr;
  if (field) *field = number_of(file, v, "ioc." + k, false);
  return field != nullptr;
}

void read_ioc_key(const std::string& file, const std::string& k, const YAML::Node& v, IocFit& fit,
                  FitSections& later) {
  if (k == "game") {
    const auto g = controller_type_from_string(v.IsScalar() ? v.Scalar() : "");
    if (!g) throw FitError(loc_of(file, v), "ioc.game must be cgt, lqr or ncgt");
    fit.game = *g;
  } else if (k == "alpha") {
    fit.alpha = number_of(file, v, "ioc.alpha");
    if (!(fit.alpha > 0 && fit.alpha < 1))
      throw FitError(loc_of(file, v), "ioc.alpha must be in (0, 1)");
  } else if (k == "gain") {
    fit.gain = matrix_of(file, v, "ioc.gain", 0);
    later.gain = v;
    later.have_gain = true;
  } else if (k == "setpoint") {
    fit.setpoint = vector_of(file, v, "ioc.setpoint");
  } else if (k == "setpoint_schedule") {
    read_setpoint_schedule(file, v, fit);
  } else if (k == "weights") {
    later.weights = v;
    later.have_weights = true;
  } else if (k == "std_errors") {
    later.std_errors = v;
    later.have_std_errors = true;
  } else if (read_diagnostic(file, k, v, fit)) {
  } else if (k == "samples") {
    const double x = number_of(file, v, "ioc.samples");
    if (x < 0 || x != std::floor(x) || x > 1e12)
      throw FitError(loc_of(file, v), "ioc.samples must be a whole number");
    fit.samples = static_cast<long>(x);
  } else if (k == "normalised") {
    if (!v.IsScalar() || (v.Scalar() != "true" && v.Scalar() != "false"))
      throw FitError(loc_of(file, v), "ioc.normalised must be true or false");
    fit.normalised = v.Scalar() == "true";
  } else if (k == "robot_gain") {
    fit.K_r = matrix_of(file, v, "ioc.robot_gain", 0);
  } else if (k == "robot_gain_source") {
    fit.K_r_source = v.IsScalar() ? v.Scalar() : "";
  } else if (k == "identifiable") {  // derived from the diagnostics: recomputed, never trusted
    if (!v.IsScalar() || (v.Scalar() != "true" && v.Scalar() != "false"))
      throw FitError(loc_of(file, v), "ioc.identifiable must be true or false");
  } else {
    throw FitError(
        loc_of(file, v),
        "unknown key 'ioc." + k +
            "' (expected game, alpha, gain, setpoint, setpoint_schedule, weights, std_errors, "
            "gain_residual, weight_residual, samples, ...)");
  }
}

// ioc.weights {Qhh, Rh}; returns the DOF n.
int read_weights(const std::string& file, const YAML::Node& weights, IocFit& fit) {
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
      throw FitError(loc_of(file, v), "unknown key 'ioc.weights." + k + "' (expected Qhh, Rh)");
    }
  }
  if (!have_q) throw FitError(loc_of(file, weights), "missing ioc.weights.Qhh");
  if (!have_r) throw FitError(loc_of(file, weights), "missing ioc.weights.Rh");
  fit.Qhh = matrix_of(file, qn, "ioc.weights.Qhh", 0);
  if (fit.Qhh.rows() % 2 != 0 || fit.Qhh.rows() != fit.Qhh.cols())
    throw FitError(loc_of(file, qn), "ioc.weights.Qhh must be 2n x 2n (z = [dx; v])");
  const int n = static_cast<int>(fit.Qhh.rows() / 2);
  fit.Rh = matrix_of(file, rn, "ioc.weights.Rh", n);
  if (fit.Rh.rows() != n || fit.Rh.cols() != n)
    throw FitError(loc_of(file, rn),
                   "ioc.weights.Rh must be " + dims(n, n) + " (Qhh is " + dims(2 * n, 2 * n) + ")");
  check_symmetric(file, qn, fit.Qhh, "ioc.weights.Qhh", false);
  check_symmetric(file, rn, fit.Rh, "ioc.weights.Rh", true);
  return n;
}

void read_std_errors(const std::string& file, const YAML::Node& std_errors, int n, IocFit& fit) {
  for (auto& [k, v] : entries(file, std_errors, "ioc.std_errors")) {
    if (k == "Qhh")
      fit.Qhh_std_error = matrix_of(file, v, "ioc.std_errors.Qhh", 2 * n);
    else if (k == "Rh")
      fit.Rh_std_error = matrix_of(file, v, "ioc.std_errors.Rh", n);
    else
      throw FitError(loc_of(file, v), "unknown key 'ioc.std_errors." + k + "'");
  }
}

IocFit parse_ioc_fit(const std::string& file, const std::string& text) {
  const YAML::Node root = load_fit_document(file, text);
  IocFit fit;
  fit.source = file;
  try {
    YAML::Node ioc;
    bool have_ioc = false;
    for (auto& [k, v] : entries(file, root, "the fit file")) {
      if (k != "ioc") throw FitError(loc_of(file, v), "unknown key '" + k + "' (expected ioc)");
      ioc = v;
      have_ioc = true;
    }
    if (!have_ioc) throw FitError(SourceLoc{file, 1, 1}, "missing 'ioc:'");
    FitSections later;
    for (auto& [k, v] : entries(file, ioc, "ioc")) read_ioc_key(file, k, v, fit, later);
    if (!later.have_weights) throw FitError(loc_of(file, ioc), "missing ioc.weights {Qhh, Rh}");
    const int n = read_weights(file, later.weights, fit);
    if (later.have_gain && (fit.gain.rows() != n || fit.gain.cols() != 2 * n))
      throw FitError(loc_of(file, later.gain), "ioc.gain must be " + dims(n, 2 * n));
    if (later.have_std_errors) read_std_errors(file, later.std_errors, n, fit);
  } catch (const YAML::Exception& e) {
    throw FitError(SourceLoc{file, e.mark.line + 1, e.mark.column + 1}, e.msg);
  }
  return fit;
}

}  // namespace

IocFit read_ioc_fit(const std::filesystem::path& path) {
  const std::string text = read_fit_text(path);
  try {
    return parse_ioc_fit(path.string(), text);
  } catch (const FitError& e) {
    throw InputError(scenario_detail::format_error(e.loc, e.what, &text));
  }
}

FittedWeights read_fitted_weights(const std::filesystem::path& path) {
  IocFit fit = read_ioc_fit(path);
  return FittedWeights{std::move(fit.Qhh), std::move(fit.Rh), path.string()};
}

}  // namespace phrisim
