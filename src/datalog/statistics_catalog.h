// What the planning pass knows about a database: table sizes and rows per index key from SQLite's
// sqlite_stat1 (PostgreSQL: pg_class.reltuples and pg_stats' n_distinct of the index columns), and per term
// shape the terms, task goals and occasions from term_shapes (both written by every import,
// src/store/planner_statistics.cpp). Read once per engine; planning only consults it, so the compiler runs no
// SQL while it plans or lowers.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace cramq::datalog {

class SqlSession;

class StatisticsCatalog {
 public:
  struct Shape {
    double terms = 0;
    double goal_tasks = 0;
    double occasions = 0;
    double max_duration = 0;  // ns
    // task_closure rows below / above the tasks whose goal has this shape (goal_closure_shapes; 0:
    // unknown).
    double descendants = 0;
    double ancestors = 0;
  };

  // Reads sqlite_stat1 and term_shapes; what a database lacks (an import before version 3, a database
  // never analysed) stays unknown and the planner's defaults stand in.
  void load(SqlSession& session);

  // Rows of `table`, or `fallback` when unknown.
  double rows(const std::string& table, double fallback) const;
  // Mean rows per distinct value of the first `columns` columns of `index` (sqlite_stat1), or `fallback`.
  double rows_per_key(const std::string& index, std::size_t columns, double fallback) const;
  // The counts of a compound shape; `inner_functor` "" for a first argument that is not a compound.
  const Shape* shape(const std::string& functor, std::size_t arity, const std::string& inner_functor,
                     std::size_t inner_arity) const;
  // The counts of every shape with this functor and arity (summed over first arguments).
  const Shape* shape(const std::string& functor, std::size_t arity) const;
  bool empty() const { return rows_.empty(); }

  static std::string shape_key(const std::string& functor, std::size_t arity,
                               const std::string& inner_functor, std::size_t inner_arity);

 private:
  std::map<std::string, double> rows_;
  std::map<std::string, std::vector<double>> per_key_;
  std::map<std::string, Shape> shapes_;  // shape_key -> counts; "f/n*" is the sum over inner shapes
};

}  // namespace cramq::datalog
