// Answer values -> text: the SQL value of one result column, with the column's type, becomes a
// Value in the paper's notation (terms from `terms.text`, poses from `poses`, episode names). The
// texts are cached by id for the renderer's lifetime (an id's text never changes in a read-only
// database); the lookups are prepared once, since a run renders thousands of distinct values.
// Not thread-safe; borrows the session, which must outlive it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "cramq/datalog/engine.h"
#include "program.h"
#include "sql_session.h"
#include "term_catalog.h"

namespace cramq::datalog {

class ValueRenderer {
 public:
  // `task_ids`: tasks print as `Task#N` (row ids) instead of their paths (tasks.path).
  ValueRenderer(SqlSession& session, bool task_ids) : session_(session), task_ids_(task_ids) {}
  ValueRenderer(const ValueRenderer&) = delete;
  ValueRenderer& operator=(const ValueRenderer&) = delete;

  // Column `col` of the current row of `row`, read as `type`. Program-only terms (ids the catalog
  // made for this run) are rendered from the catalog. Internal error for a time beyond 64-bit
  // nanoseconds: SQLite turns an integer overflow (`d = u - t` on extreme times) into a float, where
  // PostgreSQL stops with "bigint out of range"; such a value is reported, never rounded into
  // another time.
  Result<Value> render(const SqlStatement& row, int col, Type type, const DatabaseTermCatalog& catalog);

 private:
  const std::string& term_text(std::int64_t id, const DatabaseTermCatalog& catalog);
  const std::string& episode_name(std::int64_t id);
  const std::string& task_text(std::int64_t id);
  // `st` prepared from `sql` (a lookup with one integer parameter) and run for `id`; nullptr when it
  // cannot be prepared or has no row.
  SqlStatement* lookup(std::unique_ptr<SqlStatement>& st, const std::string& sql, std::int64_t id);

  SqlSession& session_;
  bool task_ids_ = false;
  // Node-based, so the references returned stay valid while more are added.
  std::unordered_map<std::int64_t, std::string> episode_names_;
  std::unordered_map<std::int64_t, std::string> term_texts_;
  std::unordered_map<std::int64_t, std::string> task_texts_;
  std::unique_ptr<SqlStatement> term_lookup_;
  std::unique_ptr<SqlStatement> pose_lookup_;
  std::unique_ptr<SqlStatement> episode_lookup_;
  std::unique_ptr<SqlStatement> task_lookup_;
};

// The order answers are printed in: column by column, numbers and times by value, everything else by
// the rendered text.
bool row_less(const std::vector<Value>& a, const std::vector<Value>& b);

}  // namespace cramq::datalog
