#include "scenario/schema.h"

#include "scenario/fields.h"

namespace phrisim::scenario_detail {

const KeySpec* KeySpec::child(const std::string& key) const {
  for (const KeySpec& c : children)
    if (c.name == key) return &c;
  return nullptr;
}

std::string KeySpec::allowed() const {
  std::string s;
  for (const KeySpec& c : children) s += (s.empty() ? "" : ", ") + c.name;
  return s;
}

namespace {

// Collects the key tree of the field table.
class SchemaVisitor final : public FieldVisitor {
 public:
  explicit SchemaVisitor(KeySpec& root) : cur_(&root) {}

  void section(const char* key, const Doc&, const std::function<void()>& body) override {
    cur_->children.push_back(KeySpec{key, {}});
    KeySpec* outer = cur_;
    cur_ = &cur_->children.back();
    body();
    cur_ = outer;
  }
  void optional_section(const char* key, bool&, const Doc& d,
                        const std::function<void()>& body) override {
    section(key, d, body);
  }
  void loader_key(const char* key, const char*, const Doc&) override {
    cur_->children.push_back(KeySpec{key, {}, true});
  }
  void number(const char* k, double&, Range, Inf, const Doc&) override { leaf(k); }
  void optional_number(const char* k, std::optional<double>&, Range, const Doc&) override {
    leaf(k);
  }
  void integer(const char* k, int&, int, int, const Doc&) override { leaf(k); }
  void seed(const char* k, uint64_t&, const Doc&) override { leaf(k); }
  void boolean(const char* k, bool&, const Doc&) override { leaf(k); }
  void text(const char* k, std::string&, const Doc&) override { leaf(k); }
  void path(const char* k, std::string&, const Doc&) override { leaf(k); }
  void choice(const char* k, std::string&, std::initializer_list<const char*>,
              const Doc&) override {
    leaf(k);
  }
  void game(const char* k, ControllerType&, const Doc&) override { leaf(k); }
  void optional_game(const char* k, std::optional<ControllerType>&, const Doc&) override {
    leaf(k);
  }
  void matrix(const char* k, Mat&, const Size&, Definite, double, double, const Doc&) override {
    leaf(k);
  }
  void state_vector(const char* k, Vec&, const Size&, double, const Doc&) override { leaf(k); }
  void reference(const char* k, Vec&, std::optional<RefTrajectory>&, const Size&, double,
                 const Doc&) override {
    leaf(k);
  }
  void matrix_schedule(const char* k, std::vector<std::pair<double, Mat>>&, const Size&, Definite,
                       const char*, Range, const Doc&) override {
    leaf(k);
  }
  void vector_schedule(const char* k, std::vector<std::pair<double, Vec>>&, const Size&,
                       const char*, Range, const Doc&) override {
    leaf(k);
  }
  void number_or_schedule(const char* k, double&, std::vector<std::pair<double, double>>&, Range,
                          Range, const char*, const Doc&) override {
    leaf(k);
  }
  void number_list(const char* k, std::vector<double>&, const char*, const Doc&) override {
    leaf(k);
  }
  void name_list(const char* k, std::vector<std::string>&, std::initializer_list<const char*>,
                 const Size&, const char*, const Doc&) override {
    leaf(k);
  }

 private:
  void leaf(const char* key) { cur_->children.push_back(KeySpec{key, {}}); }
  KeySpec* cur_;
};

KeySpec make_schema() {
  KeySpec root{"", {}};
  SchemaVisitor v(root);
  Scenario defaults;
  visit_scenario(v, defaults);
  return root;
}

}  // namespace

const KeySpec& scenario_schema() {
  static const KeySpec schema = make_schema();  // immutable after first use
  return schema;
}

std::vector<std::string> split_path(const std::string& dotted) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    size_t dot = dotted.find('.', start);
    std::string part = dotted.substr(start, dot == std::string::npos ? dot : dot - start);
    if (part.empty()) return {};
    parts.push_back(part);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts;
}

std::string check_path(const std::string& dotted) {
  std::vector<std::string> parts = split_path(dotted);
  if (parts.empty())
    return "'" + dotted + "' is not a dotted key path (expected e.g. controller.alpha)";
  const KeySpec* spec = &scenario_schema();
  std::string where;
  for (const std::string& p : parts) {
    if (!spec->section())
      return "'" + where + "' has no sub-keys (expected a path that ends at '" + where + "')";
    const KeySpec* c = spec->child(p);
    if (!c)
      return "'" + p + "' is not a key of " + (where.empty() ? "a scenario" : where) +
             " (expected one of: " + spec->allowed() + ")";
    where += (where.empty() ? "" : ".") + p;
    spec = c;
  }
  return {};
}

}  // namespace phrisim::scenario_detail
