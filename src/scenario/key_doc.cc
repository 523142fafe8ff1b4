#include "scenario/key_doc.h"

#include <cmath>
#include <stdexcept>

#include "common/numfmt.h"
#include "scenario/fields.h"

namespace phrisim {

namespace {

using namespace scenario_detail;

std::string code(const std::string& s) { return "`" + s + "`"; }

std::string doc_num(double x) { return yaml_number(x); }

// The doc's words for a range: range_text in code quotes, "any finite", "(0, 1)".
std::string range_words(Range r) {
  if (r == Range::any) return "any finite";
  if (r == Range::open01) return "(0, 1)";
  return code(range_text(r));
}

std::string words(std::initializer_list<const char*> values) {
  std::string s;
  for (const char* v : values) s += (s.empty() ? "" : ", ") + code(v);
  return s;
}

std::string dof_words(const Size& size) { return size.per_dof == 1 ? "n" : "2n"; }

// One row per key, nested keys as `section.key`; one table per top-level section.
class DocVisitor final : public FieldVisitor {
 public:
  std::vector<std::pair<std::string, std::string>> tables{{"top", ""}};

  void section(const char* key, const Doc& d, const std::function<void()>& body) override {
    if (prefix_.empty() && depth_ == 0) {
      tables.emplace_back(key, "");
      depth_ = 1;
      body();
      depth_ = 0;
      return;
    }
    if (*d.note || d.default_text) row(key, "map", d.default_text ? d.default_text : "", d, "");
    const std::string outer = prefix_;  // nested sections: human_model.prior.ref_h
    prefix_ = outer + key + ".";
    body();
    prefix_ = outer;
  }
  void optional_section(const char* key, bool&, const Doc& d,
                        const std::function<void()>& body) override {
    section(key, d, body);
  }
  void loader_key(const char* key, const char* type, const Doc& d) override {
    row(key, type, "", d, "");
  }
  void number(const char* k, double& x, Range r, Inf inf, const Doc& d) override {
    row(k, inf == Inf::allowed ? "number, *.inf allowed*" : "number", code(doc_num(x)), d,
        range_words(r));
  }
  void optional_number(const char* k, std::optional<double>&, Range r, const Doc& d) override {
    row(k, "number", "", d, range_words(r));
  }
  void integer(const char* k, int& x, int lo, int hi, const Doc& d) override {
    row(k, "integer", code(std::to_string(x)), d, std::to_string(lo) + ".." + std::to_string(hi));
  }
  void seed(const char* k, uint64_t& x, const Doc& d) override {
    row(k, "seed", code(std::to_string(x)), d, "");
  }
  void boolean(const char* k, bool& x, const Doc& d) override {
    row(k, "bool", code(x ? "true" : "false"), d, "");
  }
  void text(const char* k, std::string& x, const Doc& d) override {
    row(k, "string", code("\"" + x + "\""), d, "");
  }
  void path(const char* k, std::string& x, const Doc& d) override {
    row(k, "string (path)", code("\"" + x + "\""), d, "");
  }
  void choice(const char* k, std::string& x, std::initializer_list<const char*> values,
              const Doc& d) override {
    row(k, "enum", code(x), d, words(values));
  }
  void game(const char* k, ControllerType& x, const Doc& d) override {
    row(k, "enum", code(to_string(x)), d, words({"cgt", "lqr", "ncgt"}));
  }
  void optional_game(const char* k, std::optional<ControllerType>&, const Doc& d) override {
    row(k, "enum", "", d, words({"cgt", "lqr", "ncgt"}));
  }
  void matrix(const char* k, Mat&, const Size& size, Definite def, double pos, double vel,
              const Doc& d) override {
    const std::string n = dof_words(size);
    std::string value = code(doc_num(pos));
    if (size.per_dof == 1 && pos != 0) value += " (times I)";
    if (size.per_dof == 2 && pos != vel)
      value = code("diag(" + doc_num(pos) + " (n times), " + doc_num(vel) + " (n times))");
    row(k, "matrix " + n + " x " + n, value, d, def == Definite::spd ? "SPD" : "PSD");
  }
  void state_vector(const char* k, Vec&, const Size& size, double pos, const Doc& d) override {
    row(k, "vector " + dof_words(size),
        pos == 0 ? "all zeros" : code("[" + doc_num(pos) + " (n times), 0 (n times)]"), d, "");
  }
  void reference(const char* k, Vec&, std::optional<RefTrajectory>&, const Size& size, double pos,
                 const Doc& d) override {
    row(k, "vector " + dof_words(size) + " or trajectory",
        pos == 0 ? "all zeros" : code("[" + doc_num(pos) + " (n times), 0 (n times)]"), d,
        "trajectory: `{kind: sine}` (or multisine, min_jerk, table; see below)");
  }
  void matrix_schedule(const char* k, std::vector<std::pair<double, Mat>>&, const Size& size,
                       Definite def, const char* value_name, Range times, const Doc& d) override {
    const std::string n = dof_words(size);
    row(k, "list of `[t, " + std::string(value_name) + "]` pairs", "", d,
        "t " + range_words(times) + " strictly increasing; " + value_name + " a matrix " + n +
            " x " + n + " (" + (def == Definite::spd ? "SPD" : "PSD") + ")");
  }
  void vector_schedule(const char* k, std::vector<std::pair<double, Vec>>&, const Size& size,
                       const char* value_name, Range times, const Doc& d) override {
    row(k, "list of `[t, " + std::string(value_name) + "]` pairs", "", d,
        "t " + range_words(times) + " strictly increasing; " + value_name + " a vector " +
            dof_words(size));
  }
  void number_or_schedule(const char* k, double& x, std::vector<std::pair<double, double>>&,
                          Range values, Range, const char*, const Doc& d) override {
    row(k, "number or schedule", code(doc_num(x)), d, range_words(values));
  }
  void number_list(const char* k, std::vector<double>&, const char*, const Doc& d) override {
    row(k, "list of numbers", "", d, "non-empty");
  }
  void name_list(const char* k, std::vector<std::string>&, std::initializer_list<const char*> names,
                 const Size& size, const char*, const Doc& d) override {
    row(k, "list of " + dof_words(size) + " enums", "", d, "distinct names of " + words(names));
  }

 private:
  void row(const char* key, const std::string& type, const std::string& value, const Doc& d,
           const std::string& range) {
    std::string& t = depth_ == 0 ? tables.front().second : tables.back().second;  // top: front
    if (t.empty()) t = "| Key | Type | Default | Unit | Range and notes |\n|---|---|---|---|---|\n";
    std::string notes = range;
    if (*d.note) notes += (notes.empty() ? "" : "; ") + std::string(d.note);
    t += "| " + code(prefix_ + key) + " | " + type + " | " +
         (d.default_text  ? std::string(d.default_text)
          : value.empty() ? "none"
                          : value) +
         " | " + (*d.unit ? d.unit : "—") + " | " + notes + " |\n";
  }
  std::string prefix_;
  int depth_ = 0;
};

const char* const kBegin = "<!-- keys: ";
const char* const kBeginTail = " (generated from src/scenario/fields.cc; do not edit) -->\n";
const char* const kEnd = "<!-- end keys -->\n";

}  // namespace

std::vector<std::pair<std::string, std::string>> scenario_key_tables() {
  DocVisitor v;
  Scenario defaults;
  visit_scenario(v, defaults);
  return v.tables;
}

std::string with_current_key_tables(const std::string& doc) {
  std::string out = doc;
  for (const auto& [section, table] : scenario_key_tables()) {
    const std::string begin = kBegin + section + kBeginTail;
    const size_t b = out.find(begin);
    const size_t e = b == std::string::npos ? b : out.find(kEnd, b);
    if (e == std::string::npos)
      throw std::runtime_error("docs/scenarios.md: no generated key table for '" + section + "'");
    out.replace(b + begin.size(), e - b - begin.size(), table);
  }
  return out;
}

}  // namespace phrisim
