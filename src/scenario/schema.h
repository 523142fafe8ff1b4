// The keys a scenario may contain, as a tree derived from the field table (fields.cc): used to
// reject unknown keys (saying which are allowed) and to check the dotted paths of `--set` and
// `sweep`.
#pragma once
#include <string>
#include <vector>

namespace phrisim::scenario_detail {

struct KeySpec {
  std::string name;
  std::vector<KeySpec> children;  // non-empty: a section (a map of further keys)
  bool loader_only = false;       // extends, sweep: read by the loader, never by the table
  bool section() const { return !children.empty(); }
  const KeySpec* child(const std::string& key) const;
  std::string allowed() const;  // "a, b, c"
};

// The whole schema; its root's children are the top-level keys.
const KeySpec& scenario_schema();

// Splits "a.b.c" into its parts; empty parts make the result empty.
std::vector<std::string> split_path(const std::string& dotted);

// Checks a dotted path against the schema. Returns "" when it names a key (leaf or section),
// else what is wrong ("'alhpa' is not a key of controller (expected one of: ...)").
std::string check_path(const std::string& dotted);

}  // namespace phrisim::scenario_detail
