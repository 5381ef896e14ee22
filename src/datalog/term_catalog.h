// The engine's TermCatalog: finds a program's ground terms in the database's `terms` table by their
// hash-cons key (kind, payload, argument ids), and gives terms the database does not hold program-only
// ids, which live in temp tables for the duration of one run.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <memory>

#include "lower.h"
#include "sql_session.h"

namespace cramq::datalog {

// A database's column_values (each few-valued term column's share of rows per value), read once per
// engine: an import writes them, a query only reads them.
class ColumnShares {
 public:
  // Absent from databases imported before column_values existed: then nothing is known.
  void load(SqlSession& session);
  // The share of `table.column`'s rows that hold `id`; 0 for a value not recorded in a recorded
  // column; -1 when the column is not recorded.
  double share(const std::string& table, const std::string& column, std::int64_t id) const;

 private:
  std::map<std::string, std::map<std::int64_t, double>> shares_;  // "table.column" -> value -> share
};

// Over the database of `session`, which must outlive it.
class DatabaseTermCatalog final : public TermCatalog {
 public:
  DatabaseTermCatalog(SqlSession& session, const ColumnShares& shares) : session_(session), shares_(shares) {}
  DatabaseTermCatalog(const DatabaseTermCatalog&) = delete;
  DatabaseTermCatalog& operator=(const DatabaseTermCatalog&) = delete;
  std::int64_t id(const Expr& ground) override;
  void mark_stored(const Expr& ground) override {
    if (id(ground) >= kProgramTermBase) stored_program_term_ = true;
  }
  bool has_program_terms() const override { return stored_program_term_; }
  double share(const std::string& table, const std::string& column, std::int64_t id) override {
    return shares_.share(table, column, id);
  }

  struct ProgramTerm {
    std::int64_t id = 0;
    int kind = 1;
    std::string functor;
    int arity = 0;
    std::int64_t ival = 0;
    bool has_fval = false;
    double fval = 0.0;
    std::string text;
    std::vector<std::int64_t> args;
  };
  const std::vector<ProgramTerm>& program_terms() const { return program_; }
  // The rendered text of a program-only term id, or nullptr.
  const std::string* text(std::int64_t id) const;

 private:
  std::int64_t lookup(const Expr& e, const std::vector<std::int64_t>& args);
  SqlSession& session_;
  std::unique_ptr<SqlStatement> by_key_;
  bool by_key_failed_ = false;
  std::map<std::string, std::int64_t> cache_;
  std::vector<ProgramTerm> program_;
  bool stored_program_term_ = false;
  const ColumnShares& shares_;
};

}  // namespace cramq::datalog
