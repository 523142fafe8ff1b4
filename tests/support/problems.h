// Reading what a room's check() returns (common/problem.h), for the check tests.
#pragma once
#include <gtest/gtest.h>

#include <initializer_list>
#include <string>

#include "common/problem.h"

namespace phrisim::support {

// The key of the first problem ("<none>" when there is none).
inline std::string key_of(const Problems& p) { return p.empty() ? "<none>" : p.front().key; }

// The key of the one problem `p` should hold, and that its message names none of `paths` (a
// room speaks of its spec's fields relative to its block; the loader adds the YAML path).
inline std::string only_key_of(const Problems& p, std::initializer_list<const char*> paths) {
  EXPECT_EQ(p.size(), 1u);
  if (p.empty()) return "<none>";
  for (const char* path : paths)
    EXPECT_EQ(p[0].message.find(path), std::string::npos) << p[0].message;
  return p[0].key;
}

}  // namespace phrisim::support
