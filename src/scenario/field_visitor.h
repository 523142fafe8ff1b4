// The visitor the scenario's field table (fields.cc) is written against, in the spirit of
// Drake's Serialize(Archive*): the table names each key once -- its member, type, default
// (the spec struct's member initialiser), unit, range and doc -- and each visitor derives one
// thing from it: the loader (convert.cc), the YAML emitter and the field-by-field difference
// (emit.cc), the key schema (schema.cc) and the key tables of docs/scenarios.md (doc.cc).
// No key name is written outside fields.cc.
#pragma once
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/problem.h"
#include "common/reference.h"
#include "common/types.h"
#include "controllers/game.h"

namespace phrisim::scenario_detail {

struct YNode;

enum class Range { any, positive, nonneg, open01 };
enum class Inf { no, allowed };  // whether a number key accepts .inf
enum class Definite { spd, psd };

// What a value in `r` is, for messages: "a number", "> 0", ">= 0", "in (0, 1)".
inline const char* range_text(Range r) {
  switch (r) {
    case Range::any:
      return "a number";
    case Range::positive:
      return "> 0";
    case Range::nonneg:
      return ">= 0";
    case Range::open01:
      return "in (0, 1)";
  }
  return "";
}

// A key's unit ("" when it has none) and notes beyond its type, default and range.
struct Doc {
  const char* unit = "";
  const char* note = "";
  const char* default_text = nullptr;  // the doc's default when the value alone cannot say it
};

// The size of a dof-dependent value: `rows` = per_dof * plant.dof, and the words that say why
// ("plant.dof = 2"), for messages.
struct Size {
  int rows = 1;
  int per_dof = 1;
  std::string why;
};

// What a check in the table may ask of the loader: the node written for a key of the section
// being checked (nullptr when absent), any node by its path from the top, and a way to fail at
// a node (nullptr: the section, else the file's top).
class CheckContext {
 public:
  virtual const YNode* node(const char* key) const = 0;
  virtual const YNode* section_node() const = 0;
  virtual const YNode* node_at(std::initializer_list<const char*> path) const = 0;
  virtual const YNode* root_node() const = 0;
  [[noreturn]] virtual void fail(const YNode* at, const std::string& what) const = 0;
  // A room's check() of the spec it owns, written at `section` (a dotted path from the top, ""
  // for the top): fails at the first problem, at the node its key path names (relative to
  // `section`; else its `or_keys`, else the nearest written node on the way). A message that
  // starts with a key of the section gets it qualified ("video.width must be even"), any other
  // is prefixed "SECTION: "; at the top it is shown as written. Nothing when `problems` is empty.
  void report(const std::string& section, const Problems& problems) const;
  // The first non-null of `nodes` (the node to blame for a constraint between keys).
  static const YNode* first_of(std::initializer_list<const YNode*> nodes) {
    for (const YNode* n : nodes)
      if (n) return n;
    return nullptr;
  }

 protected:
  ~CheckContext() = default;
};

class FieldVisitor {
 public:
  virtual ~FieldVisitor() = default;

  // A map of further keys; `body` visits them.
  virtual void section(const char* key, const Doc& doc, const std::function<void()>& body) = 0;
  // A section that is off unless written (`on`); emitted only when on.
  virtual void optional_section(const char* key, bool& on, const Doc& doc,
                                const std::function<void()>& body) = 0;
  // A key the loader handles before the table (extends, sweep): in the schema and the doc only.
  virtual void loader_key(const char* key, const char* type, const Doc& doc) = 0;

  virtual void number(const char* key, double& x, Range r, Inf inf, const Doc& doc) = 0;
  virtual void optional_number(const char* key, std::optional<double>& x, Range r,
                               const Doc& doc) = 0;
  virtual void integer(const char* key, int& x, int lo, int hi, const Doc& doc) = 0;
  virtual void seed(const char* key, uint64_t& x, const Doc& doc) = 0;
  virtual void boolean(const char* key, bool& x, const Doc& doc) = 0;
  virtual void text(const char* key, std::string& x, const Doc& doc) = 0;
  // A file path: relative to the file it is written in (a --set value: to the working
  // directory), stored absolute.
  virtual void path(const char* key, std::string& x, const Doc& doc) = 0;
  virtual void choice(const char* key, std::string& x, std::initializer_list<const char*> values,
                      const Doc& doc) = 0;
  virtual void game(const char* key, ControllerType& x, const Doc& doc) = 0;
  virtual void optional_game(const char* key, std::optional<ControllerType>& x, const Doc& doc) = 0;
  // A size.rows square matrix: a scalar (times I), a diagonal list or a list of rows. Default
  // (when not written): diag(pos (n times), vel (n times)) for 2n x 2n, pos * I for n x n.
  virtual void matrix(const char* key, Mat& m, const Size& size, Definite d, double pos, double vel,
                      const Doc& doc) = 0;
  // A list of size.rows numbers; default [pos (n times), 0 (n times)].
  virtual void state_vector(const char* key, Vec& v, const Size& size, double pos,
                            const Doc& doc) = 0;
  // A state vector as state_vector, or a moving reference {kind: sine | multisine | min_jerk |
  // table, ...} (common/reference.h): `traj` is set and `v` is its state at t = 0.
  virtual void reference(const char* key, Vec& v, std::optional<RefTrajectory>& traj,
                         const Size& size, double pos, const Doc& doc) = 0;
  // [[t, matrix], ...] (each a matrix as `matrix` reads it) with times in `times` strictly
  // increasing; emitted only when non-empty.
  virtual void matrix_schedule(const char* key, std::vector<std::pair<double, Mat>>& x,
                               const Size& size, Definite d, const char* value_name, Range times,
                               const Doc& doc) = 0;
  // [[t, vector], ...] with times in `times` strictly increasing; emitted only when non-empty.
  virtual void vector_schedule(const char* key, std::vector<std::pair<double, Vec>>& x,
                               const Size& size, const char* value_name, Range times,
                               const Doc& doc) = 0;
  // A number in `values`, or a schedule [[t, value], ...] (times in `times`, strictly
  // increasing); x is then the first value. `map_hint` is added when a map is written.
  virtual void number_or_schedule(const char* key, double& x,
                                  std::vector<std::pair<double, double>>& schedule, Range values,
                                  Range times, const char* map_hint, const Doc& doc) = 0;
  // A non-empty list of numbers (`what`: what the list holds, for messages).
  virtual void number_list(const char* key, std::vector<double>& x, const char* what,
                           const Doc& doc) = 0;
  // A matrix kept row by row in `x`: read as a list of rows [[...], ...] (interface.md) or as
  // one flat list; written, documented and compared as number_list (the flat form).
  virtual void number_rows(const char* key, std::vector<double>& x, const char* what,
                           const Doc& doc) {
    number_list(key, x, what, doc);
  }
  // A list of size.rows distinct names out of `names` (`item`: what one is called).
  virtual void name_list(const char* key, std::vector<std::string>& x,
                         std::initializer_list<const char*> names, const Size& size,
                         const char* item, const Doc& doc) = 0;

  // Keys added after the first goldens: like number_or_schedule, boolean and optional_number,
  // but the resolved YAML leaves them out while they hold their default, so a scenario that
  // does not write them resolves to the same bytes as before they existed.
  virtual void quiet_number_or_schedule(const char* key, double& x,
                                        std::vector<std::pair<double, double>>& schedule,
                                        double default_value, Range values, Range times,
                                        const Doc& doc) {
    (void)default_value;
    number_or_schedule(key, x, schedule, values, times, "", doc);
  }
  virtual void quiet_boolean(const char* key, bool& x, const Doc& doc) { boolean(key, x, doc); }
  virtual void quiet_choice(const char* key, std::string& x,
                            std::initializer_list<const char*> values, const char* default_value,
                            const Doc& doc) {
    (void)default_value;
    choice(key, x, values, doc);
  }

  // A constraint between keys, checked by the loader right here (after the keys above it).
  virtual void check(const std::function<void(const CheckContext&)>& /*fn*/) {}
};

}  // namespace phrisim::scenario_detail
