// What a room's check() finds wrong with its spec: where (a key path relative to the room's
// section, e.g. "hysteresis", "axes[1]", "task.ref_h_schedule[0][0]"; "" for the section
// itself) and what, in the room's own words (keys named relative to the section). The scenario
// loader maps the key path to the FILE:LINE:COL the key was written at and shows the message
// as problem_text says; a room handed a spec built in code throws it (throw_problems).
#pragma once
#include <string>
#include <vector>

#include "common/error.h"

namespace phrisim {

struct Problem {
  std::string key;
  std::string message;
  std::vector<std::string> or_keys = {};  // to blame instead, in order, when `key` is not written
};
using Problems = std::vector<Problem>;

// The message as read at `section` (a dotted path; "" for the top, where it is shown as
// written): a message that starts with the first name of its key qualifies it in place
// ("width must be even" at video: "video.width must be even"), any other is prefixed
// ("controller: sharing needs ...").
inline std::string problem_text(const std::string& section, const Problem& p) {
  if (section.empty()) return p.message;
  const std::string first = p.key.substr(0, p.key.find_first_of(".["));
  const bool leads = !first.empty() && p.message.compare(0, first.size(), first) == 0 &&
                     (p.message.size() == first.size() ||
                      std::string(" .:[").find(p.message[first.size()]) != std::string::npos);
  return leads ? section + (p.message[0] == '[' ? "" : ".") + p.message
               : section + ": " + p.message;
}

// Throws InputError(problem_text(section, first problem)) when there is a problem.
inline void throw_problems(const std::string& section, const Problems& problems) {
  if (!problems.empty()) throw InputError(problem_text(section, problems.front()));
}

// For a room that names its spec in its own words, not by a key path (the controllers:
// "switching rule"): throws InputError("WHAT: MESSAGE") when there is a problem.
inline void throw_problems_of(const std::string& what, const Problems& problems) {
  if (!problems.empty()) throw InputError(what + ": " + problems.front().message);
}

}  // namespace phrisim
