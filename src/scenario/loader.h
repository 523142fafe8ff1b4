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
  std::string resolved_yaml;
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

}  // namespace phrisim
