// Provenance on demand: why an answer of a query holds, with its evidence from the trace
// (`cramq query --why`, docs/query-language.md "Why").
//
// Nothing is recorded while a query runs. explain() takes the answers a run() returned and, for each
// one asked about, binds the rule head to the answer and looks for one witness of the rule body: the
// body is compiled as a query of its own by the same QueryEngine (same compiler, same SQL dialect),
// with the head's values as constants, returning every body variable. It then explains each positive
// literal of a user predicate the same way, down to stored facts of the built-in predicates, up to
// WhyOptions::depth rules deep.
//
// Well-founded: a witness whose literal is already being explained further up the same branch (a
// circular proof of a recursive predicate) is skipped and the next witness of that body is tried, so
// every branch of a proof is finite and no fact is derived from itself.
//
// Contracts: nothing throws or prints; `db` is the database the engine reads (its connection is read
// with plain SELECTs for the evidence: task paths, occasion intervals, episode logs). Not
// thread-safe (the engine is not).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cramq/core/status.h"
#include "cramq/datalog/engine.h"
#include "cramq/store/database.h"

namespace cramq::datalog {

struct WhyOptions {
  int depth = 4;                       // rules deep below the answer; deeper literals are not expanded
  std::optional<std::string> pattern;  // explain only answers matching this atom (see matches_pattern)
  std::size_t group_rows = 10;         // an aggregate lists at most this many rows of its group
  std::size_t witnesses = 32;          // rows of a body tried for a well-founded witness
};

// One line of evidence about a stored fact: `task  set-table/transport#2/place`.
struct Evidence {
  std::string key;
  std::string value;
};

struct ProofNode {
  enum class Kind {
    kAnswer,      // the root: the answer row, its children the query's body
    kRule,        // a user predicate derived by `rule` (children: its body, instantiated)
    kFact,        // a fact written in the program or loaded with --facts
    kStored,      // a built-in literal satisfied by a stored fact (`evidence` says which)
    kComputed,    // a built-in computed from bound values (Distance, PositionX, ...)
    kNegation,    // `not A` is true: A has no match (`evidence` says what was looked at)
    kComparison,  // a comparison that holds for the bound values
    kAggregate,   // an aggregate head: the group's rows (children) and the value
    kNotExpanded  // deeper than WhyOptions::depth
  };
  Kind kind = Kind::kStored;
  std::string literal;       // the literal with the witness's values, in the paper's notation
  std::string predicate;     // `UnachievedGoalError/1`, `TaskGoal/2`, `Subtask+/2`; a comparison's operator
  std::vector<Value> args;   // the instantiated arguments (raw ids), as far as the values are known
  std::int64_t episode = 0;  // episodes.episode the literal was proven in (0: none)
  std::string rule;          // kRule, kFact: the clause as written
  std::string rule_file;     // where the clause is written
  int rule_line = 0;
  int rule_index = -1;  // kRule, kFact: the clause's index among the predicate's clauses, in load order
  // kRule, kAnswer, kAggregate rows: the witness, every named variable of the body with its value.
  std::vector<std::pair<std::string, Value>> bindings;
  std::vector<Evidence> evidence;
  std::vector<ProofNode> children;
};

struct Explanation {
  std::vector<Value> row;  // the answer, as run() returned it
  ProofNode proof;
  int witness_queries = 0;    // the rule bodies run to find this proof
  std::int64_t vm_steps = 0;  // their SQLite VM steps (QueryResult::vm_steps), a load-free cost
};

// Explains `result`'s rows (a run() of `program` on `engine`) that match options.pattern (all without
// one). A row with no witness (the database changed, or a value that cannot be matched back, such as
// a program-only term) gets a proof whose root has no children and an evidence line saying so.
Result<std::vector<Explanation>> explain(QueryEngine& engine, store::Database& db, std::string_view program,
                                         std::string_view source_name, const RunOptions& run_options,
                                         const QueryResult& result, const WhyOptions& options);

// Whether `row` (episode first) matches `pattern`, an atom whose arguments are matched against the
// answer's columns after the episode, left to right: `_` and variables match anything, a constant or
// a compound pattern matches a value whose text is that term (`Achieve(ObjectPlacedAt(Cup1, _))`).
// The atom's name is not compared (write the queried predicate's). InvalidArgument if it does not
// parse as one atom.
Result<bool> matches_pattern(std::string_view pattern, const std::vector<Value>& row);

// One proof as an indented tree (two spaces a level), without the `answer N:` line.
std::string render_proof_text(const ProofNode& proof);
// The explanations as an indented tree (two spaces a level), for a terminal.
std::string render_why_text(const std::vector<Explanation>& explanations);
// The explanations as JSON: stable key order and one value per line, so that two runs diff cleanly.
std::string render_why_json(const QueryResult& result, const std::vector<Explanation>& explanations);

}  // namespace cramq::datalog
