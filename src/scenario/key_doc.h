// The key tables of docs/scenarios.md, generated from the field table (fields.cc): one
// markdown table per section, between the markers
//   <!-- keys: SECTION (generated from src/scenario/fields.cc; do not edit) -->
//   <!-- end keys -->
// A test (tests/scenario) checks that the committed doc is current; PHRISIM_UPDATE_DOCS=1
// makes it rewrite the doc instead.
#pragma once
#include <string>
#include <utility>
#include <vector>

namespace phrisim {

// (section, markdown table) in file order; "top" holds the top-level keys.
std::vector<std::pair<std::string, std::string>> scenario_key_tables();

// `doc` with every marked region replaced by the current table. Throws std::runtime_error
// naming a section whose markers are missing.
std::string with_current_key_tables(const std::string& doc);

}  // namespace phrisim
