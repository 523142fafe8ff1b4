#include "scenario/convert.h"

#include <cstdio>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <initializer_list>

#include "common/numfmt.h"
#include "scenario/fields.h"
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

std::string shorten(const std::string& s) {
  // Control characters (a NUL would cut the message short) shown as \xNN.
  std::string out;
  for (size_t i = 0; i < s.size() && out.size() < 40; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += s[i];
    }
  }
  return out.size() < 40 || s.size() <= 40 ? out : out.substr(0, 37) + "...";
}

namespace {

namespace fs = std::filesystem;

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

// The node at `path` ("a.b[2][0]") below `from`, or the deepest node written on the way there
// (`complete` false).
const YNode* walk(const YNode* from, const std::string& path, bool& complete) {
  complete = true;
  const YNode* n = from;
  size_t i = 0;
  while (i < path.size()) {
    const YNode* next = nullptr;
    if (path[i] == '[') {
      const size_t j = std::min(path.find(']', i), path.size());
      size_t index = 0;
      std::from_chars(path.data() + i + 1, path.data() + j, index);
      if (n->is_seq() && index < n->items.size()) next = &n->items[index];
      i = j + 1;
    } else {
      if (path[i] == '.') ++i;
      const size_t j = std::min(path.find_first_of(".[", i), path.size());
      next = n->is_map() ? n->find(path.substr(i, j - i)) : nullptr;
      i = j;
    }
    if (!next) {
      complete = false;
      return n;
    }
    n = next;
  }
  return n;
}

std::string join_path(const std::string& section, const std::string& key) {
  if (section.empty() || key.empty()) return section + key;
  return key[0] == '[' ? section + key : section + "." + key;
}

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
      if (!spec.child(e.key) || spec.child(e.key)->loader_only)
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

  uint64_t seed(const YNode* map, const std::string& key, const std::string& sec,
                uint64_t def) const {
    const YNode* n = get(map, key);
    if (!n) return def;
    const std::string path = sec + "." + key;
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

  // A list of size.rows distinct names out of `names`.
  std::vector<std::string> name_list(const YNode& n, const std::string& path,
                                     std::initializer_list<const char*> names, const Size& size,
                                     const std::string& item_name) const {
    const std::string want = "a list of " + std::to_string(size.rows) + " distinct names of " +
                             join(names) + " (" + size.why + ")";
    if (!n.is_seq()) fail(n.loc, path + ": expected " + want + ", got " + describe(n));
    if (static_cast<int>(n.items.size()) != size.rows)
      fail(n.loc,
           path + " has " + std::to_string(n.items.size()) + " entries (expected " + want + ")");
    std::vector<std::string> out;
    for (const YNode& item : n.items) {
      const std::string name = item.is_scalar() ? item.text : std::string();
      if (std::find(names.begin(), names.end(), name) == names.end())
        fail(item.loc, path + ": unknown " + item_name + " " +
                           (item.is_scalar() ? "'" + shorten(name) + "'" : describe(item)) +
                           " (expected one of: " + join(names) + ")");
      if (std::find(out.begin(), out.end(), name) != out.end())
        fail(item.loc,
             path + ": " + item_name + " '" + name + "' appears twice (expected " + want + ")");
      out.push_back(name);
    }
    return out;
  }

  ControllerType game_type(const YNode* map, const std::string& key, const std::string& sec,
                           ControllerType def) const {
    const std::string t = choice(map, key, sec, to_string(def), {"cgt", "lqr", "ncgt"});
    return *controller_type_from_string(t);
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
    return matrix(n, sec + "." + key, size, size_why, def);
  }
  Mat matrix(const YNode* n, const std::string& path, int size, const std::string& size_why,
             Definite def) const {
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

Mat default_matrix(const Size& size, double pos, double vel) {
  const int n = size.rows / size.per_dof;
  if (size.per_dof == 1) return Mat::Identity(n, n) * pos;
  Vec d(2 * n);
  d << Vec::Constant(n, pos), Vec::Constant(n, vel);
  return d.asDiagonal();
}

Vec default_vector(const Size& size, double pos) {
  Vec v = Vec::Zero(size.rows);
  v.head(size.rows / size.per_dof).setConstant(pos);
  return v;
}

// The loader: reads each key of the field table from the provenance tree, with the checks of
// Converter, and runs the table's constraints where they stand.
class LoadVisitor final : public FieldVisitor, public CheckContext {
 public:
  LoadVisitor(const Converter& c, const YNode& root)
      : c_(c), root_(root), spec_(&scenario_schema()), map_(&root) {}

  void section(const char* key, const Doc&, const std::function<void()>& body) override {
    enter(key, body);
  }
  void optional_section(const char* key, bool& on, const Doc&,
                        const std::function<void()>& body) override {
    on = get(key) != nullptr;
    if (on) enter(key, body);
  }
  void loader_key(const char*, const char*, const Doc&) override {}

  void number(const char* key, double& x, Range r, Inf inf, const Doc&) override {
    x = c_.number_or(map_, key, path_, x, r, inf == Inf::allowed);
  }
  void optional_number(const char* key, std::optional<double>& x, Range r, const Doc&) override {
    if (const YNode* n = get(key)) x = c_.number(*n, key_path(key), r);
  }
  void integer(const char* key, int& x, int lo, int hi, const Doc&) override {
    if (const YNode* n = get(key)) x = static_cast<int>(c_.integer(*n, key_path(key), lo, hi));
  }
  void seed(const char* key, uint64_t& x, const Doc&) override { x = c_.seed(map_, key, path_, x); }
  void boolean(const char* key, bool& x, const Doc&) override {
    x = c_.boolean(map_, key, path_, x);
  }
  void text(const char* key, std::string& x, const Doc&) override {
    if (const YNode* n = get(key)) x = c_.string(*n, key_path(key));
  }
  void path(const char* key, std::string& x, const Doc&) override;
  void choice(const char* key, std::string& x, std::initializer_list<const char*> values,
              const Doc&) override {
    x = c_.choice(map_, key, path_, x, values);
  }
  void game(const char* key, ControllerType& x, const Doc&) override {
    x = c_.game_type(map_, key, path_, x);
  }
  void optional_game(const char* key, std::optional<ControllerType>& x, const Doc&) override {
    if (get(key)) x = c_.game_type(map_, key, path_, ControllerType::cgt);
  }
  void matrix(const char* key, Mat& m, const Size& size, Definite d, double pos, double vel,
              const Doc&) override {
    m = c_.matrix(map_, key, path_, size.rows, size.why, d, default_matrix(size, pos, vel));
  }
  void state_vector(const char* key, Vec& v, const Size& size, double pos, const Doc&) override {
    v = c_.vector(map_, key, path_, size.rows, size.why, default_vector(size, pos));
  }
  void reference(const char* key, Vec& v, std::optional<RefTrajectory>& traj, const Size& size,
                 double pos, const Doc&) override;
  void matrix_schedule(const char* key, std::vector<std::pair<double, Mat>>& x, const Size& size,
                       Definite d, const char* value_name, Range times, const Doc&) override {
    const YNode* sch = get(key);
    if (!sch) return;
    const std::string p = key_path(key);
    if (!sch->is_seq())
      c_.fail(sch->loc, p + ": expected a list of [t, " + std::string(value_name) +
                            "] pairs ([] for none), got " + describe(*sch));
    x.clear();
    c_.schedule(
        *sch, p, value_name, times, [&](double t, const YNode& pair, const std::string& entry) {
          x.emplace_back(
              t, c_.matrix(&pair.items[1], entry + " " + value_name, size.rows, size.why, d));
        });
  }
  void vector_schedule(const char* key, std::vector<std::pair<double, Vec>>& x, const Size& size,
                       const char* value_name, Range times, const Doc&) override;
  void number_or_schedule(const char* key, double& x,
                          std::vector<std::pair<double, double>>& schedule, Range values,
                          Range times, const char* map_hint, const Doc&) override;
  void number_list(const char* key, std::vector<double>& x, const char* what, const Doc&) override;
  void number_rows(const char* key, std::vector<double>& x, const char* what, const Doc&) override;
  void name_list(const char* key, std::vector<std::string>& x,
                 std::initializer_list<const char*> names, const Size& size, const char* item,
                 const Doc&) override {
    if (const YNode* n = get(key)) x = c_.name_list(*n, key_path(key), names, size, item);
  }
  void check(const std::function<void(const CheckContext&)>& fn) override { fn(*this); }

  // CheckContext
  const YNode* node(const char* key) const override { return get(key); }
  const YNode* section_node() const override { return map_; }
  const YNode* root_node() const override { return &root_; }
  const YNode* node_at(std::initializer_list<const char*> keys) const override {
    const YNode* n = &root_;
    for (const char* k : keys) {
      n = n->is_map() ? n->find(k) : nullptr;
      if (!n) return nullptr;
    }
    return n;
  }
  [[noreturn]] void fail(const YNode* at, const std::string& what) const override {
    const YNode* where = at ? at : map_ ? map_ : &root_;
    c_.fail(where->loc, what);
  }

 private:
  const YNode* get(const char* key) const { return Converter::get(map_, key); }
  std::string key_path(const char* key) const { return path_.empty() ? key : path_ + "." + key; }
  // Visits the section `key` (absent: its defaults, with no node).
  void enter(const char* key, const std::function<void()>& body) {
    const KeySpec* spec = spec_;
    const YNode* map = map_;
    const std::string outer = path_;
    const std::string inner = key_path(key);
    map_ = c_.section(map_, *spec_, key, inner);
    spec_ = spec_->child(key);
    path_ = inner;
    body();
    spec_ = spec;
    map_ = map;
    path_ = outer;
  }

  const Converter& c_;
  const YNode& root_;
  const KeySpec* spec_;
  const YNode* map_;
  std::string path_;
};

void LoadVisitor::path(const char* key, std::string& x, const Doc&) {
  const YNode* n = get(key);
  if (!n) return;
  const std::string text = c_.string(*n, key_path(key));
  if (text.empty()) return;
  // Relative to the file the path was written in; a --set value is relative to the working
  // directory.
  fs::path p(text);
  if (p.is_relative() && n->loc.from_file()) p = fs::path(n->loc.file).parent_path() / p;
  std::error_code ec;
  fs::path abs = fs::absolute(p, ec);
  x = (ec ? p : abs).lexically_normal().string();
}

void LoadVisitor::reference(const char* key, Vec& v, std::optional<RefTrajectory>& traj,
                            const Size& size, double pos, const Doc&) {
  const YNode* n = get(key);
  traj.reset();
  if (!n || !n->is_map()) {
    v = c_.vector(map_, key, path_, size.rows, size.why, default_vector(size, pos));
    return;
  }
  const std::string p = key_path(key);
  const int dof = size.rows / size.per_dof;
  const std::string dof_why = "plant.dof = " + std::to_string(dof);
  const YNode* kind_node = n->find("kind");
  if (!kind_node)
    c_.fail(n->loc, p + ": a trajectory needs `kind: sine | multisine | min_jerk | table`");
  const std::string kind = c_.string(*kind_node, p + ".kind");
  RefTrajectory r;
  std::vector<const char*> keys;
  if (kind == "sine") {
    r.kind = RefTrajectory::Kind::sine;
    keys = {"kind", "amplitude", "frequency", "phase", "offset"};
  } else if (kind == "multisine") {
    r.kind = RefTrajectory::Kind::multisine;
    keys = {"kind", "terms"};
  } else if (kind == "min_jerk") {
    r.kind = RefTrajectory::Kind::min_jerk;
    keys = {"kind", "from", "to", "t0", "duration"};
  } else if (kind == "table") {
    r.kind = RefTrajectory::Kind::table;
    keys = {"kind", "file"};
  } else {
    c_.fail(kind_node->loc,
            p + ".kind: expected sine, multisine, min_jerk or table, got '" + kind + "'");
  }
  auto check_map_keys = [&](const YNode& m, const std::vector<const char*>& allowed,
                            const std::string& where) {
    for (const MapEntry& e : m.entries) {
      bool ok = false;
      std::string list;
      for (const char* a : allowed) {
        ok = ok || e.key == a;
        list += (list.empty() ? "" : ", ") + std::string(a);
      }
      if (!ok)
        c_.fail(e.key_loc,
                "unknown key '" + e.key + "' in " + where + " (expected one of: " + list + ")");
    }
  };
  check_map_keys(*n, keys, p + " (kind " + kind + ")");
  // A parameter: a scalar (the same for every coordinate) or a list of `dof` numbers.
  auto param = [&](const YNode& m, const char* k, const std::string& where, Range range,
                   std::optional<double> def) -> Vec {
    const YNode* x = m.find(k);
    const std::string path = where + "." + k;
    if (!x) {
      if (!def) c_.fail(m.loc, where + ": `" + k + "` is required");
      return Vec::Constant(dof, *def);
    }
    Vec out =
        x->is_seq() ? c_.vector(*x, path, dof, dof_why) : Vec::Constant(dof, c_.number(*x, path));
    for (int i = 0; i < dof; ++i)
      if (!in_range(out(i), range))
        c_.fail(x->is_seq() ? x->items[i].loc : x->loc,
                path + " must be " + range_text(range) + " (got " + fmt_double(out(i)) + ")");
    return out;
  };
  switch (r.kind) {
    case RefTrajectory::Kind::sine:
      r.amplitude = param(*n, "amplitude", p, Range::any, std::nullopt);
      r.frequency = param(*n, "frequency", p, Range::nonneg, std::nullopt);
      r.phase = param(*n, "phase", p, Range::any, 0.0);
      r.offset = param(*n, "offset", p, Range::any, 0.0);
      break;
    case RefTrajectory::Kind::multisine: {
      const YNode* terms = n->find("terms");
      if (!terms || !terms->is_seq() || terms->items.empty())
        c_.fail(terms ? terms->loc : n->loc,
                p + ".terms: expected a non-empty list of {amplitude, period, phase}");
      for (size_t i = 0; i < terms->items.size(); ++i) {
        const YNode& t = terms->items[i];
        const std::string w = p + ".terms[" + std::to_string(i) + "]";
        if (!t.is_map())
          c_.fail(t.loc, w + ": expected {amplitude, period, phase}, got " + describe(t));
        check_map_keys(t, {"amplitude", "period", "phase"}, w);
        r.terms.push_back({param(t, "amplitude", w, Range::any, std::nullopt),
                           param(t, "period", w, Range::positive, std::nullopt),
                           param(t, "phase", w, Range::any, 0.0)});
      }
      break;
    }
    case RefTrajectory::Kind::min_jerk: {
      r.from = param(*n, "from", p, Range::any, std::nullopt);
      r.to = param(*n, "to", p, Range::any, std::nullopt);
      r.t0 = param(*n, "t0", p, Range::nonneg, 0.0)(0);
      r.duration = param(*n, "duration", p, Range::positive, std::nullopt)(0);
      for (const char* k : {"t0", "duration"})
        if (const YNode* x = n->find(k); x && !x->is_scalar())
          c_.fail(x->loc, p + "." + k + ": expected a number, got " + describe(*x));
      break;
    }
    case RefTrajectory::Kind::table: {
      const YNode* f = n->find("file");
      if (!f) c_.fail(n->loc, p + ": `file` is required");
      const std::string text = c_.string(*f, p + ".file");
      fs::path fp(text);
      if (fp.is_relative() && f->loc.from_file()) fp = fs::path(f->loc.file).parent_path() / fp;
      std::error_code ec;
      const fs::path abs = fs::absolute(fp, ec);
      r = read_ref_table((ec ? fp : abs).lexically_normal().string(), dof);
      break;
    }
  }
  v = ref_state(r, 0.0);
  traj = std::move(r);
}

void LoadVisitor::vector_schedule(const char* key, std::vector<std::pair<double, Vec>>& x,
                                  const Size& size, const char* value_name, Range times,
                                  const Doc&) {
  const YNode* sch = get(key);
  if (!sch) return;
  const std::string p = key_path(key), value = value_name;
  if (!sch->is_seq())
    c_.fail(sch->loc, p + ": expected a list of [t, " + value + "] pairs ([] for none), got " +
                          describe(*sch));
  c_.schedule(
      *sch, p, value_name, times, [&](double t, const YNode& pair, const std::string& entry) {
        x.emplace_back(t, c_.vector(pair.items[1], entry + " " + value, size.rows, size.why));
      });
}

void LoadVisitor::number_or_schedule(const char* key, double& x,
                                     std::vector<std::pair<double, double>>& schedule, Range values,
                                     Range times, const char* map_hint, const Doc&) {
  const YNode* a = get(key);
  if (!a) return;
  const std::string p = key_path(key);
  if (a->is_seq()) {
    if (a->items.empty())
      c_.fail(a->loc, p + ": a schedule needs at least one [t, " + key + "] pair");
    c_.schedule(*a, p, key, times, [&](double t, const YNode& pair, const std::string& entry) {
      schedule.emplace_back(t, c_.number(pair.items[1], entry + " " + key, values));
    });
    // Held constant before the first point, and times are >= 0: the value at 0 is the first.
    x = schedule.front().second;
  } else if (a->is_scalar()) {
    x = c_.number(*a, p, values);
  } else {
    c_.fail(a->loc, p + ": expected a number " + range_text(values) + " or a schedule [[t, " + key +
                        "], ...], got " + describe(*a) + (a->is_map() ? map_hint : ""));
  }
}

void LoadVisitor::number_list(const char* key, std::vector<double>& x, const char* what,
                              const Doc&) {
  const YNode* list = get(key);
  if (!list) return;
  const std::string p = key_path(key);
  if (!list->is_seq() || list->items.empty())
    c_.fail(list->loc, p + ": expected a non-empty list of " + what + ", got " +
                           (list->is_seq() ? std::string("an empty list") : describe(*list)));
  x.clear();
  for (size_t i = 0; i < list->items.size(); ++i)
    x.push_back(c_.number(list->items[i], p + "[" + std::to_string(i) + "]"));
}

void LoadVisitor::number_rows(const char* key, std::vector<double>& x, const char* what,
                              const Doc& doc) {
  const YNode* list = get(key);
  if (!list || !list->is_seq() || list->items.empty() || !list->items[0].is_seq())
    return number_list(key, x, what, doc);  // flat (or an error in number_list's words)
  const std::string p = key_path(key);
  x.clear();
  const size_t cols = list->items[0].items.size();
  for (size_t i = 0; i < list->items.size(); ++i) {
    const YNode& row = list->items[i];
    const std::string pi = p + "[" + std::to_string(i) + "]";
    if (!row.is_seq() || row.items.size() != cols || cols == 0)
      c_.fail(row.loc, pi + ": expected a row of " + std::to_string(cols) +
                           " numbers like the first (rows [[...], ...] of " + what + "), got " +
                           describe(row));
    for (size_t j = 0; j < cols; ++j)
      x.push_back(c_.number(row.items[j], pi + "[" + std::to_string(j) + "]"));
  }
}

}  // namespace

void CheckContext::report(const std::string& section, const Problems& problems) const {
  if (problems.empty()) return;
  const Problem& p = problems.front();
  const std::string what = problem_text(section, p);
  bool complete = false;
  const YNode* at = walk(root_node(), join_path(section, p.key), complete);
  for (const std::string& other : p.or_keys) {
    if (complete) break;
    const YNode* n = walk(root_node(), join_path(section, other), complete);
    if (complete) at = n;
  }
  fail(at, what);
}

Scenario convert_scenario(const YNode& root, const std::string& source_file,
                          const SourceTexts& texts) {
  Converter c(texts, root.loc);
  if (!root.is_map())
    c.fail(root.loc, "expected a map of keys at the top level, got " + describe(root));
  c.check_keys(root, scenario_schema(), "");
  Scenario s;
  s.source_file = source_file;
  const std::string stem = fs::path(source_file).stem().string();
  s.name = valid_name(stem) ? stem : "scenario";
  LoadVisitor loader(c, root);
  visit_scenario(loader, s);
  return s;
}

}  // namespace phrisim::scenario_detail
