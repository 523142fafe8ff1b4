// The provenance tree (after extends, --set and the sweep point) to the typed Scenario, with
// every check of the schema; and the typed Scenario back to YAML.
#pragma once
#include <map>
#include <string>

#include "scenario/scenario.h"
#include "scenario/yaml_tree.h"

namespace phrisim::scenario_detail {

// Source texts by location label (file path), for the caret excerpts of error messages.
using SourceTexts = std::map<std::string, std::string>;

// `root` is the merged top-level map without `extends` and `sweep`; `source_file` is the
// scenario file (its stem is the default name). Throws InputError at the offending value.
Scenario convert_scenario(const YNode& root, const std::string& source_file,
                          const SourceTexts& texts);

// `s` itself when short, else its first 37 characters and "...", for messages.
std::string shorten(const std::string& s);

// True for a name of letters, digits and `_ . -`, without "..", not "." (a safe folder name).
bool valid_name(const std::string& name);

}  // namespace phrisim::scenario_detail
