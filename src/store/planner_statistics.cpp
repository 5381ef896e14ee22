// Database::update_planner_statistics: exact sqlite_stat1 rows for every table,
// the share of rows of each value of the few-valued indexed columns (column_values) and the counts per
// term shape (term_shapes); and
// Database::compact, the other step that readies a database for queries.
#include <sqlite3.h>

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "cramq/store/database.h"
#include "cramq/store/statement.h"

namespace cramq::store {

namespace {

// Columns with at most this many values get their per-value shares recorded.
constexpr std::size_t kFewValues = 64;

// The term-id columns that lead an index (src/store/schema.sql), the columns a query compares with a
// constant term (`TaskOutcome(t, Failed)`, `FailureClass(f, ObjectNotFound)`). Ids of rows
// (episode, task, designator) are left out: no query names one as a constant.
constexpr std::pair<const char*, const char*> kTermColumns[] = {{"tasks", "name"},
                                                                {"tasks", "goal"},
                                                                {"tasks", "outcome"},
                                                                {"task_status", "status"},
                                                                {"failures", "class"},
                                                                {"fluents", "value"},
                                                                {"designator_properties", "property"},
                                                                {"designator_values", "value"},
                                                                {"occasions", "term"},
                                                                {"events", "term"}};

std::string quoted(const std::string& name) {
  return "\"" + name + "\"";
}

Result<std::vector<std::string>> column_strings(sqlite3* db, const std::string& sql, int column) {
  Statement stmt;
  CRAMQ_RETURN_IF_ERROR(stmt.prepare(db, sql));
  std::vector<std::string> out;
  while (true) {
    Result<bool> row = stmt.step();
    if (!row) return row.status();
    if (!*row) break;
    out.push_back(stmt.column_text(column));
  }
  return out;
}

// SQLite's statistics hold one number per index column: rows / distinct values, the mean over values.
// A skewed column's mean is its common value's: tasks.outcome has 278,000 Done, 6,600 Evaporated and
// 2,600 Failed in 1,000 episodes, so `TaskOutcome(t, Failed)` looks like a third of the table, and
// the planner scans instead. The engine reads these shares and tells the planner each constant's
// share with likelihood() (src/datalog/lower_builtins.cpp).
Status record_value_shares(Database& database) {
  sqlite3* db = database.handle();
  CRAMQ_RETURN_IF_ERROR(database.exec("DELETE FROM column_values"));
  Statement insert;
  CRAMQ_RETURN_IF_ERROR(insert.prepare(db, "INSERT INTO column_values VALUES (?1, ?2, ?3, ?4, ?5)"));
  std::map<std::string, double> table_rows;  // counted once per table, not once per column
  for (const auto& [table, column] : kTermColumns) {
    Statement groups;
    CRAMQ_RETURN_IF_ERROR(groups.prepare(db, "SELECT " + quoted(column) + ", count(*) FROM " + quoted(table) +
                                                 " WHERE " + quoted(column) + " IS NOT NULL GROUP BY 1"));
    std::vector<std::pair<std::int64_t, std::int64_t>> counts;
    std::int64_t total = 0;
    bool few = true;
    while (true) {
      Result<bool> row = groups.step();
      if (!row) return row.status();
      if (!*row) break;
      if (counts.size() == kFewValues) {
        few = false;  // many values: the mean will do
        break;
      }
      counts.emplace_back(groups.column_int(0), groups.column_int(1));
      total += groups.column_int(1);
    }
    groups.reset();
    if (!few || counts.size() < 2) continue;
    auto known = table_rows.find(table);
    if (known == table_rows.end()) {
      Result<std::vector<std::string>> rows = column_strings(db, "SELECT count(*) FROM " + quoted(table), 0);
      if (!rows) return rows.status();
      known = table_rows.emplace(table, rows->empty() ? 0.0 : std::stod((*rows)[0])).first;
    }
    const double all = known->second;
    if (all <= 0) continue;
    for (const auto& [value, n] : counts) {
      insert.bind(1, std::string_view(table));
      insert.bind(2, std::string_view(column));
      insert.bind(3, value);
      insert.bind(4, n);
      insert.bind(5, static_cast<double>(n) / all);
      CRAMQ_RETURN_IF_ERROR(insert.run());
    }
  }
  return Status::ok();
}

// term_shapes: per compound shape (functor/arity, and the first argument's when it is a compound) the
// terms, task goals and occasions of that shape, for the query planner's estimates of term patterns.
Status record_term_shapes(Database& database) {
  CRAMQ_RETURN_IF_ERROR(database.exec("DELETE FROM term_shapes"));
  return database.exec(
      "INSERT INTO term_shapes "
      "SELECT t.functor, t.arity, COALESCE(i.functor, ''), COALESCE(i.arity, 0), count(*), "
      "sum((SELECT count(*) FROM tasks AS k WHERE k.goal = t.term)), "
      "sum((SELECT count(*) FROM occasions AS o WHERE o.term = t.term)), "
      "COALESCE(max((SELECT max(o.t_end - o.t_begin) FROM occasions AS o WHERE o.term = t.term AND "
      "o.t_end < 9223372036854775807)), 0) "
      "FROM terms AS t LEFT JOIN term_args AS a ON a.term = t.term AND a.pos = 0 "
      "LEFT JOIN terms AS i ON i.term = a.arg AND i.kind = 5 "
      "WHERE t.kind = 5 GROUP BY 1, 2, 3, 4");
}

// goal_closure_shapes: per shape of a task's goal (as in term_shapes), the task_closure rows below the
// tasks whose goal has it and above them, for the planner's Subtask+ fan-out from such a task: a task
// that grasps has many times the mean descendants of a task, a navigation far fewer. Created here, not
// by the schema, so that a database imported before it existed gets it with its next import (a
// statistics table may be absent; the planner then uses the means over all tasks).
Status record_goal_closure_shapes(Database& database) {
  CRAMQ_RETURN_IF_ERROR(database.exec(
      "CREATE TABLE IF NOT EXISTS goal_closure_shapes (functor TEXT NOT NULL, arity BIGINT NOT NULL, "
      "inner_functor TEXT NOT NULL, inner_arity BIGINT NOT NULL, descendants BIGINT NOT NULL, "
      "ancestors BIGINT NOT NULL, PRIMARY KEY (functor, arity, inner_functor, inner_arity))"));
  CRAMQ_RETURN_IF_ERROR(database.exec("DELETE FROM goal_closure_shapes"));
  return database.exec(
      "INSERT INTO goal_closure_shapes "
      "SELECT t.functor, t.arity, COALESCE(i.functor, ''), COALESCE(i.arity, 0), "
      "sum((SELECT count(*) FROM task_closure AS c WHERE c.ancestor = k.task)), "
      "sum((SELECT count(*) FROM task_closure AS c WHERE c.descendant = k.task)) "
      "FROM tasks AS k JOIN terms AS t ON t.term = k.goal "
      "LEFT JOIN term_args AS a ON a.term = t.term AND a.pos = 0 "
      "LEFT JOIN terms AS i ON i.term = a.arg AND i.kind = 5 "
      "WHERE t.kind = 5 GROUP BY 1, 2, 3, 4");
}

constexpr const char* kInsertIndexStatistics =
    R"(INSERT INTO index_statistics (tbl, idx, pos, rows, n_distinct)
WITH tbl AS (
  SELECT c.oid, c.relname,
         COALESCE((SELECT SUM(GREATEST(p.reltuples, 0)) FROM pg_inherits i JOIN pg_class p ON p.oid = i.inhrelid
                   WHERE i.inhparent = c.oid), GREATEST(c.reltuples, 0)) AS rows
  FROM pg_class c
  WHERE c.relkind IN ('r', 'p') AND c.relnamespace = current_schema()::regnamespace
    AND NOT c.relispartition)
SELECT t.relname, ic.relname, k.n, t.rows, s.n_distinct
FROM tbl t
JOIN pg_index x ON x.indrelid = t.oid
JOIN pg_class ic ON ic.oid = x.indexrelid
CROSS JOIN LATERAL unnest(x.indkey::smallint[]) WITH ORDINALITY AS k(attnum, n)
JOIN pg_attribute a ON a.attrelid = t.oid AND a.attnum = k.attnum
LEFT JOIN pg_stats s ON s.schemaname = current_schema() AND s.tablename = t.relname AND s.attname = a.attname
  AND s.inherited = (SELECT c.relkind = 'p' FROM pg_class c WHERE c.oid = t.oid))";

// index_statistics (PostgreSQL): per index of the cramq tables (a partitioned table's own, not its
// partitions'), the table's rows (summed over its partitions) and each index column's distinct values
// (pg_stats of the table; inherited = true for a partitioned one), in index column order: what the
// query engine rebuilds sqlite_stat1's numbers from. Copied here after ANALYZE because the engine
// opens a new session for every query, and pg_stats checks privileges column by column over that
// session's cold catalog: slower than the rest of a small query. Created here, not by the schema, as
// goal_closure_shapes.
Status record_index_statistics(Database& database) {
  CRAMQ_RETURN_IF_ERROR(
      database.exec("CREATE TABLE IF NOT EXISTS index_statistics (tbl TEXT NOT NULL, idx TEXT NOT NULL, "
                    "pos BIGINT NOT NULL, rows DOUBLE PRECISION NOT NULL, n_distinct DOUBLE PRECISION, "
                    "PRIMARY KEY (idx, pos))"));
  CRAMQ_RETURN_IF_ERROR(database.exec("DELETE FROM index_statistics"));
  return database.exec(kInsertIndexStatistics);
}

// sqlite_stat1, column_values and term_shapes of a SQLite database, in the caller's transaction.
Status refresh_sqlite_statistics(Database& database) {
  // Exact counts everywhere: sampled statistics read a prefix of each index, and a prefix is not a
  // sample (the NULL parents of the top-level tasks sort first in tasks_by_parent, and made every task
  // look like it had 500 children). The pose samples, most of the facts, are a 64th as many blocks.
  Result<std::vector<std::string>> tables =
      column_strings(database.handle(),
                     "SELECT name FROM sqlite_schema WHERE type = 'table' AND name NOT LIKE 'sqlite_%'", 0);
  if (!tables) return tables.status();
  CRAMQ_RETURN_IF_ERROR(database.exec("PRAGMA analysis_limit = 0"));
  for (const std::string& t : *tables) CRAMQ_RETURN_IF_ERROR(database.exec("ANALYZE " + quoted(t)));
  CRAMQ_RETURN_IF_ERROR(record_value_shares(database));
  CRAMQ_RETURN_IF_ERROR(record_term_shapes(database));
  return record_goal_closure_shapes(database);
}

}  // namespace

Status Database::update_planner_statistics() {
  if (backend() == Backend::kPostgres) {
    // The server's own statistics (pg_stats: row counts, distinct values, most common values and
    // their frequencies, copied into index_statistics) take the place of sqlite_stat1 and
    // column_values. term_shapes has no
    // counterpart there and is rewritten as on SQLite, in one transaction under a lock, so that
    // concurrent importers finishing at once do not insert the same rows.
    CRAMQ_RETURN_IF_ERROR(exec("ANALYZE"));
    CRAMQ_RETURN_IF_ERROR(exec("BEGIN; SELECT pg_advisory_xact_lock(7301851)"));
    Status status = record_term_shapes(*this);
    if (status) status = record_goal_closure_shapes(*this);
    if (status) status = record_index_statistics(*this);
    if (status) status = exec("COMMIT");
    if (!status) (void)exec("ROLLBACK");
    return status;
  }
  // One write transaction, taken at its start: two importers finishing at once would otherwise
  // interleave their DELETE and INSERT of column_values and term_shapes (a UNIQUE violation).
  CRAMQ_RETURN_IF_ERROR(exec("BEGIN IMMEDIATE"));
  Status status = refresh_sqlite_statistics(*this);
  if (status) status = exec("COMMIT");
  if (!status) (void)exec("ROLLBACK");
  return status;
}

Status Database::compact() {
  if (backend() == Backend::kPostgres) return exec("VACUUM ANALYZE");
  // VACUUM builds the new file in a temporary database: in a file, not in memory as an import's
  // other temporary data (Database::open), so that its memory stays the page cache's whatever the size.
  CRAMQ_RETURN_IF_ERROR(exec("PRAGMA temp_store = FILE"));
  Status vacuumed = exec("VACUUM");
  Status restored = exec(read_only() ? "PRAGMA temp_store = DEFAULT" : "PRAGMA temp_store = MEMORY");
  return vacuumed ? restored : vacuumed;
}

}  // namespace cramq::store
