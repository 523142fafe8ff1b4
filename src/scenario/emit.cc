// The typed Scenario back to YAML (every key, numbers in shortest round-trip form), and a
// bitwise comparison of two scenarios: two visitors of the field table (fields.cc).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "common/numfmt.h"
#include "scenario/fields.h"
#include "scenario/loader.h"

namespace phrisim {

namespace {

using namespace scenario_detail;

std::string num(double x) { return yaml_number(x); }

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

std::string vec(const Vec& v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v(i));
  return s + "]";
}

std::string mat(const Mat& m) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    s += i ? ", [" : "[";
    for (Eigen::Index j = 0; j < m.cols(); ++j) s += (j ? ", " : "") + num(m(i, j));
    s += "]";
  }
  return s + "]";
}

template <class T, class Text>
std::string list(const std::vector<T>& xs, Text text) {
  std::string s = "[";
  for (size_t i = 0; i < xs.size(); ++i) s += (i ? ", " : "") + text(xs[i]);
  return s + "]";
}

// [[t, value], ...]
template <class T, class Text>
std::string schedule(const std::vector<std::pair<double, T>>& xs, Text text) {
  return list(xs, [&](const auto& p) { return "[" + num(p.first) + ", " + text(p.second) + "]"; });
}

// A moving reference in flow style, every parameter as a list of n.
std::string trajectory(const RefTrajectory& r) {
  std::string s = std::string("{kind: ") + to_string(r.kind);
  switch (r.kind) {
    case RefTrajectory::Kind::sine:
      s += ", amplitude: " + vec(r.amplitude) + ", frequency: " + vec(r.frequency) +
           ", phase: " + vec(r.phase) + ", offset: " + vec(r.offset);
      break;
    case RefTrajectory::Kind::multisine:
      s += ", terms: " + list(r.terms, [](const RefTrajectory::Term& t) {
             return "{amplitude: " + vec(t.amplitude) + ", period: " + vec(t.period) +
                    ", phase: " + vec(t.phase) + "}";
           });
      break;
    case RefTrajectory::Kind::min_jerk:
      s += ", from: " + vec(r.from) + ", to: " + vec(r.to) + ", t0: " + num(r.t0) +
           ", duration: " + num(r.duration);
      break;
    case RefTrajectory::Kind::table:
      s += ", file: " + quoted(r.file);
      break;
  }
  return s + "}";
}

// Writes every key: top-level keys and sections' keys one per line, nested sections in flow
// style ({a: 1, b: 2}).
class EmitVisitor final : public FieldVisitor {
 public:
  std::string yaml;

  void section(const char* key, const Doc&, const std::function<void()>& body) override {
    if (depth_ == 0) {
      yaml += std::string(key) + ":\n";
      depth_ = 1;
      body();
      depth_ = 0;
      return;
    }
    if (depth_ == 2) {  // a section inside a flow section: a nested flow map
      std::vector<std::string> outer = std::move(flow_);
      flow_.clear();
      body();
      std::string items;
      for (const std::string& f : flow_) items += (items.empty() ? "" : ", ") + f;
      flow_ = std::move(outer);
      flow_.push_back(std::string(key) + ": {" + items + "}");
      return;
    }
    flow_.clear();
    depth_ = 2;
    body();
    depth_ = 1;
    std::string items;
    for (const std::string& f : flow_) items += (items.empty() ? "" : ", ") + f;
    yaml += "  " + std::string(key) + ": {" + items + "}\n";
  }
  void optional_section(const char* key, bool& on, const Doc& d,
                        const std::function<void()>& body) override {
    if (on) section(key, d, body);
  }
  void loader_key(const char*, const char*, const Doc&) override {}
  void number(const char* k, double& x, Range, Inf, const Doc&) override { put(k, num(x)); }
  void optional_number(const char* k, std::optional<double>& x, Range, const Doc&) override {
    if (x) put(k, num(*x));
  }
  void integer(const char* k, int& x, int, int, const Doc&) override { put(k, std::to_string(x)); }
  void seed(const char* k, uint64_t& x, const Doc&) override { put(k, std::to_string(x)); }
  void boolean(const char* k, bool& x, const Doc&) override { put(k, x ? "true" : "false"); }
  void text(const char* k, std::string& x, const Doc&) override { put(k, quoted(x)); }
  void path(const char* k, std::string& x, const Doc&) override { put(k, quoted(x)); }
  void choice(const char* k, std::string& x, std::initializer_list<const char*>,
              const Doc&) override {
    put(k, x);
  }
  void game(const char* k, ControllerType& x, const Doc&) override { put(k, to_string(x)); }
  void optional_game(const char* k, std::optional<ControllerType>& x, const Doc&) override {
    if (x) put(k, to_string(*x));
  }
  void matrix(const char* k, Mat& m, const Size&, Definite, double, double, const Doc&) override {
    put(k, mat(m));
  }
  void state_vector(const char* k, Vec& v, const Size&, double, const Doc&) override {
    put(k, vec(v));
  }
  void reference(const char* k, Vec& v, std::optional<RefTrajectory>& traj, const Size&, double,
                 const Doc&) override {
    put(k, traj ? trajectory(*traj) : vec(v));
  }
  void matrix_schedule(const char* k, std::vector<std::pair<double, Mat>>& x, const Size&, Definite,
                       const char*, Range, const Doc&) override {
    if (!x.empty()) put(k, schedule(x, mat));  // written only when given
  }
  void vector_schedule(const char* k, std::vector<std::pair<double, Vec>>& x, const Size&,
                       const char*, Range, const Doc&) override {
    if (!x.empty()) put(k, schedule(x, vec));  // written only when given
  }
  void number_or_schedule(const char* k, double& x, std::vector<std::pair<double, double>>& sch,
                          Range, Range, const char*, const Doc&) override {
    put(k, sch.empty() ? num(x) : schedule(sch, num));
  }
  void number_list(const char* k, std::vector<double>& x, const char*, const Doc&) override {
    put(k, list(x, num));
  }
  // An empty matrix is a default computed when the run is built (not written).
  void number_rows(const char* k, std::vector<double>& x, const char* w, const Doc& d) override {
    if (!x.empty()) number_list(k, x, w, d);
  }
  void quiet_number_or_schedule(const char* k, double& x,
                                std::vector<std::pair<double, double>>& sch, double default_value,
                                Range, Range, const Doc&) override {
    if (!sch.empty() || x != default_value) put(k, sch.empty() ? num(x) : schedule(sch, num));
  }
  void quiet_boolean(const char* k, bool& x, const Doc&) override {
    if (x) put(k, "true");
  }
  void quiet_choice(const char* k, std::string& x, std::initializer_list<const char*>,
                    const char* default_value, const Doc&) override {
    if (x != default_value) put(k, x);
  }
  void name_list(const char* k, std::vector<std::string>& x, std::initializer_list<const char*>,
                 const Size&, const char*, const Doc&) override {
    put(k, list(x, [](const std::string& a) { return a; }));
  }

 private:
  void put(const char* key, const std::string& value) {
    if (depth_ == 2)
      flow_.push_back(std::string(key) + ": " + value);
    else
      yaml += std::string(depth_ == 1 ? "  " : "") + key + ": " + value + "\n";
  }
  int depth_ = 0;
  std::vector<std::string> flow_;
};

template <class T>
std::string bytes_of(const T& x) {
  return std::string(reinterpret_cast<const char*>(&x), sizeof x);
}
std::string bytes_of(const Mat& m) {
  return bytes_of(m.rows()) + bytes_of(m.cols()) +
         std::string(reinterpret_cast<const char*>(m.data()), sizeof(double) * m.size());
}
std::string bytes_of(const Vec& v) { return bytes_of(Mat(v)); }
// A moving reference: its kind, every parameter and the table's numbers.
std::string bytes_of_traj(const RefTrajectory& r) {
  std::string b = "traj" + bytes_of(r.kind) + bytes_of(r.amplitude) + bytes_of(r.frequency) +
                  bytes_of(r.phase) + bytes_of(r.offset) + bytes_of(r.terms.size());
  for (const RefTrajectory::Term& t : r.terms)
    b += bytes_of(t.amplitude) + bytes_of(t.period) + bytes_of(t.phase);
  b += bytes_of(r.from) + bytes_of(r.to) + bytes_of(r.t0) + bytes_of(r.duration) + r.file + '\0';
  b += bytes_of(r.t.size());
  for (double x : r.t) b += bytes_of(x);
  return b + bytes_of(r.values);
}

// Every typed value by its key path, as bytes (doubles bitwise): two scenarios differ exactly
// in the keys whose bytes differ. Optional sections and empty schedules are visited too.
class CollectVisitor final : public FieldVisitor {
 public:
  std::vector<std::pair<std::string, std::string>> values;

  void section(const char* key, const Doc&, const std::function<void()>& body) override {
    const std::string outer = prefix_;
    prefix_ = name(key);
    body();
    prefix_ = outer;
  }
  void optional_section(const char* key, bool& on, const Doc& d,
                        const std::function<void()>& body) override {
    put(key, bytes_of(on));
    section(key, d, body);
  }
  void loader_key(const char*, const char*, const Doc&) override {}
  void number(const char* k, double& x, Range, Inf, const Doc&) override { put(k, bytes_of(x)); }
  void optional_number(const char* k, std::optional<double>& x, Range, const Doc&) override {
    put(k, x ? "1" + bytes_of(*x) : "0");
  }
  void integer(const char* k, int& x, int, int, const Doc&) override { put(k, bytes_of(x)); }
  void seed(const char* k, uint64_t& x, const Doc&) override { put(k, bytes_of(x)); }
  void boolean(const char* k, bool& x, const Doc&) override { put(k, bytes_of(x)); }
  void text(const char* k, std::string& x, const Doc&) override { put(k, x); }
  void path(const char* k, std::string& x, const Doc&) override { put(k, x); }
  void choice(const char* k, std::string& x, std::initializer_list<const char*>,
              const Doc&) override {
    put(k, x);
  }
  void game(const char* k, ControllerType& x, const Doc&) override { put(k, bytes_of(x)); }
  void optional_game(const char* k, std::optional<ControllerType>& x, const Doc&) override {
    put(k, x ? "1" + bytes_of(*x) : "0");
  }
  void matrix(const char* k, Mat& m, const Size&, Definite, double, double, const Doc&) override {
    put(k, bytes_of(m));
  }
  void state_vector(const char* k, Vec& v, const Size&, double, const Doc&) override {
    put(k, bytes_of(v));
  }
  void reference(const char* k, Vec& v, std::optional<RefTrajectory>& traj, const Size&, double,
                 const Doc&) override {
    put(k, traj ? bytes_of(v) + bytes_of_traj(*traj) : bytes_of(v));
  }
  void matrix_schedule(const char* k, std::vector<std::pair<double, Mat>>& x, const Size&, Definite,
                       const char*, Range, const Doc&) override {
    std::string b = bytes_of(x.size());
    for (const auto& [t, m] : x) b += bytes_of(t) + bytes_of(m);
    put(k, b);
  }
  void vector_schedule(const char* k, std::vector<std::pair<double, Vec>>& x, const Size&,
                       const char*, Range, const Doc&) override {
    std::string b = bytes_of(x.size());
    for (const auto& [t, v] : x) b += bytes_of(t) + bytes_of(v);
    put(k, b);
  }
  void number_or_schedule(const char* k, double& x, std::vector<std::pair<double, double>>& sch,
                          Range, Range, const char*, const Doc&) override {
    std::string b = bytes_of(x) + bytes_of(sch.size());
    for (const auto& [t, a] : sch) b += bytes_of(t) + bytes_of(a);
    put(k, b);
  }
  void number_list(const char* k, std::vector<double>& x, const char*, const Doc&) override {
    std::string b = bytes_of(x.size());
    for (double d : x) b += bytes_of(d);
    put(k, b);
  }
  void name_list(const char* k, std::vector<std::string>& x, std::initializer_list<const char*>,
                 const Size&, const char*, const Doc&) override {
    std::string b;
    for (const std::string& a : x) b += a + '\0';
    put(k, b);
  }

 private:
  std::string name(const char* key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  void put(const char* key, std::string bytes) { values.emplace_back(name(key), std::move(bytes)); }
  std::string prefix_;
};

std::vector<std::pair<std::string, std::string>> collect(const Scenario& s) {
  Scenario copy = s;  // the visitors take mutable specs (the loader fills them in)
  CollectVisitor v;
  visit_scenario(v, copy);
  return v.values;
}

}  // namespace

std::string scenario_to_yaml(const Scenario& s) {
  Scenario copy = s;
  EmitVisitor v;
  visit_scenario(v, copy);
  return v.yaml;
}

std::string scenario_difference(const Scenario& a, const Scenario& b) {
  const auto va = collect(a), vb = collect(b);
  std::string diff;
  for (size_t i = 0; i < va.size() && i < vb.size(); ++i)
    if (va[i].second != vb[i].second) diff += (diff.empty() ? "" : ", ") + va[i].first;
  return diff;
}

}  // namespace phrisim
