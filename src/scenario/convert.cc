#include "scenario/convert.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <initializer_list>

#include "common/numfmt.h"
#include "scenario/schema.h"

namespace phrisim::scenario_detail {

bool valid_name(const std::string& name) {
  if (name.empty() || name.size() > 200 || name == "." || name.find("..") != std::string::npos)
    return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '.' || c == '-';
    if (!ok) return false;
  }
  return true;
}

namespace {

namespace fs = std::filesystem;

constexpr double kMaxSteps = 1e8;
constexpr double kGridTol = 1e-9;  // relative tolerance of "a whole number of steps"

std::string shorten(const std::string& s) { return s.size() <= 40 ? s : s.substr(0, 37) + "..."; }

std::string describe(const YNode& n) {
  switch (n.kind) {
    case YNode::Kind::null:
      return "nothing (an empty value)";
    case YNode::Kind::map:
      return "a map";
    case YNode::Kind::seq:
      return "a list";
    case YNode::Kind::scalar:
      return n.plain ? "'" + shorten(n.text) + "'"
                     : "the quoted string \"" + shorten(n.text) + "\"";
  }
  return "?";
}

std::string join(std::initializer_list<const char*> names) {
  std::string s;
  for (const char* n : names) s += (s.empty() ? "" : ", ") + std::string(n);
  return s;
}

bool all_digits(const std::string& s, size_t from, size_t to) {
  if (from >= to) return false;
  for (size_t i = from; i < to; ++i)
    if (s[i] < '0' || s[i] > '9') return false;
  return true;
}

// YAML 1.2 core-schema floats: [-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?, .inf, .nan.
enum class NumStatus { ok, not_number, out_of_range };
NumStatus parse_number(const std::string& text, double& out) {
  std::string t = text;
  bool negative = false;
  if (!t.empty() && (t[0] == '+' || t[0] == '-')) {
    negative = t[0] == '-';
    t = t.substr(1);
  }
  if (t == ".inf" || t == ".Inf" || t == ".INF") {
    out = negative ? -kInf : kInf;
    return NumStatus::ok;
  }
  if (t == ".nan" || t == ".NaN" || t == ".NAN") {
    out = std::numeric_limits<double>::quiet_NaN();
    return text[0] == '+' || text[0] == '-' ? NumStatus::not_number : NumStatus::ok;
  }
  // Mantissa and exponent shapes, checked before from_chars (which also takes "inf", hex...).
  size_t e = t.find_first_of("eE");
  std::string mant = t.substr(0, e);
  if (e != std::string::npos) {
    size_t s = e + 1;
    if (s < t.size() && (t[s] == '+' || t[s] == '-')) ++s;
    if (!all_digits(t, s, t.size())) return NumStatus::not_number;
  }
  size_t dot = mant.find('.');
  if (dot == std::string::npos) {
    if (!all_digits(mant, 0, mant.size())) return NumStatus::not_number;
  } else {
    const bool int_ok = dot == 0 || all_digits(mant, 0, dot);
    const bool frac_ok = dot + 1 == mant.size() ? dot > 0 : all_digits(mant, dot + 1, mant.size());
    if (!int_ok || !frac_ok) return NumStatus::not_number;
  }
  double v = 0;
  auto res = std::from_chars(t.data(), t.data() + t.size(), v);
  if (res.ec == std::errc::result_out_of_range) return NumStatus::out_of_range;
  if (res.ec != std::errc() || res.ptr != t.data() + t.size()) return NumStatus::not_number;
  out = negative ? -v : v;
  return NumStatus::ok;
}

enum class Range { any, positive, nonneg, open01 };

const char* range_text(Range r) {
  switch (r) {
    case Range::any:
      return "a number";
    case Range::positive:
      return "> 0";
    case Range::nonneg:
      return ">= 0";
    case Range::open01:
      return "in (0, 1)";
  }
  return "";
}

bool in_range(double v, Range r) {
  switch (r) {
    case Range::any:
      return true;
    case Range::positive:
      return v > 0;
    case Range::nonneg:
      return v >= 0;
    case Range::open01:
      return v > 0 && v < 1;
  }
  return false;
}

enum class Definite { spd, psd };

std::string dims(int rows, int cols) { return std::to_string(rows) + "x" + std::to_string(cols); }

class Converter {
 public:
  Converter(const SourceTexts& texts, const SourceLoc& fallback)
      : texts_(texts), fallback_(fallback) {}

  [[noreturn]] void fail(const SourceLoc& loc, const std::string& what) const {
    auto it = texts_.find(loc.file);
    throw InputError(format_error(loc.file.empty() ? fallback_ : loc, what,
                                  it == texts_.end() ? nullptr : &it->second));
  }

  // The map under `key` of `parent` (nullptr when absent), with its keys checked.
  const YNode* section(const YNode* parent, const KeySpec& parent_spec, const std::string& key,
                       const std::string& path) const {
    const YNode* n = get(parent, key);
    if (!n) return nullptr;
    if (!n->is_map()) fail(n->loc, path + ": expected a map of keys, got " + describe(*n));
    check_keys(*n, *parent_spec.child(key), path);
    return n;
  }

  void check_keys(const YNode& map, const KeySpec& spec, const std::string& path) const {
    for (const MapEntry& e : map.entries)
      if (!spec.child(e.key) || e.key == "extends" || e.key == "sweep")
        fail(e.key_loc, "unknown key '" + shorten(e.key) + "' " +
                            (path.empty() ? "at the top level" : "in " + path) +
                            " (expected one of: " + spec.allowed() + ")");
  }

  static const YNode* get(const YNode* map, const std::string& key) {
    return map ? map->find(key) : nullptr;
  }

  double number(const YNode& n, const std::string& path, bool allow_inf = false) const {
    if (!n.is_scalar()) fail(n.loc, path + ": expected a number, got " + describe(n));
    if (!n.plain)
      fail(n.loc, path + ": expected a number, got " + describe(n) + " (write numbers unquoted)");
    double v = 0;
    switch (parse_number(n.text, v)) {
      case NumStatus::ok:
        break;
      case NumStatus::out_of_range:
        fail(n.loc, path + " is out of the range of a double (got " + shorten(n.text) + ")");
      case NumStatus::not_number: {
        std::string hint;
        if (n.text == "inf" || n.text == "-inf" || n.text == "Infinity") hint = "; write .inf";
        fail(n.loc, path + ": expected a number, got " + describe(n) + hint);
      }
    }
    if (std::isnan(v)) fail(n.loc, path + " must be a finite number (got " + n.text + ")");
    if (std::isinf(v) && !allow_inf)
      fail(n.loc, path + " must be a finite number (got " + n.text + ")");
    return v;
  }

  double number(const YNode& n, const std::string& path, Range r, bool allow_inf = false) const {
    double v = number(n, path, allow_inf);
    if (!in_range(v, r))
      fail(n.loc, path + " must be " + range_text(r) + (allow_inf ? " (.inf allowed)" : "") +
                      " (got " + shorten(n.text) + ")");
    return v;
  }

  double number_or(const YNode* map, const std::string& key, const std::string& sec, double def,
                   Range r, bool allow_inf = false) const {
    const YNode* n = get(map, key);
    return n ? number(*n, sec + "." + key, r, allow_inf) : def;
  }

  int64_t integer(const YNode& n, const std::string& path, int64_t lo, int64_t hi) const {
    if (!n.is_scalar() || !n.plain) fail(n.loc, path + ": expected an integer, got " + describe(n));
    const std::string& t = n.text;
    size_t s = (!t.empty() && (t[0] == '+' || t[0] == '-')) ? 1 : 0;
    if (!all_digits(t, s, t.size()))
      fail(n.loc, path + ": expected an integer, got " + describe(n));
    int64_t v = 0;
    auto res = std::from_chars(t.data() + (t[0] == '+' ? 1 : 0), t.data() + t.size(), v);
    if (res.ec != std::errc() || v < lo || v > hi)
      fail(n.loc, path + " must be an integer in [" + std::to_string(lo) + ", " +
                      std::to_string(hi) + "] (got " + shorten(t) + ")");
    return v;
  }

  uint64_t seed(const YNode* map, const std::string& sec, uint64_t def) const {
    const YNode* n = get(map, "seed");
    if (!n) return def;
    const std::string path = sec + ".seed";
    if (!n->is_scalar() || !n->plain || !all_digits(n->text, 0, n->text.size()))
      fail(n->loc,
           path + ": expected an integer in [0, 18446744073709551615], got " + describe(*n));
    uint64_t v = 0;
    auto res = std::from_chars(n->text.data(), n->text.data() + n->text.size(), v);
    if (res.ec != std::errc())
      fail(n->loc, path + " must be an integer in [0, 18446744073709551615] (got " +
                       shorten(n->text) + ")");
    return v;
  }

  bool boolean(const YNode* map, const std::string& key, const std::string& sec, bool def) const {
    const YNode* n = get(map, key);
    if (!n) return def;
    if (n->is_scalar() && n->plain) {
      const std::string& t = n->text;
      if (t == "true" || t == "True" || t == "TRUE") return true;
      if (t == "false" || t == "False" || t == "FALSE") return false;
    }
    fail(n->loc, sec + "." + key + ": expected true or false, got " + describe(*n));
  }

  std::string string(const YNode& n, const std::string& path) const {
    if (!n.is_scalar()) fail(n.loc, path + ": expected a string, got " + describe(n));
    return n.text;
  }

  // A [[t, value], ...] schedule at `path`: each entry must be a pair with a time in `times`,
  // strictly increasing; `value(i, t, node, entry_path)` reads the value.
  template <class ReadValue>
  void schedule(const YNode& list, const std::string& path, const char* value_name, Range times,
                ReadValue value) const {
    double prev_t = 0;
    for (size_t i = 0; i < list.items.size(); ++i) {
      const YNode& pair = list.items[i];
      const std::string p = path + "[" + std::to_string(i) + "]";
      if (!pair.is_seq() || pair.items.size() != 2)
        fail(pair.loc, p + ": expected a pair [t, " + value_name + "], got " +
                           (pair.is_seq() ? "a list of " + std::to_string(pair.items.size())
                                          : describe(pair)));
      const double t = number(pair.items[0], p + " time", times);
      if (i > 0 && !(t > prev_t))
        fail(pair.items[0].loc, p + ": schedule times must increase strictly (got " +
                                    fmt_double(t) + " after " + fmt_double(prev_t) + ")");
      value(t, pair, p);
      prev_t = t;
    }
  }

  std::string choice(const YNode* map, const std::string& key, const std::string& sec,
                     const std::string& def, std::initializer_list<const char*> allowed) const {
    const YNode* n = get(map, key);
    if (!n) return def;
    const std::string path = sec + "." + key;
    if (!n->is_scalar())
      fail(n->loc, path + ": expected one of " + join(allowed) + ", got " + describe(*n));
    for (const char* a : allowed)
      if (n->text == a) return n->text;
    fail(n->loc, path + ": unknown value '" + shorten(n->text) +
                     "' (expected one of: " + join(allowed) + ")");
  }

  // sim.axes: the task coordinates of the MuJoCo engine, one distinct name per DOF. Default:
  // [sim.axis] in 1 DOF, else the first dof names of x, y, z, rx, ry, rz. With more than one DOF
  // sim.axis is not used (files that set it for the linear engine stay valid).
  std::vector<std::string> task_axes(const YNode* sim, int n, const std::string& axis) const {
    static const std::vector<std::string> names = {"x", "y", "z", "rx", "ry", "rz"};
    const YNode* axis_n = get(sim, "axis");
    const YNode* axes_n = get(sim, "axes");
    if (!axes_n) {
      if (n == 1) return {axis};
      return std::vector<std::string>(names.begin(), names.begin() + n);
    }
    const std::string want =
        "a list of " + std::to_string(n) +
        " distinct names of x, y, z, rx, ry, rz (plant.dof = " + std::to_string(n) + ")";
    if (!axes_n->is_seq())
      fail(axes_n->loc, "sim.axes: expected " + want + ", got " + describe(*axes_n));
    if (static_cast<int>(axes_n->items.size()) != n)
      fail(axes_n->loc, "sim.axes has " + std::to_string(axes_n->items.size()) +
                            " entries (expected " + want + ")");
    std::vector<std::string> axes;
    for (const YNode& item : axes_n->items) {
      const std::string name = item.is_scalar() ? item.text : std::string();
      if (std::find(names.begin(), names.end(), name) == names.end())
        fail(item.loc, "sim.axes: unknown axis " +
                           (item.is_scalar() ? "'" + shorten(name) + "'" : describe(item)) +
                           " (expected one of: x, y, z, rx, ry, rz)");
      if (std::find(axes.begin(), axes.end(), name) != axes.end())
        fail(item.loc, "sim.axes: axis '" + name + "' appears twice (expected " + want + ")");
      axes.push_back(name);
    }
    if (n == 1 && axis_n && axes[0] != axis)
      fail(axes_n->loc, "sim.axes [" + axes[0] + "] contradicts sim.axis: " + axis +
                            " (expected one of them, or the same axis)");
    return axes;
  }

  ControllerType game_type(const YNode* map, const std::string& key, const std::string& sec,
                           ControllerType def) const {
    const std::string t = choice(map, key, sec,
                                 def == ControllerType::cgt   ? "cgt"
                                 : def == ControllerType::lqr ? "lqr"
                                                              : "ncgt",
                                 {"cgt", "lqr", "ncgt"});
    return t == "cgt"   ? ControllerType::cgt
           : t == "lqr" ? ControllerType::lqr
                        : ControllerType::ncgt;
  }

  // A vector of exactly `size` numbers.
  Vec vector(const YNode* map, const std::string& key, const std::string& sec, int size,
             const std::string& size_why, const Vec& def) const {
    const YNode* n = get(map, key);
    return n ? vector(*n, sec + "." + key, size, size_why) : def;
  }
  Vec vector(const YNode& n, const std::string& path, int size, const std::string& size_why) const {
    if (!n.is_seq())
      fail(n.loc, path + ": expected a list of " + std::to_string(size) + " numbers (" + size_why +
                      "), got " + describe(n));
    if (static_cast<int>(n.items.size()) != size)
      fail(n.loc, path + " has " + std::to_string(n.items.size()) + " entries (expected " +
                      std::to_string(size) + ": " + size_why + ")");
    Vec v(size);
    for (int i = 0; i < size; ++i) v(i) = number(n.items[i], path + "[" + std::to_string(i) + "]");
    return v;
  }

  // A size x size matrix: a scalar (times I), a diagonal list or a full list of rows;
  // symmetric and positive definite (spd) or semidefinite (psd).
  Mat matrix(const YNode* map, const std::string& key, const std::string& sec, int size,
             const std::string& size_why, Definite def, const Mat& fallback) const {
    const YNode* n = get(map, key);
    if (!n) return fallback;
    const std::string path = sec + "." + key;
    const char* need = def == Definite::spd ? "positive definite" : "positive semidefinite";
    const Range entry_range = def == Definite::spd ? Range::positive : Range::nonneg;
    const std::string shape = " (expected " + dims(size, size) + ": " + size_why + ")";
    if (n->is_scalar()) {
      double s = number(*n, path);
      if (!in_range(s, entry_range))
        fail(n->loc, path + " must be " + need + ": a scalar must be " + range_text(entry_range) +
                         " (got " + shorten(n->text) + ")");
      return Mat::Identity(size, size) * s;
    }
    if (!n->is_seq() || n->items.empty())
      fail(n->loc, path + ": expected a scalar, a diagonal list or a list of rows" + shape +
                       ", got " + (n->is_seq() ? "an empty list" : describe(*n)));
    const bool full = n->items[0].is_seq();
    const int count = static_cast<int>(n->items.size());
    if (!full) {
      if (count != size)
        fail(n->loc, path + " is a diagonal list of " + std::to_string(count) + " entries" + shape);
      Mat m = Mat::Zero(size, size);
      for (int i = 0; i < size; ++i) {
        const YNode& item = n->items[i];
        if (item.is_seq())
          fail(item.loc, path +
                             ": mixes numbers and rows (expected all numbers for a diagonal "
                             "or all rows for a full matrix)");
        const std::string p = path + "[" + std::to_string(i) + "]";
        m(i, i) = number(item, p);
        if (!in_range(m(i, i), entry_range))
          fail(item.loc, path + " must be " + need + ": diagonal entries must be " +
                             range_text(entry_range) + " (got " + shorten(item.text) + ")");
      }
      return m;
    }
    if (count != size) fail(n->loc, path + " has " + std::to_string(count) + " rows" + shape);
    Mat m(size, size);
    for (int i = 0; i < size; ++i) {
      const YNode& row = n->items[i];
      if (!row.is_seq())
        fail(row.loc, path +
                          ": mixes numbers and rows (expected all numbers for a diagonal "
                          "or all rows for a full matrix)");
      if (static_cast<int>(row.items.size()) != size)
        fail(row.loc, path + " row " + std::to_string(i + 1) + " has " +
                          std::to_string(row.items.size()) + " entries" + shape);
      for (int j = 0; j < size; ++j)
        m(i, j) =
            number(row.items[j], path + "[" + std::to_string(i) + "][" + std::to_string(j) + "]");
    }
    const double scale = m.cwiseAbs().maxCoeff();
    for (int i = 0; i < size; ++i)
      for (int j = i + 1; j < size; ++j)
        if (std::abs(m(i, j) - m(j, i)) > 1e-12 * scale)
          fail(n->items[j].items[i].loc,
               path + " must be symmetric: entry [" + std::to_string(j) + "][" + std::to_string(i) +
                   "] = " + fmt_double(m(j, i)) + " but [" + std::to_string(i) + "][" +
                   std::to_string(j) + "] = " + fmt_double(m(i, j)));
    Eigen::SelfAdjointEigenSolver<Mat> eig(m, Eigen::EigenvaluesOnly);
    const double lo = eig.eigenvalues().minCoeff();
    const double hi = eig.eigenvalues().cwiseAbs().maxCoeff();
    const bool ok =
        def == Definite::spd ? (lo > 0 && m.llt().info() == Eigen::Success) : lo >= -1e-13 * hi;
    if (!ok)
      fail(n->loc, path + " must be symmetric " + std::string(need) + " (smallest eigenvalue " +
                       fmt_double(lo) + ")");
    return m;
  }

 private:
  const SourceTexts& texts_;
  SourceLoc fallback_;
};

const char* game_label(ControllerType t) {
  return t == ControllerType::cgt ? "cgt" : t == ControllerType::lqr ? "lqr" : "ncgt";
}

Mat diag2(int n, double pos, double vel) {
  Vec d(2 * n);
  d << Vec::Constant(n, pos), Vec::Constant(n, vel);
  return d.asDiagonal();
}

Vec ref2(int n, double pos) {
  Vec v = Vec::Zero(2 * n);
  v.head(n).setConstant(pos);
  return v;
}

// The node written for `key`, else `alt`, else the section, else the fallback.
const YNode* first_of(std::initializer_list<const YNode*> nodes) {
  for (const YNode* n : nodes)
    if (n) return n;
  return nullptr;
}

// Whole multiple k >= 1 of `step` within the grid tolerance.
bool whole_multiple(double value, double step) {
  const double r = value / step;
  const double k = std::round(r);
  return k >= 1 && std::abs(r - k) <= kGridTol * r;
}

}  // namespace

Scenario convert_scenario(const YNode& root, const std::string& source_file,
                          const SourceTexts& texts) {
  Converter c(texts, root.loc);
  const KeySpec& schema = scenario_schema();
  if (!root.is_map())
    c.fail(root.loc, "expected a map of keys at the top level, got " + describe(root));
  c.check_keys(root, schema, "");
  Scenario s;
  s.source_file = source_file;
  const YNode* top = &root;

  // name, description
  const std::string stem = fs::path(source_file).stem().string();
  s.name = valid_name(stem) ? stem : "scenario";
  if (const YNode* n = top->find("name")) {
    if (n->is_null()) c.fail(n->loc, "name must not be empty (expected letters, digits, _ . -)");
    s.name = c.string(*n, "name");
    if (s.name.empty()) c.fail(n->loc, "name must not be empty (expected letters, digits, _ . -)");
    if (!valid_name(s.name))
      c.fail(n->loc, "name '" + shorten(s.name) +
                         "' is not a safe folder name (expected letters, digits and _ . - only, "
                         "no '..', at most 200 characters)");
  }
  if (const YNode* n = top->find("description")) s.description = c.string(*n, "description");

  // plant
  const YNode* plant = c.section(top, schema, "plant", "plant");
  const YNode* dof_node = Converter::get(plant, "dof");
  const int n = dof_node ? static_cast<int>(c.integer(*dof_node, "plant.dof", 1, 6)) : 1;
  const std::string nn = "plant.dof = " + std::to_string(n);
  const std::string n2 = "2 * plant.dof = " + std::to_string(2 * n);
  const Mat I = Mat::Identity(n, n);
  s.plant.M = c.matrix(plant, "M", "plant", n, nn, Definite::spd, 10.0 * I);
  s.plant.D = c.matrix(plant, "D", "plant", n, nn, Definite::psd, 25.0 * I);
  s.plant.K = c.matrix(plant, "K", "plant", n, nn, Definite::psd, Mat::Zero(n, n));

  // task
  const YNode* task = c.section(top, schema, "task", "task");
  s.task.z0 = c.vector(task, "z0", "task", 2 * n, n2, Vec::Zero(2 * n));
  s.task.ref_h = c.vector(task, "ref_h", "task", 2 * n, n2, ref2(n, 1.0));
  s.task.ref_r = c.vector(task, "ref_r", "task", 2 * n, n2, ref2(n, 0.5));
  // task.ref_h_schedule: the pairs here; their times against the step grid after `sim`.
  std::vector<const YNode*> ref_h_schedule_times;
  if (const YNode* sch = Converter::get(task, "ref_h_schedule")) {
    if (!sch->is_seq())
      c.fail(sch->loc,
             "task.ref_h_schedule: expected a list of [t, ref_h] pairs ([] for none), got " +
                 describe(*sch));
    c.schedule(*sch, "task.ref_h_schedule", "ref_h", Range::positive,
               [&](double t, const YNode& pair, const std::string& p) {
                 s.task.ref_h_schedule.emplace_back(
                     t, c.vector(pair.items[1], p + " ref_h", 2 * n, n2));
                 ref_h_schedule_times.push_back(&pair.items[0]);
               });
  }

  // weights
  const YNode* w = c.section(top, schema, "weights", "weights");
  s.weights.Qhh = c.matrix(w, "Qhh", "weights", 2 * n, n2, Definite::psd, diag2(n, 1, 1e-4));
  s.weights.Qhr = c.matrix(w, "Qhr", "weights", 2 * n, n2, Definite::psd, Mat::Zero(2 * n, 2 * n));
  s.weights.Qrh = c.matrix(w, "Qrh", "weights", 2 * n, n2, Definite::psd, Mat::Zero(2 * n, 2 * n));
  s.weights.Qrr = c.matrix(w, "Qrr", "weights", 2 * n, n2, Definite::psd, diag2(n, 1, 1e-4));
  s.weights.Rh = c.matrix(w, "Rh", "weights", n, nn, Definite::spd, 5e-4 * I);
  s.weights.Rr = c.matrix(w, "Rr", "weights", n, nn, Definite::spd, 5e-4 * I);
  s.weights.Rhr = c.matrix(w, "Rhr", "weights", n, nn, Definite::psd, Mat::Zero(n, n));
  s.weights.Rrh = c.matrix(w, "Rrh", "weights", n, nn, Definite::psd, Mat::Zero(n, n));

  // sim (before the controller and metrics, which refer to the duration)
  const YNode* sim = c.section(top, schema, "sim", "sim");
  s.sim.engine = c.choice(sim, "engine", "sim", "linear", {"linear", "mujoco"});
  s.sim.duration = c.number_or(sim, "duration", "sim", 10.0, Range::positive);
  s.sim.dt = c.number_or(sim, "dt", "sim", 0.001, Range::positive);
  {
    const YNode* dur_n = Converter::get(sim, "duration");
    const YNode* dt_n = Converter::get(sim, "dt");
    const YNode* at = first_of({dt_n, dur_n, sim});
    const SourceLoc loc = at ? at->loc : root.loc;
    const double steps = s.sim.duration / s.sim.dt;
    if (s.sim.dt > s.sim.duration)
      c.fail(loc, "sim.dt must not exceed sim.duration (got dt = " + fmt_double(s.sim.dt) +
                      " s, duration = " + fmt_double(s.sim.duration) + " s)");
    if (steps > kMaxSteps)
      c.fail(loc,
             "sim.duration / sim.dt is " + fmt_double(steps) + " steps (expected at most 1e8)");
    if (!whole_multiple(s.sim.duration, s.sim.dt))
      c.fail(first_of({dur_n, dt_n, sim}) ? first_of({dur_n, dt_n, sim})->loc : root.loc,
             "sim.duration must be a whole number of sim.dt steps (got duration / dt = " +
                 fmt_double(steps) + ")");
    s.sim.output_dt = s.sim.dt;
    if (const YNode* o = Converter::get(sim, "output_dt")) {
      const double v = c.number(*o, "sim.output_dt", Range::nonneg);
      if (v > 0) {
        if (!whole_multiple(v, s.sim.dt))
          c.fail(o->loc,
                 "sim.output_dt must be a positive whole multiple of sim.dt, or 0 for "
                 "sim.dt (got output_dt / dt = " +
                     fmt_double(v / s.sim.dt) + ")");
        if (!whole_multiple(s.sim.duration, v))
          c.fail(o->loc,
                 "sim.duration must be a whole number of sim.output_dt samples (got "
                 "duration / output_dt = " +
                     fmt_double(s.sim.duration / v) + ")");
        s.sim.output_dt = v;
      }
    }
  }
  s.sim.axis = c.choice(sim, "axis", "sim", "x", {"x", "y", "z"});
  s.sim.axes = c.task_axes(sim, n, s.sim.axis);
  if (n == 1) s.sim.axis = s.sim.axes[0];  // the two agree in 1 DOF
  const YNode* sensor = c.section(sim, *schema.child("sim"), "sensor", "sim.sensor");
  s.sim.sensor.noise_std = c.number_or(sensor, "noise_std", "sim.sensor", 0.0, Range::nonneg);
  s.sim.sensor.bias = c.number_or(sensor, "bias", "sim.sensor", 0.0, Range::any);
  s.sim.sensor.filter_tau = c.number_or(sensor, "filter_tau", "sim.sensor", 0.0, Range::nonneg);
  s.sim.sensor.deadband = c.number_or(sensor, "deadband", "sim.sensor", 0.0, Range::nonneg);
  s.sim.sensor.seed = c.seed(sensor, "sim.sensor", 2);

  // controller
  const KeySpec& cspec = *schema.child("controller");
  const YNode* ctl = c.section(top, schema, "controller", "controller");
  const std::string type =
      c.choice(ctl, "type", "controller", "cgt", {"cgt", "lqr", "ncgt", "switching"});
  s.controller.switching = type == "switching";
  if (!s.controller.switching)
    s.controller.type = type == "cgt"   ? ControllerType::cgt
                        : type == "lqr" ? ControllerType::lqr
                                        : ControllerType::ncgt;
  if (const YNode* a = Converter::get(ctl, "alpha")) {
    if (a->is_seq()) {
      if (a->items.empty())
        c.fail(a->loc, "controller.alpha: a schedule needs at least one [t, alpha] pair");
      c.schedule(*a, "controller.alpha", "alpha", Range::nonneg,
                 [&](double t, const YNode& pair, const std::string& p) {
                   s.controller.alpha_schedule.emplace_back(
                       t, c.number(pair.items[1], p + " alpha", Range::open01));
                 });
      // Held constant before the first point, and times are >= 0: alpha(0) is the first value.
      s.controller.alpha = s.controller.alpha_schedule.front().second;
    } else if (a->is_scalar()) {
      s.controller.alpha = c.number(*a, "controller.alpha", Range::open01);
    } else {
      c.fail(a->loc,
             "controller.alpha: expected a number in (0, 1) or a schedule [[t, alpha], "
             "...], got " +
                 describe(*a) +
                 (a->is_map() ? " (an arbitration law goes under controller.arbitration)" : ""));
    }
  }
  if (const YNode* arb = c.section(ctl, cspec, "arbitration", "controller.arbitration")) {
    ArbitrationSpec& A = s.controller.arbitration;
    A.enabled = true;
    const std::string sec = "controller.arbitration";
    A.law = c.choice(arb, "law", sec, "force", {"force"});
    A.gain = c.number_or(arb, "gain", sec, A.gain, Range::nonneg);
    A.alpha_min = c.number_or(arb, "alpha_min", sec, A.alpha_min, Range::open01);
    A.alpha_max = c.number_or(arb, "alpha_max", sec, A.alpha_max, Range::open01);
    A.rate_limit = c.number_or(arb, "rate_limit", sec, A.rate_limit, Range::positive, true);
    if (A.alpha_min > A.alpha_max) {
      const YNode* at =
          first_of({Converter::get(arb, "alpha_max"), Converter::get(arb, "alpha_min"), arb});
      c.fail(at->loc,
             sec + ".alpha_max must be >= alpha_min (got alpha_min = " + fmt_double(A.alpha_min) +
                 ", alpha_max = " + fmt_double(A.alpha_max) + ")");
    }
    if (!s.controller.alpha_schedule.empty())
      c.fail(arb->loc, sec +
                           " starts from a number controller.alpha (expected a number, not a "
                           "schedule, in controller.alpha)");
  }
  if (const YNode* sw = c.section(ctl, cspec, "switching", "controller.switching")) {
    SwitchingSpec& S = s.controller.switch_spec;
    const std::string sec = "controller.switching";
    S.human_leads = c.game_type(sw, "human_leads", sec, S.human_leads);
    S.robot_leads = c.game_type(sw, "robot_leads", sec, S.robot_leads);
    S.threshold = c.number_or(sw, "threshold", sec, S.threshold, Range::open01);
    S.hysteresis = c.number_or(sw, "hysteresis", sec, S.hysteresis, Range::nonneg);
    S.blend = c.number_or(sw, "blend", sec, S.blend, Range::nonneg);
    if (!(S.threshold - S.hysteresis > 0 && S.threshold + S.hysteresis < 1)) {
      const YNode* at =
          first_of({Converter::get(sw, "hysteresis"), Converter::get(sw, "threshold"), sw});
      c.fail(at->loc, sec +
                          ": threshold +- hysteresis must stay in (0, 1), else a role is never "
                          "reached (got threshold = " +
                          fmt_double(S.threshold) + ", hysteresis = " + fmt_double(S.hysteresis) +
                          ")");
    }
  }
  if (s.controller.switching &&
      s.controller.switch_spec.human_leads == s.controller.switch_spec.robot_leads) {
    const YNode* sw = Converter::get(ctl, "switching");
    const YNode* at =
        first_of({Converter::get(sw, "robot_leads"), Converter::get(sw, "human_leads"), sw,
                  Converter::get(ctl, "type")});
    c.fail(at->loc,
           "controller.switching: human_leads and robot_leads must differ with type: "
           "switching (both are " +
               std::string(game_label(s.controller.switch_spec.human_leads)) +
               "; nothing to switch)");
  }
  if (s.controller.switching) {
    // The controller active at t = 0 (interface.md: the human leads iff alpha >= threshold).
    double a0 = s.controller.alpha;
    if (s.controller.arbitration.enabled)
      a0 = std::clamp(a0, s.controller.arbitration.alpha_min, s.controller.arbitration.alpha_max);
    s.controller.type = a0 >= s.controller.switch_spec.threshold
                            ? s.controller.switch_spec.human_leads
                            : s.controller.switch_spec.robot_leads;
  }

  // human
  const KeySpec& hspec = *schema.child("human");
  const YNode* hum = c.section(top, schema, "human", "human");
  HumanSpec& H = s.human;
  H.model = c.choice(hum, "model", "human", "ideal", {"ideal", "ioc"});
  const YNode* fit_n = Converter::get(hum, "fit");
  if (fit_n) {
    const std::string fit = c.string(*fit_n, "human.fit");
    if (!fit.empty()) {
      // Relative to the file the path was written in; a --set value is relative to the
      // working directory.
      fs::path p(fit);
      if (p.is_relative() && fit_n->loc.from_file())
        p = fs::path(fit_n->loc.file).parent_path() / p;
      std::error_code ec;
      fs::path abs = fs::absolute(p, ec);
      H.fit = (ec ? p : abs).lexically_normal().string();
    }
  }
  if (H.model == "ioc") {
    if (H.fit.empty()) {
      const YNode* at = first_of({fit_n, Converter::get(hum, "model")});
      c.fail(at->loc,
             "human.model: ioc needs human.fit (expected the path of a fit file written "
             "by `phrisim ioc`)");
    }
    std::error_code ec;
    if (!fs::is_regular_file(H.fit, ec))
      c.fail(fit_n->loc, "human.fit: no such file '" + shorten(fit_n->text) + "' (resolved to " +
                             H.fit + "; expected a fit file written by `phrisim ioc`)");
  }
  const YNode* noise = c.section(hum, hspec, "noise", "human.noise");
  H.noise.std = c.number_or(noise, "std", "human.noise", 0.0, Range::nonneg);
  H.noise.kind = c.choice(noise, "kind", "human.noise", "white", {"white", "ou"}) == "ou"
                     ? NoiseSpec::Kind::ou
                     : NoiseSpec::Kind::white;
  H.noise.tau = c.number_or(noise, "tau", "human.noise", 0.1, Range::positive);
  H.noise.seed = c.seed(noise, "human.noise", 1);
  H.delay = c.number_or(hum, "delay", "human", 0.0, Range::nonneg);
  H.lag = c.number_or(hum, "lag", "human", 0.0, Range::nonneg);
  H.saturation = c.number_or(hum, "saturation", "human", kInf, Range::positive, true);
  H.rate_limit = c.number_or(hum, "rate_limit", "human", kInf, Range::positive, true);
  if (const YNode* b = c.section(hum, hspec, "belief", "human.belief")) {
    if (Converter::get(b, "type"))
      H.belief.type = c.game_type(b, "type", "human.belief", ControllerType::cgt);
    if (const YNode* a = Converter::get(b, "alpha"))
      H.belief.alpha = c.number(*a, "human.belief.alpha", Range::open01);
  }

  // metrics
  const YNode* met = c.section(top, schema, "metrics", "metrics");
  if (const YNode* win = Converter::get(met, "windows")) {
    if (!win->is_seq() || win->items.empty())
      c.fail(win->loc,
             "metrics.windows: expected a non-empty list of times in (0, sim.duration], "
             "got " +
                 (win->is_seq() ? std::string("an empty list") : describe(*win)));
    for (size_t i = 0; i < win->items.size(); ++i) {
      const YNode& item = win->items[i];
      const std::string p = "metrics.windows[" + std::to_string(i) + "]";
      const double T = c.number(item, p);
      if (!(T > 0 && T <= s.sim.duration))
        c.fail(item.loc, p + " must be in (0, sim.duration] = (0, " + fmt_double(s.sim.duration) +
                             "] (got " + shorten(item.text) + ")");
      if (!s.metrics.windows.empty() && !(T > s.metrics.windows.back()))
        c.fail(item.loc, p + ": windows must increase strictly (got " + fmt_double(T) + " after " +
                             fmt_double(s.metrics.windows.back()) + ")");
      s.metrics.windows.push_back(T);
    }
  } else {
    s.metrics.windows = {s.sim.duration};
  }

  // task.ref_h_schedule against the step grid: each entry takes effect at its own step, after
  // t = 0 (that target is task.ref_h) and before the last sample (whose efforts are never
  // applied: a change there would alter nothing but that row).
  {
    const long steps = std::lround(s.sim.duration / s.sim.dt);
    long prev_k = 0;
    for (size_t i = 0; i < ref_h_schedule_times.size(); ++i) {
      const YNode& tn = *ref_h_schedule_times[i];
      const std::string p = "task.ref_h_schedule[" + std::to_string(i) + "]";
      const double t = s.task.ref_h_schedule[i].first;
      const long k = ref_h_schedule_step(t, s.sim.dt);
      if (k < 1)
        c.fail(tn.loc, p + " time " + fmt_double(t) +
                           " takes effect at t = 0 (the first step at or after it; expected at "
                           "least sim.dt = " +
                           fmt_double(s.sim.dt) + ", a target from t = 0 is task.ref_h)");
      if (k >= steps)
        c.fail(tn.loc, p + " time must be at most sim.duration - sim.dt = " +
                           fmt_double(s.sim.duration - s.sim.dt) + " (got " + shorten(tn.text) +
                           "; the first step at or after it is the last sample)");
      if (i > 0 && k == prev_k)
        c.fail(tn.loc, p + " takes effect at the same step as entry " + std::to_string(i - 1) +
                           " (t = " + fmt_double(static_cast<double>(k) * s.sim.dt) +
                           "; expected entries at least sim.dt = " + fmt_double(s.sim.dt) +
                           " apart, the first step at or after t)");
      prev_k = k;
    }
  }

  // video
  const YNode* vid = c.section(top, schema, "video", "video");
  VideoSpec& V = s.video;
  V.enabled = c.boolean(vid, "enabled", "video", false);
  for (auto [key, field] :
       {std::pair<const char*, int*>{"width", &V.width}, {"height", &V.height}}) {
    if (const YNode* d = Converter::get(vid, key)) {
      *field = static_cast<int>(c.integer(*d, std::string("video.") + key, 16, 8192));
      if (*field % 2 != 0)
        c.fail(d->loc, std::string("video.") + key + " must be even (got " + d->text +
                           "; H.264 in yuv420p needs even sizes)");
    }
  }
  if (const YNode* f = Converter::get(vid, "fps")) {
    V.fps = c.number(*f, "video.fps", Range::positive);
    if (V.fps > 1000) c.fail(f->loc, "video.fps must be in (0, 1000] (got " + f->text + ")");
  }
  V.camera =
      c.choice(vid, "camera", "video", "side", {"side", "top", "front", "ee", "track", "free"});
  V.backend = c.choice(vid, "backend", "video", "osmesa", {"osmesa", "egl"});
  V.quality = c.choice(vid, "quality", "video", "default", {"default", "fast", "high"});
  if (const YNode* f = Converter::get(vid, "force_scale"))
    V.force_scale = c.number(*f, "video.force_scale", Range::positive);
  return s;
}

}  // namespace phrisim::scenario_detail
