#include "scenario/yaml_tree.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>

#include <algorithm>
#include <map>
#include <sstream>
#include <unordered_map>

namespace phrisim::scenario_detail {

const YNode* YNode::find(const std::string& key) const {
  const MapEntry* e = find_entry(key);
  return e ? &e->value : nullptr;
}

YNode* YNode::find(const std::string& key) {
  for (MapEntry& e : entries)
    if (e.key == key) return &e.value;
  return nullptr;
}

const MapEntry* YNode::find_entry(const std::string& key) const {
  for (const MapEntry& e : entries)
    if (e.key == key) return &e;
  return nullptr;
}

bool YNode::erase(const std::string& key) {
  auto it =
      std::find_if(entries.begin(), entries.end(), [&](const MapEntry& e) { return e.key == key; });
  if (it == entries.end()) return false;
  entries.erase(it);
  return true;
}

YNode& YNode::set(const std::string& key, const SourceLoc& key_loc, YNode value) {
  for (MapEntry& e : entries)
    if (e.key == key) {
      e.key_loc = key_loc;
      e.value = std::move(value);
      return e.value;
    }
  entries.push_back(MapEntry{key, key_loc, std::move(value)});
  return entries.back().value;
}

namespace {

// Line `line` (1-based) of `text`, without its newline; empty when out of range.
std::string source_line(const std::string& text, int line) {
  size_t start = 0;
  for (int l = 1; l < line; ++l) {
    size_t nl = text.find('\n', start);
    if (nl == std::string::npos) return {};
    start = nl + 1;
  }
  size_t end = text.find('\n', start);
  std::string s = text.substr(start, end == std::string::npos ? std::string::npos : end - start);
  if (!s.empty() && s.back() == '\r') s.pop_back();
  return s;
}

}  // namespace

std::string format_error(const SourceLoc& loc, const std::string& what, const std::string* source) {
  std::string msg = loc.str() + ": error: " + what;
  if (source && loc.from_file()) {
    std::string line = source_line(*source, loc.line);
    if (!line.empty() && line.size() <= 200) {
      // Keep the excerpt printable: control characters become spaces.
      for (char& c : line)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
      std::string num = std::to_string(loc.line);
      msg += "\n " + num + " | " + line;
      size_t caret = static_cast<size_t>(std::max(loc.col, 1) - 1);
      msg += "\n " + std::string(num.size(), ' ') + " | " + std::string(caret, ' ') + "^";
    }
  }
  return msg;
}

namespace {

class TreeBuilder : public YAML::EventHandler {
 public:
  TreeBuilder(const std::string& label, bool file_positions, const ParseLimits& limits,
              const std::string* text)
      : label_(label), file_positions_(file_positions), limits_(limits), text_(text) {}

  int documents() const { return documents_; }
  YNode take_root() { return std::move(root_); }

  [[noreturn]] void fail(const SourceLoc& loc, const std::string& what) const {
    throw InputError(format_error(loc, what, text_));
  }
  SourceLoc loc(const YAML::Mark& m) const {
    if (!file_positions_ || m.is_null()) return SourceLoc{label_, 0, 0};
    return SourceLoc{label_, m.line + 1, m.column + 1};
  }

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (documents_ > 0)
      fail(loc(mark),
           "a second YAML document is not allowed (expected one document, no '---' after it)");
    ++documents_;
  }
  void OnDocumentEnd() override {}

  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    YNode n;
    n.kind = YNode::Kind::null;
    n.loc = loc(mark);
    // yaml-cpp marks an empty value (`key:` then a newline) at the next token; point at the
    // key instead, which is where the value is missing.
    if (!stack_.empty() && stack_.back().is_map && stack_.back().have_key &&
        n.loc.line > stack_.back().key_loc.line)
      n.loc = stack_.back().key_loc;
    add(std::move(n), anchor);
  }

  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    auto it = anchors_.find(anchor);
    if (it == anchors_.end()) fail(loc(mark), "alias of an unknown anchor");
    int depth = 0;
    int nodes = count_nodes(it->second, 1, depth, limits_.max_alias_nodes - alias_nodes_ + 1);
    alias_nodes_ += nodes;
    if (alias_nodes_ > limits_.max_alias_nodes)
      fail(loc(mark), "aliases expand to more than " + std::to_string(limits_.max_alias_nodes) +
                          " nodes (expected at most " + std::to_string(limits_.max_alias_nodes) +
                          ")");
    if (static_cast<int>(stack_.size()) + depth > limits_.max_depth)
      fail(loc(mark), "nesting deeper than " + std::to_string(limits_.max_depth) + " levels");
    add(YNode(it->second), 0);
  }

  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                const std::string& value) override {
    check_tag(mark, tag);
    YNode n;
    n.kind = YNode::Kind::scalar;
    n.text = value;
    n.plain = tag != "!";
    n.loc = loc(mark);
    add(std::move(n), anchor);
  }

  void OnSequenceStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    start(mark, tag, anchor, YNode::Kind::seq);
  }
  void OnSequenceEnd() override { finish(); }
  void OnMapStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    start(mark, tag, anchor, YNode::Kind::map);
  }
  void OnMapEnd() override { finish(); }

 private:
  struct Frame {
    YNode node;
    YAML::anchor_t anchor = 0;
    bool is_map = false;
    std::unordered_map<std::string, size_t> key_index;  // duplicate detection in O(1)
    bool have_key = false;
    std::string key;
    SourceLoc key_loc;
  };

  void check_tag(const YAML::Mark& mark, const std::string& tag) const {
    if (tag != "?" && tag != "!" && !tag.empty())
      fail(loc(mark), "explicit YAML tags ('" + tag +
                          "') are not supported (expected plain "
                          "values; quote a string instead)");
  }

  void start(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
             YNode::Kind kind) {
    check_tag(mark, tag);
    if (static_cast<int>(stack_.size()) + 1 > limits_.max_depth)
      fail(loc(mark), "nesting deeper than " + std::to_string(limits_.max_depth) + " levels");
    Frame f;
    f.node.kind = kind;
    f.node.loc = loc(mark);
    f.anchor = anchor;
    f.is_map = kind == YNode::Kind::map;
    stack_.push_back(std::move(f));
  }

  void finish() {
    Frame f = std::move(stack_.back());
    stack_.pop_back();
    add(std::move(f.node), f.anchor);
  }

  // Nodes in `n` (stopping early past `cap`), and its container depth.
  static int count_nodes(const YNode& n, int level, int& depth, int cap) {
    int count = 1;
    if (n.is_map() || n.is_seq()) depth = std::max(depth, level);
    for (const MapEntry& e : n.entries) {
      if (count > cap) break;
      count += 1 + count_nodes(e.value, level + 1, depth, cap - count);
    }
    for (const YNode& c : n.items) {
      if (count > cap) break;
      count += count_nodes(c, level + 1, depth, cap - count);
    }
    return count;
  }

  void add(YNode n, YAML::anchor_t anchor) {
    if (anchor != 0) anchors_[anchor] = n;
    if (stack_.empty()) {
      root_ = std::move(n);
      return;
    }
    Frame& top = stack_.back();
    if (!top.is_map) {
      top.node.items.push_back(std::move(n));
      return;
    }
    if (!top.have_key) {
      if (!n.is_scalar())
        fail(n.loc, std::string("a key must be a plain name (expected a scalar key, got ") +
                        (n.is_null()  ? "an empty key"
                         : n.is_map() ? "a map"
                                      : "a list") +
                        ")");
      auto [it, fresh] = top.key_index.emplace(n.text, top.node.entries.size());
      if (!fresh)
        fail(n.loc, "duplicate key '" + n.text + "' (first written at " +
                        top.node.entries[it->second].key_loc.str() + "; expected each key once)");
      top.key = n.text;
      top.key_loc = n.loc;
      top.have_key = true;
      return;
    }
    top.node.entries.push_back(MapEntry{std::move(top.key), top.key_loc, std::move(n)});
    top.have_key = false;
  }

  std::string label_;
  bool file_positions_;
  ParseLimits limits_;
  const std::string* text_;
  std::vector<Frame> stack_;
  std::map<YAML::anchor_t, YNode> anchors_;
  YNode root_;
  int documents_ = 0;
  int alias_nodes_ = 0;
};

// Tabs in indentation and control characters, which yaml-cpp handles inconsistently.
void prescan(const std::string& text, const TreeBuilder& b, bool file_positions,
             const std::string& label) {
  int line = 1, col = 1;
  bool in_indent = true;
  int tab_col = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    SourceLoc here = file_positions ? SourceLoc{label, line, col} : SourceLoc{label, 0, 0};
    if (c == '\n') {
      ++line;
      col = 1;
      in_indent = true;
      tab_col = 0;
      continue;
    }
    if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "0x%02x", c);
      b.fail(here,
             std::string("control character ") + buf + " is not allowed (expected printable text)");
    }
    if (in_indent) {
      if (c == '\t') {
        if (tab_col == 0) tab_col = col;
      } else if (c != ' ' && c != '\r') {
        if (tab_col > 0 && c != '#')
          b.fail(file_positions ? SourceLoc{label, line, tab_col} : here,
                 "tab character used for indentation (expected spaces)");
        in_indent = false;
      }
    }
    ++col;
  }
}

}  // namespace

YNode parse_yaml(const std::string& text, const std::string& label, bool file_positions,
                 const ParseLimits& limits, bool* had_document) {
  TreeBuilder builder(label, file_positions, limits, &text);
  if (text.size() > limits.max_bytes)
    builder.fail(SourceLoc{label, file_positions ? 1 : 0, file_positions ? 1 : 0},
                 "larger than " + std::to_string(limits.max_bytes) + " bytes (expected at most " +
                     std::to_string(limits.max_bytes / 1024) + " KiB)");
  prescan(text, builder, file_positions, label);
  std::istringstream in(text);
  try {
    YAML::Parser parser(in);
    while (parser.HandleNextDocument(builder)) {
    }
  } catch (const YAML::Exception& e) {
    builder.fail(builder.loc(e.mark), "invalid YAML: " + e.msg);
  }
  if (had_document) *had_document = builder.documents() > 0;
  return builder.take_root();
}

void merge_into(YNode& base, const YNode& over) {
  if (!base.is_map() || !over.is_map()) {
    base = over;
    return;
  }
  std::unordered_map<std::string, size_t> index;
  for (size_t i = 0; i < base.entries.size(); ++i) index.emplace(base.entries[i].key, i);
  for (const MapEntry& e : over.entries) {
    auto it = index.find(e.key);
    if (it != index.end()) {
      merge_into(base.entries[it->second].value, e.value);
    } else {
      index.emplace(e.key, base.entries.size());
      base.entries.push_back(e);
    }
  }
}

std::string flow_text(const YNode& node) {
  switch (node.kind) {
    case YNode::Kind::null:
      return "~";
    case YNode::Kind::scalar:
      return node.text;
    case YNode::Kind::seq: {
      std::string s = "[";
      for (size_t i = 0; i < node.items.size(); ++i) {
        if (i) s += ',';
        s += flow_text(node.items[i]);
      }
      return s + "]";
    }
    case YNode::Kind::map: {
      std::string s = "{";
      for (size_t i = 0; i < node.entries.size(); ++i) {
        if (i) s += ',';
        s += node.entries[i].key;
        s += ':';
        s += flow_text(node.entries[i].value);
      }
      return s + "}";
    }
  }
  return {};
}

}  // namespace phrisim::scenario_detail
