// Terms of the database as Datalog constants, for explanations (provenance.h): a stored term read
// back as an Expr (atoms, numbers, strings, compounds), and an answer value as the constant text a
// witness query substitutes for a bound variable.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "ast.h"
#include "cached_statements.h"
#include "cramq/datalog/engine.h"
#include "term_catalog.h"

namespace cramq::datalog {

class TermReader {
 public:
  // Reads through `session` (SQLite or PostgreSQL), which must outlive the reader.
  explicit TermReader(SqlSession& session) : statements_(session), catalog_(session, shares_) {}
  TermReader(const TermReader&) = delete;
  TermReader& operator=(const TermReader&) = delete;

  // The stored term `id` as a ground Expr; nothing for designators, poses and program-only terms,
  // which have no constant syntax the catalog would map back to the same id.
  std::optional<Expr> expr(std::int64_t id);
  // The id of a stored ground term (by structure: functor, arity and argument ids), or nothing.
  std::optional<std::int64_t> id(const Expr& ground);
  // The Datalog constant that denotes `v` in a program (`Cup1`, `41230000000ns`, `12` for a task),
  // or nothing when it has none (then the variable stays a variable and the witness is filtered).
  std::optional<std::string> constant(const Value& v);

 private:
  CachedStatements statements_;
  ColumnShares shares_;          // empty: the catalog is used only to find terms by key
  DatabaseTermCatalog catalog_;  // after shares_, which it borrows
  std::map<std::int64_t, std::optional<Expr>> cache_;
};

// Whether `name` lexes as an atom or functor (a Capitalized identifier), so that its text reads back.
bool is_plain_symbol(const std::string& name);

}  // namespace cramq::datalog
