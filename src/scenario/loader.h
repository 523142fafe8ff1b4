// Loading scenario files: strict YAML schema, `extends`, `--set` overrides and sweep expansion.
// Every error is an InputError "FILE:LINE:COL: error: WHAT (expected ...)" pointing into the
// file where the bad value was written, or "--set KEY: error: ...".
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "scenario/scenario.h"

namespace phrisim {

// One point of a sweep (or the single point of a file without one).
struct ScenarioPoint {
  Scenario scenario;
  // The sweep values of this point: (dotted key, value as written in the file), file order.
  std::vector<std::pair<std::string, std::string>> sweep_values;
  // Folder name under the output dir: "key=value,key=value" ("" without a sweep).
  std::string folder;
  // The scenario after defaults, overrides and the sweep point, as YAML, without `sweep` and
  // `extends`; loading it reproduces `scenario` exactly (numbers in shortest round-trip form).
  // Made on demand (scenario_to_yaml): a 100k-point sweep keeps no 100k texts in memory.
  std::string resolved_yaml() const;
};

struct LoadedScenario {
  std::string name;
  std::string path;
  bool has_sweep = false;
  std::vector<std::string> sweep_keys;  // file order
  std::vector<ScenarioPoint> points;    // cartesian product, last key varying fastest
};

// `overrides` are "KEY=VALUE" strings from --set; VALUE is parsed as YAML.
// Throws InputError on any problem with the file or an override.
LoadedScenario load_scenario(const std::string& path,
                             const std::vector<std::string>& overrides = {});

// The same from text in memory (tests, fuzzing): `path` names it in messages and anchors
// relative `extends` and `human.fit` paths; only bases are read from disk.
LoadedScenario load_scenario_text(const std::string& text, const std::string& path,
                                  const std::vector<std::string>& overrides = {});

// YAML of a typed scenario: every key, numbers in shortest round-trip form (.inf for
// infinity), matrices as full lists of rows, strings quoted. Loading it gives `s` back
// bit for bit (except `source_file`). This is what `resolved_yaml` holds.
std::string scenario_to_yaml(const Scenario& s);

// Names of the fields in which `a` and `b` differ ("" when identical; doubles compared
// bitwise; `source_file` ignored).
std::string scenario_difference(const Scenario& a, const Scenario& b);

// Limits of interface.md ("Stated limits") that the loader enforces besides the parser's.
constexpr size_t kMaxSweepPoints = 100000;

}  // namespace phrisim
