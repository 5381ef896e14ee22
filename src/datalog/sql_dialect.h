// SqlDialect: everything the lowering needs to know about the SQL it writes that is not standard SQL.
// Implemented for SQLite (sqlite_dialect.cpp) and PostgreSQL (postgres_dialect.cpp); nothing else in
// the compiler knows which one it writes for (docs/query-language.md, "Lowering").
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "program.h"

namespace cramq::datalog {

enum class PoseFunction { kDistance, kPositionX, kPositionY, kPositionZ, kYaw };

class SqlDialect {
 public:
  virtual ~SqlDialect() = default;
  // A bound parameter, 1-based.
  virtual std::string param(int index) const = 0;
  // A table of the session's scratch schema, where the iteration driver writes.
  virtual std::string temp_table(const std::string& name) const = 0;
  // `name` (temp_table()'s) with the columns ep, c0.. of these types.
  virtual std::string create_temp_table(const std::string& name, const std::vector<Type>& types) const = 0;
  virtual std::string drop_temp_table(const std::string& name) const = 0;
  // The engine's temp tables of a run's program-only terms and their arguments (kProgramTermsTable,
  // kProgramTermArgsTable; columns term, kind, functor, arity, ival, fval, text and term, pos, arg).
  virtual std::string create_program_terms_table() const = 0;
  virtual std::string create_program_term_args_table() const = 0;
  // A recursive CTE takes one recursive SELECT after its base (PostgreSQL), not several (SQLite): a
  // predicate with more is computed by the iteration driver.
  virtual bool one_recursive_select() const = 0;
  // The keyword that starts a CTE list that may contain recursive CTEs.
  virtual std::string with_recursive() const = 0;
  // `e` as a floating-point value (for `/`).
  virtual std::string to_real(const std::string& e) const = 0;
  // A pose function over pose values (a -poses.pose or a pose term id); NULL for a non-pose.
  // The same SQL on every backend: cramq_distance, cramq_position and cramq_yaw are cramq's own functions,
  // registered on each SQLite connection and installed with the PostgreSQL schema.
  std::string pose_function(PoseFunction f, const std::string& p, const std::string& q) const;
  // The median of `e` over a group (standard SQL has none: SQLite gets cramq_median, PostgreSQL
  // percentile_cont(0.5)).
  virtual std::string median(const std::string& e) const = 0;
  // `condition`, with a hint to the planner that it holds for `share` (0..1) of the rows it is tested on.
  virtual std::string with_share(const std::string& condition, double share) const = 0;
  // The most tables one SELECT may join (SQLite: 64); 0 when the server sets no limit.
  virtual std::size_t max_join_tables() const = 0;
  // Whether `poses` finds the samples of one episode and frame that hold during a time range from
  // `t <= end AND begin < t_end` in one seek (SQLite's poses virtual table, over blocks of samples);
  // else the sample holding a time is the latest at or before it, a correlated
  // `ORDER BY t DESC LIMIT 1` on the (episode, frame, t) index (PostgreSQL's plain table).
  virtual bool poses_seek_by_interval() const = 0;
};

std::unique_ptr<SqlDialect> make_sqlite_dialect();
std::unique_ptr<SqlDialect> make_postgres_dialect();

}  // namespace cramq::datalog
