#include "scenario/schema.h"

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

KeySpec leaf(const char* name) { return KeySpec{name, {}}; }
KeySpec section(const char* name, std::vector<KeySpec> children) {
  return KeySpec{name, std::move(children)};
}

KeySpec make_schema() {
  return section(
      "",
      {leaf("name"), leaf("description"), leaf("extends"),
       section("plant", {leaf("dof"), leaf("M"), leaf("D"), leaf("K")}),
       section("task", {leaf("z0"), leaf("ref_h"), leaf("ref_r"), leaf("ref_h_schedule")}),
       section("weights", {leaf("Qhh"), leaf("Qhr"), leaf("Qrh"), leaf("Qrr"), leaf("Rh"),
                           leaf("Rr"), leaf("Rhr"), leaf("Rrh")}),
       section("controller",
               {leaf("type"), leaf("alpha"),
                section("arbitration", {leaf("law"), leaf("gain"), leaf("alpha_min"),
                                        leaf("alpha_max"), leaf("rate_limit")}),
                section("switching", {leaf("human_leads"), leaf("robot_leads"), leaf("threshold"),
                                      leaf("hysteresis"), leaf("blend")})}),
       section("human", {leaf("model"), leaf("fit"),
                         section("noise", {leaf("std"), leaf("kind"), leaf("tau"), leaf("seed")}),
                         leaf("delay"), leaf("lag"), leaf("saturation"), leaf("rate_limit"),
                         section("belief", {leaf("type"), leaf("alpha")})}),
       section("sim", {leaf("engine"), leaf("duration"), leaf("dt"), leaf("output_dt"),
                       leaf("axis"), leaf("axes"),
                       section("sensor", {leaf("noise_std"), leaf("bias"), leaf("filter_tau"),
                                          leaf("deadband"), leaf("seed")})}),
       section("metrics", {leaf("windows")}),
       section("video", {leaf("enabled"), leaf("width"), leaf("height"), leaf("fps"),
                         leaf("camera"), leaf("backend"), leaf("quality"), leaf("force_scale")}),
       leaf("sweep")});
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
