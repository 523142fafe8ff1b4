// The scenario's field table: every key, once (fields.cc). See field_visitor.h for what each
// visitor derives from it, and docs/architecture.md for how to add a key.
#pragma once
#include "scenario/field_visitor.h"
#include "scenario/scenario.h"

namespace phrisim::scenario_detail {

// Visits every key of `s`, sections in file order. The loader visits a default Scenario (with
// `name` set to the file's default) and fills it in; the other visitors only read.
void visit_scenario(FieldVisitor& v, Scenario& s);

// The keys the loader handles itself, before the table (loader.cc).
extern const char* const kExtendsKey;
extern const char* const kSweepKey;

}  // namespace phrisim::scenario_detail
