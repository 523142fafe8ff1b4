// load_scenario: files -> provenance tree (extends merged) -> --set overrides -> sweep points
// -> typed, validated Scenario per point.
#include "scenario/loader.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <unordered_map>

#include "scenario/convert.h"
#include "scenario/fields.h"
#include "scenario/schema.h"
#include "scenario/yaml_tree.h"

namespace phrisim {

namespace {

using namespace scenario_detail;
namespace fs = std::filesystem;

constexpr size_t kMaxExtendsDepth = 16;
constexpr size_t kMaxFolderBytes = 255;

struct Context {
  SourceTexts texts;
  ParseLimits limits;
};

[[noreturn]] void fail_at(const Context& ctx, const SourceLoc& loc, const std::string& what) {
  auto it = ctx.texts.find(loc.file);
  throw InputError(format_error(loc, what, it == ctx.texts.end() ? nullptr : &it->second));
}

std::string kind_name(const YNode& n) {
  return n.is_null()  ? "nothing"
         : n.is_map() ? "a map"
         : n.is_seq() ? "a list"
                      : "'" + n.text + "'";
}

// Reads at most limit + 1 bytes (the parser then reports a file that is too large).
bool read_text(const std::string& path, size_t limit, std::string& text, std::string& why) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) {
    why = "no such file";
    return false;
  }
  if (!fs::is_regular_file(st)) {
    why = fs::is_directory(st) ? "it is a directory" : "not a regular file";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    why = "cannot open it for reading";
    return false;
  }
  // In pieces: a buffer of limit + 1 bytes (1 MiB) zeroed for every file was most of the
  // time of loading a scenario.
  text.clear();
  char piece[1 << 14];
  while (text.size() <= limit && in) {
    in.read(piece, static_cast<std::streamsize>(std::min(sizeof piece, limit + 1 - text.size())));
    text.append(piece, static_cast<size_t>(in.gcount()));
  }
  if (in.bad()) {
    why = "read error";
    return false;
  }
  return true;
}

YNode parse_root(const std::string& text, const std::string& label, Context& ctx) {
  ctx.texts[label] = text;
  bool had_document = false;
  YNode root = parse_yaml(text, label, true, ctx.limits, &had_document);
  const SourceLoc start{label, 1, 1};
  if (!had_document)
    fail_at(ctx, start,
            "empty scenario file: nothing but comments and whitespace (expected a map "
            "of keys such as name, plant, controller)");
  if (root.is_null())
    fail_at(ctx, start,
            "empty YAML document (expected a map of keys such as name, plant, "
            "controller)");
  if (!root.is_map())
    fail_at(ctx, root.loc, "expected a map of keys at the top level, got " + kind_name(root));
  return root;
}

// The file's tree with its `extends` chain merged in (bases first, later files win).
YNode load_tree(const std::string& label, const std::string& text,
                std::vector<std::pair<fs::path, std::string>>& chain, Context& ctx) {
  YNode root = parse_root(text, label, ctx);
  const MapEntry* ext = root.find_entry(kExtendsKey);
  if (!ext) return root;
  const YNode& v = ext->value;
  if (!v.is_scalar() || v.text.empty())
    fail_at(ctx, v.loc, "extends: expected the path of a base scenario file, got " + kind_name(v));
  fs::path base(v.text);
  // Only scenario files: a base is echoed in error messages (line and caret), and running as
  // root, `extends: /etc/shadow` must not print a line of the password file.
  const std::string ext_name = base.extension().string();
  if (ext_name != ".yaml" && ext_name != ".yml")
    fail_at(
        ctx, v.loc,
        "extends: expected a scenario file ending in .yaml or .yml, got '" + shorten(v.text) + "'");
  if (base.is_relative()) base = fs::path(label).parent_path() / base;
  const std::string base_label = base.lexically_normal().string();
  std::error_code ec;
  fs::path canon = fs::weakly_canonical(base, ec);
  if (ec) canon = base.lexically_normal();
  for (const auto& [path, name] : chain)
    if (path == canon) {
      std::string cycle;
      for (const auto& link : chain) cycle += link.second + " -> ";
      fail_at(
          ctx, v.loc,
          "extends cycle: " + cycle + base_label + " (expected a chain of base files that ends)");
    }
  if (chain.size() >= kMaxExtendsDepth)
    fail_at(ctx, v.loc, "extends chain longer than " + std::to_string(kMaxExtendsDepth) + " files");
  std::string base_text, why;
  if (!read_text(base_label, ctx.limits.max_bytes, base_text, why))
    fail_at(ctx, v.loc,
            "extends: cannot read base file '" + v.text + "' (" + base_label + "): " + why);
  chain.emplace_back(canon, base_label);
  YNode merged = load_tree(base_label, base_text, chain, ctx);
  chain.pop_back();
  const SourceLoc root_loc = root.loc;
  root.erase(kExtendsKey);
  // A sweep is replaced as a whole, so a derived file can drop or redefine its base's sweep.
  if (root.find(kSweepKey)) merged.erase(kSweepKey);
  merge_into(merged, root);
  merged.loc = root_loc;
  return merged;
}

// Sets the value at `parts` (creating maps on the way; an empty value becomes a map).
void set_path(YNode& root, const std::vector<std::string>& parts, YNode value,
              const SourceLoc& key_loc, const Context& ctx) {
  YNode* cur = &root;
  std::string where;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    where += (where.empty() ? "" : ".") + parts[i];
    YNode* next = cur->find(parts[i]);
    YNode empty_map;
    empty_map.kind = YNode::Kind::map;
    empty_map.loc = key_loc;
    if (!next)
      next = &cur->set(parts[i], key_loc, empty_map);
    else if (next->is_null())
      *next = empty_map;
    else if (!next->is_map())
      fail_at(ctx, next->loc, where + ": expected a map of keys, got " + kind_name(*next));
    cur = next;
  }
  cur->set(parts.back(), key_loc, std::move(value));
}

bool overlaps(const std::string& a, const std::string& b) {
  auto prefix = [](const std::string& p, const std::string& s) {
    return s.size() > p.size() && s.compare(0, p.size(), p) == 0 && s[p.size()] == '.';
  };
  return a == b || prefix(a, b) || prefix(b, a);
}

// Keys that may not be swept or set as sweep keys.
std::string sweep_key_problem(const std::string& key) {
  std::string why = check_path(key);
  if (!why.empty()) return why;
  // Only keys of a section may be swept: not the top-level leaves (name, extends, ...).
  const KeySpec& top = scenario_schema();
  if (const KeySpec* leaf = top.child(key); leaf && !leaf->section()) {
    std::vector<std::string> sections;
    for (const KeySpec& c : top.children)
      if (c.section()) sections.push_back(c.name);
    std::string list;
    for (size_t i = 0; i < sections.size(); ++i)
      list += (i == 0 ? "" : i + 1 == sections.size() ? " or " : ", ") + sections[i];
    return "'" + key + "' cannot be swept (expected a key of " + list + ")";
  }
  return {};
}

void apply_override(YNode& root, const std::string& spec, Context& ctx) {
  const size_t eq = spec.find('=');
  const std::string key = spec.substr(0, eq);
  const SourceLoc where{"--set " + key, 0, 0};
  if (eq == std::string::npos)
    throw InputError(where, "expected KEY=VALUE (e.g. --set controller.alpha=0.3)");
  if (key.empty()) throw InputError(where, "empty key (expected KEY=VALUE)");
  if (key == kExtendsKey)
    throw InputError(where, "extends cannot be set from the command line (write it in the file)");
  const bool sweep_edit = key.rfind(std::string(kSweepKey) + ".", 0) == 0;
  const std::string path = sweep_edit ? key.substr(std::string(kSweepKey).size() + 1) : key;
  if (key != kSweepKey) {
    const std::string why = sweep_edit ? sweep_key_problem(path) : check_path(path);
    if (!why.empty()) throw InputError(where, "unknown key: " + why);
  }
  bool had_document = false;
  YNode value = parse_yaml(spec.substr(eq + 1), where.file, false, ctx.limits, &had_document);
  if (!had_document) value = YNode{};
  if (value.loc.file.empty()) value.loc = where;
  YNode* sweep = root.find(kSweepKey);
  if (!sweep_edit && key != kSweepKey && sweep && sweep->is_map())
    for (const MapEntry& e : sweep->entries)
      if (overlaps(e.key, key))
        throw InputError(where, key + " is swept (sweep key '" + e.key + "' at " + e.key_loc.str() +
                                    "); change the sweep with --set sweep." + e.key +
                                    "=[...] instead");
  if (sweep_edit)
    set_path(root, {kSweepKey, path}, std::move(value), where, ctx);
  else
    set_path(root, split_path(key), std::move(value), where, ctx);
}

struct SweepAxis {
  std::string key;
  SourceLoc key_loc;
  std::vector<YNode> values;
  std::vector<std::string> texts;  // as written: the folder name parts
};

bool safe_folder_part(const std::string& t) {
  if (t.empty() || t == "." || t == ".." || t.size() > kMaxFolderBytes) return false;
  for (char ch : t) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c == '/' || c == '\\' || c < 0x20 || c == 0x7f) return false;
  }
  return true;
}

std::vector<SweepAxis> take_sweep(YNode& root, const Context& ctx) {
  const MapEntry* entry = root.find_entry(kSweepKey);
  if (!entry) return {};
  const YNode sweep = entry->value;
  const SourceLoc sweep_loc = entry->key_loc;
  root.erase(kSweepKey);
  if (!sweep.is_map())
    fail_at(ctx, sweep.loc,
            "sweep: expected a map of dotted keys to lists of values, got " + kind_name(sweep));
  std::vector<SweepAxis> axes;
  double points = 1;
  for (const MapEntry& e : sweep.entries) {
    const std::string why = sweep_key_problem(e.key);
    if (!why.empty()) fail_at(ctx, e.key_loc, "sweep key: " + why);
    for (const SweepAxis& a : axes)
      if (overlaps(a.key, e.key))
        fail_at(
            ctx, e.key_loc,
            "sweep keys '" + a.key + "' and '" + e.key + "' overlap (expected independent keys)");
    const YNode& list = e.value;
    if (!list.is_seq() || list.items.empty())
      fail_at(ctx, list.loc,
              std::string(kSweepKey) + "." + e.key + ": expected a non-empty list of values, got " +
                  (list.is_seq() ? std::string("an empty list") : kind_name(list)));
    if (points * static_cast<double>(list.items.size()) > static_cast<double>(kMaxSweepPoints))
      fail_at(ctx, sweep_loc,
              "sweep has more than " + std::to_string(kMaxSweepPoints) +
                  " points (expected at most " + std::to_string(kMaxSweepPoints) + ")");
    SweepAxis axis{e.key, e.key_loc, {}, {}};
    std::unordered_map<std::string, size_t> seen;
    for (const YNode& item : list.items) {
      const std::string text = flow_text(item);
      if (!safe_folder_part(text))
        fail_at(ctx, item.loc,
                std::string(kSweepKey) + "." + e.key + ": value '" + text.substr(0, 40) +
                    "' cannot be part of a folder name (expected no '/', '\\', "
                    "control characters, not '.' or '..', at most 255 bytes)");
      auto [it, fresh] = seen.emplace(text, axis.values.size());
      if (!fresh)
        fail_at(ctx, item.loc,
                std::string(kSweepKey) + "." + e.key + ": duplicate value '" + text +
                    "' (first at " + axis.values[it->second].loc.str() +
                    "; expected distinct values)");
      axis.values.push_back(item);
      axis.texts.push_back(text);
    }
    points *= static_cast<double>(axis.values.size());
    axes.push_back(std::move(axis));
  }
  return axes;
}

LoadedScenario load(const std::string& text, const std::string& path,
                    const std::vector<std::string>& overrides) {
  Context ctx;
  std::vector<std::pair<fs::path, std::string>> chain;
  std::error_code ec;
  fs::path canon = fs::weakly_canonical(path, ec);
  chain.emplace_back(ec ? fs::path(path).lexically_normal() : canon, path);
  YNode root = load_tree(path, text, chain, ctx);
  for (const std::string& o : overrides) apply_override(root, o, ctx);
  const std::vector<SweepAxis> axes = take_sweep(root, ctx);

  LoadedScenario out;
  out.path = path;
  out.has_sweep = !axes.empty();
  for (const SweepAxis& a : axes) out.sweep_keys.push_back(a.key);
  size_t total = 1;
  for (const SweepAxis& a : axes) total *= a.values.size();
  std::vector<size_t> index(axes.size(), 0);
  out.points.reserve(total);
  for (size_t p = 0; p < total; ++p) {
    ScenarioPoint point;
    YNode tree = root;
    for (size_t a = 0; a < axes.size(); ++a) {
      set_path(tree, split_path(axes[a].key), axes[a].values[index[a]], axes[a].key_loc, ctx);
      point.sweep_values.emplace_back(axes[a].key, axes[a].texts[index[a]]);
      point.folder += (a ? "," : "") + axes[a].key + "=" + axes[a].texts[index[a]];
    }
    if (point.folder.size() > kMaxFolderBytes)
      fail_at(
          ctx, axes.front().key_loc,
          "sweep point folder '" + point.folder.substr(0, 60) + "...' is longer than 255 bytes");
    point.scenario = convert_scenario(tree, path, ctx.texts);
    out.points.push_back(std::move(point));
    // Odometer: the last key varies fastest.
    for (size_t a = axes.size(); a-- > 0;) {
      if (++index[a] < axes[a].values.size()) break;
      index[a] = 0;
    }
  }
  out.name = out.points.front().scenario.name;
  return out;
}

}  // namespace

std::string ScenarioPoint::resolved_yaml() const { return scenario_to_yaml(scenario); }

LoadedScenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  std::string text, why;
  if (!read_text(path, ParseLimits{}.max_bytes, text, why))
    throw InputError(SourceLoc{path, 0, 0}, "cannot read scenario file: " + why);
  return load(text, path, overrides);
}

LoadedScenario load_scenario_text(const std::string& text, const std::string& path,
                                  const std::vector<std::string>& overrides) {
  return load(text, path, overrides);
}

}  // namespace phrisim
