// A YAML document read into our own tree, where every node remembers where it was written
// (file, line, column), so that after `extends` merging, `--set` overrides and sweep
// substitution an error can still point at the text the user wrote. Built from yaml-cpp's
// event parser, which lets us reject what yaml-cpp's node API would silently accept
// (duplicate keys, second documents) and bound what it would happily expand (aliases).
#pragma once
#include <string>
#include <vector>

#include "common/error.h"

namespace phrisim::scenario_detail {

struct MapEntry;

struct YNode {
  enum class Kind { null, scalar, map, seq };
  Kind kind = Kind::null;
  std::string text;               // scalar text as written (after YAML unescaping)
  bool plain = true;              // scalar written without quotes or block indicators
  SourceLoc loc;                  // where the node starts
  std::vector<MapEntry> entries;  // map, in file order
  std::vector<YNode> items;       // sequence

  bool is_null() const { return kind == Kind::null; }
  bool is_scalar() const { return kind == Kind::scalar; }
  bool is_map() const { return kind == Kind::map; }
  bool is_seq() const { return kind == Kind::seq; }
  const YNode* find(const std::string& key) const;
  YNode* find(const std::string& key);
  const MapEntry* find_entry(const std::string& key) const;
  // Removes `key` from a map; true if it was there.
  bool erase(const std::string& key);
  // Sets `key` (appending it if new) in a map.
  YNode& set(const std::string& key, const SourceLoc& key_loc, YNode value);
};

struct MapEntry {
  std::string key;
  SourceLoc key_loc;
  YNode value;
};

// Limits of interface.md ("Stated limits").
struct ParseLimits {
  size_t max_bytes = 1u << 20;  // 1 MiB
  int max_depth = 32;           // nested maps/sequences
  int max_alias_nodes = 1000;   // nodes created by expanding aliases, in total
};

// Parses one YAML document. `label` names the source in locations (a file path, or
// "--set KEY"); with `file_positions` false every node gets line 0 (a command-line value).
// Throws InputError (with a caret excerpt when the text has lines) on: more than one
// document, duplicate keys, non-scalar or null keys, explicit tags, limits exceeded, tabs in
// indentation, control characters, and yaml-cpp parse errors. Returns a null node for an
// empty text; `had_document` tells an empty text from an explicit `~`.
YNode parse_yaml(const std::string& text, const std::string& label, bool file_positions,
                 const ParseLimits& limits = {}, bool* had_document = nullptr);

// Deep-merges `over` into `base`: maps key by key (new keys appended in `over`'s order),
// anything else replaced by `over`'s value.
void merge_into(YNode& base, const YNode& over);

// Compact flow-style text of a node, scalars as written (used for sweep folder names).
std::string flow_text(const YNode& node);

// The message of an InputError at `loc`: "LOC: error: WHAT", and, when `source` (the text
// of loc.file) is given and loc has a line, the source line and a caret under the column.
std::string format_error(const SourceLoc& loc, const std::string& what, const std::string* source);

}  // namespace phrisim::scenario_detail
