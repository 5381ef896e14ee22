// The witness of a rule body for explanations (provenance.h): the body, with the variables already
// known (the head's, from the answer being explained) replaced by constants, compiled and run as a
// query of its own by the same engine, returning every variable of the body.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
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
  // Counted for each search run: the queries and their SQLite VM steps.
  mutable int queries = 0;
  mutable std::int64_t vm_steps = 0;
};

// Up to `limit` witnesses of `c`'s body (after name_anonymous_variables) under `bound`, in the
// engine's answer order; each holds `bound` and every named variable of the body. `episode` is the
// implicit episode of the body (0: not tied to one).
Result<std::vector<Substitution>> find_witnesses(const WitnessSearch& search, const Clause& c,
                                                 const Substitution& bound, std::int64_t episode,
                                                 std::size_t limit);

// Witnesses of many answers of one clause from one run of its body: when a call explains many
// answers, compiling and running the body once per answer costs more than the query (each run
// compiles a program), so the body is run once with nothing bound and its rows are indexed by the
// values of the variables the answers bind. A body with more rows than `max_rows` is not indexed (the
// per-answer search is used instead).
class WitnessCache {
 public:
  explicit WitnessCache(std::size_t max_rows) : max_rows_(max_rows) {}
  // The witnesses of `c` under `bound` in `episode`, or nothing when the body is not indexed (then
  // the caller runs find_witnesses). An error of the body's run is returned as it is.
  std::optional<Result<std::vector<Substitution>>> lookup(const WitnessSearch& search, const Clause& c,
                                                          const Substitution& bound, std::int64_t episode,
                                                          std::size_t limit);

 private:
  struct Index {
    bool usable = false;
    bool episodic = false;  // rows carry the implicit episode, which is then part of the key
    std::map<std::string, std::vector<Substitution>> rows;
  };
  static std::string key(const Substitution& s, const std::vector<std::string>& names, std::int64_t episode);
  std::size_t max_rows_;
  std::map<std::pair<const Clause*, std::string>, Index> indexes_;  // by clause and bound names
};

}  // namespace cramq::datalog
