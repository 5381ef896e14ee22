// A checker of the proofs `cramq query --why` gives (cramq/datalog/provenance.h), independent of the
// compiler: it reads the database with its own SQL and the cited rules with the parser only (no
// resolve, check, plan or lower), and verifies that
//  - each stored fact a proof cites is a row of the database (in the cited episode),
//  - each negated built-in fact is absent (for `not Holds(o, t)`: no interval of o contains t),
//  - each comparison holds for the cited values,
//  - each rule step is an instance of the cited rule: its head under the step's bindings is the
//    proven atom, and its children are the rule's body literals under the same bindings, in order,
//  - the root derives the answer (its arguments are the answer's), and
//  - no atom is proven from itself (no branch proves the same atom twice).
// Built-ins it has no SQL for are counted in `unchecked`, not passed silently.
#pragma once

#include <sqlite3.h>

#include <string>
#include <vector>

#include "cramq/datalog/provenance.h"

namespace cramq::testing {

struct ProofCheck {
  std::vector<std::string> problems;   // one line each: what is wrong, at which literal
  int facts_checked = 0;               // stored facts and negations verified by SQL
  int steps_checked = 0;               // rule, fact and aggregate-row steps verified against their clause
  std::vector<std::string> unchecked;  // built-ins without SQL here
};

ProofCheck check_proof(sqlite3* db, const datalog::Explanation& explanation);

}  // namespace cramq::testing
