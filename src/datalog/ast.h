// The Datalog AST: what the parser produces and every later pass reads. Nodes carry source spans
// (byte offsets into a Source) so that diagnostics can point at them.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace cramq::datalog {

// One program text. Sources are owned by a SourceSet and never move, so spans stay valid.
struct Source {
  std::string name;
  std::string text;
};

struct Span {
  int source = -1;  // index into the SourceSet; -1: synthesized, no location
  std::uint32_t begin = 0;
  std::uint32_t end = 0;  // exclusive
};

enum class ExprKind {
  kVar,        // lowercase identifier; `_` alone is kAnon
  kAnon,       // `_`
  kSymbol,     // Capitalized identifier: an atom constant
  kInt,        // 42
  kFloat,      // 2.5
  kString,     // "text"
  kTime,       // 2s, 150ms (ival holds nanoseconds)
  kWallTime,   // 2026-12-17T14:03:07Z (ival holds nanoseconds since the Unix epoch, UTC)
  kCompound,   // F(a, b)
  kArith,      // a + b, a - b, a * b, a / b (op), args[0], args[1]
  kAggregate,  // count(x), sum(x), min(x), max(x), avg(x); only as a head argument
};

struct Expr {
  ExprKind kind = ExprKind::kAnon;
  Span span;
  std::string name;  // variable name, symbol, functor, string contents, aggregate function
  std::int64_t ival = 0;
  double fval = 0.0;
  char op = 0;
  std::vector<Expr> args;

  bool is_ground() const;
};

struct Atom {
  std::string pred;
  bool closure = false;                // `P+`
  std::optional<std::string> episode;  // `P@e(...)`: the episode variable
  Span episode_span;
  bool has_parens = false;  // `P` alone vs `P()`
  std::vector<Expr> args;
  Span span;
  Span name_span;

  std::string display_name() const { return closure ? pred + "+" : pred; }
};

enum class LiteralKind { kAtom, kNegated, kCompare };

struct Literal {
  LiteralKind kind = LiteralKind::kAtom;
  Atom atom;       // kAtom, kNegated
  std::string op;  // kCompare: = != < <= > >=
  Expr lhs, rhs;   // kCompare
  Span span;
};

enum class ClauseKind { kRule, kFact, kQuery };

struct Clause {
  ClauseKind kind = ClauseKind::kRule;
  Atom head;  // kRule, kFact
  std::vector<Literal> body;
  Span span;
  std::string doc;  // the `%` comment lines right above the clause
};

struct Include {
  std::string name;
  Span span;
};

struct Program {
  std::vector<Clause> clauses;
  std::vector<Include> includes;
};

}  // namespace cramq::datalog
