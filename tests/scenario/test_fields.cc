// The field table (src/scenario/fields.cc) and what is derived from it: the doc's key tables
// are current, and every key of the schema is written by the emitter and read back.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "scenario/key_doc.h"
#include "scenario/loader.h"
#include "scenario/schema.h"
#include "scenario/yaml_tree.h"

namespace phrisim {
namespace {

using scenario_detail::KeySpec;

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(ScenarioDoc, KeyTablesAreCurrent) {
  const std::string path = std::string(PHRISIM_SOURCE_DIR) + "/docs/scenarios.md";
  const std::string doc = read_file(path);
  ASSERT_FALSE(doc.empty()) << path;
  const std::string current = with_current_key_tables(doc);
  if (std::getenv("PHRISIM_UPDATE_DOCS")) {
    std::ofstream(path, std::ios::binary) << current;
    GTEST_SKIP() << "rewrote " << path;
  }
  EXPECT_EQ(doc, current) << "docs/scenarios.md's key tables are stale: run "
                             "PHRISIM_UPDATE_DOCS=1 build/tests/scenario/test_scenario "
                             "--gtest_filter=ScenarioDoc.*";
}

TEST(ScenarioDoc, EveryKeyHasARow) {
  std::string all;
  for (const auto& [section, table] : scenario_key_tables()) all += table;
  for (const KeySpec& top : scenario_detail::scenario_schema().children) {
    if (!top.section()) {
      EXPECT_NE(all.find("| `" + top.name + "` |"), std::string::npos) << top.name;
      continue;
    }
    for (const KeySpec& key : top.children) {
      const std::vector<KeySpec> leaves = key.section() ? key.children : std::vector<KeySpec>{key};
      for (const KeySpec& leaf : leaves) {
        const std::string name = key.section() ? key.name + "." + leaf.name : leaf.name;
        EXPECT_NE(all.find("| `" + name + "` |"), std::string::npos) << top.name << "." << name;
      }
    }
  }
}

// Every leaf of the schema (loader-only keys aside) is in the resolved YAML of a scenario that
// turns every optional key on, with the value it was given: a key the emitter forgot would be
// missing from both sides of a round trip through scenario_difference, but not from here.
TEST(ScenarioFields, EveryLeafIsWrittenAndReadBack) {
  const std::string text =
      "plant: {dof: 1}\n"
      "task: {ref_h_schedule: [[1, [2, 0]]], feedforward: 0.5}\n"
      "controller: {alpha: 0.4, arbitration: {gain: 0.03}, energy_tank: {enabled: true},\n"
      "             human_model: {source: known, prior: {gain: [[30, 4.5]]},\n"
      "                           estimator: {update: gradient, law: tracking}}}\n"
      "human: {belief: {type: lqr, alpha: 0.3}, gain_scale: [[0, 1], [5, 2]], arm_mass: 1}\n"
      "metrics: {energy: true}\n"
      "video: {force_scale: 25}\n";
  const LoadedScenario l = load_scenario_text(text, "every_leaf.yaml");
  const std::string& y = l.points.at(0).resolved_yaml();
  const scenario_detail::YNode tree = scenario_detail::parse_yaml(y, "resolved", true);
  // Keys that exclude some of the above (controller.sharing needs an NCGT game without
  // arbitration) are turned on in a second scenario; every leaf is in one of the two.
  const std::string text2 =
      "plant: {dof: 1}\n"
      "controller: {type: ncgt, sharing: {C: [1, 1], C_schedule: [[1, [2, 2]]]}}\n"
      "human: {belief: {source: estimated, prior: {gain: [[1, 2]]}, estimator: {kind: rls,\n"
      "                 update: gradient, law: tracking},\n"
      "                 update_period: 0.02}}\n";
  const LoadedScenario l2 = load_scenario_text(text2, "every_leaf2.yaml");
  const std::string& y2 = l2.points.at(0).resolved_yaml();
  const scenario_detail::YNode tree2 = scenario_detail::parse_yaml(y2, "resolved2", true);
  EXPECT_NE(y2.find("C_schedule: [[1, [[2, 0], [0, 2]]]]"), std::string::npos) << y2;
  size_t leaves = 0;
  std::function<void(const KeySpec&, const scenario_detail::YNode*, const scenario_detail::YNode*,
                     const std::string&)>
      walk = [&](const KeySpec& spec, const scenario_detail::YNode* node,
                 const scenario_detail::YNode* node2, const std::string& path) {
        for (const KeySpec& c : spec.children) {
          if (c.loader_only) continue;
          const std::string p = path.empty() ? c.name : path + "." + c.name;
          const scenario_detail::YNode* n = node ? node->find(c.name) : nullptr;
          const scenario_detail::YNode* n2 = node2 ? node2->find(c.name) : nullptr;
          ASSERT_TRUE(n || n2) << p << " is not in the resolved YAML:\n" << y << "\n" << y2;
          if (c.section())
            walk(c, n, n2, p);
          else
            ++leaves;
        }
      };
  walk(scenario_detail::scenario_schema(), &tree, &tree2, "");
  EXPECT_GT(leaves, 60u);
  EXPECT_NE(y.find("belief: {type: lqr, alpha: 0.3}"), std::string::npos) << y;
  EXPECT_NE(y.find("ref_h_schedule: [[1, [2, 0]]]"), std::string::npos) << y;
  const LoadedScenario again = load_scenario_text(y, "again.yaml");
  EXPECT_EQ(again.points.at(0).resolved_yaml(), y);
}

}  // namespace
}  // namespace phrisim
