// The witness of a rule body for explanations (provenance.h): the body, with the variables already
// known (the head's, from the answer being explained) replaced by constants, compiled and run as a
// query of its own by the same engine, returning every variable of the body.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "ast.h"
#include "cramq/core/status.h"
#include "cramq/datalog/engine.h"
#include "program.h"
#include "provenance_terms.h"

namespace cramq::datalog {

// Variable of a clause -> its value. The implicit episode of the body is kImplicitEpisode.
using Substitution = std::map<std::string, Value>;

// `c` with each `_` of a positive atom made a named variable (`_w1`, `_w2`, ...), so that a witness
// says which value every positive literal matched. `_` in a negation stays: there it means "any".
Clause name_anonymous_variables(const Clause& c);

// Whether `a` reads the trace of one episode (a built-in over a trace table, or a user predicate
// tied to episodes), so that it shares the rule body's implicit episode.
bool is_episodic(const ResolvedProgram& program, const Atom& a);

struct WitnessSearch {
  QueryEngine* engine = nullptr;
  TermReader* terms = nullptr;
  const ResolvedProgram* program = nullptr;
  std::string rules;  // the explained program's rules (its query left out), prepended to each search
};

// Up to `limit` witnesses of `c`'s body (after name_anonymous_variables) under `bound`, in the
// engine's answer order; each holds `bound` and every named variable of the body. `episode` is the
// implicit episode of the body (0: not tied to one).
Result<std::vector<Substitution>> find_witnesses(const WitnessSearch& search, const Clause& c,
                                                 const Substitution& bound, std::int64_t episode,
                                                 std::size_t limit);

}  // namespace cramq::datalog
