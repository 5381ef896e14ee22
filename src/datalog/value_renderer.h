// Answer values -> text: the SQL value of one result column, with the column's type, becomes a
// Value in the paper's notation (terms from `terms.text`, poses from `poses`, episode names). The
// texts are cached by id for the renderer's lifetime (an id's text never changes in a read-only
// database); the lookups are prepared once, since a run renders thousands of distinct values.
// Not thread-safe; borrows the connection, which must outlive it.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "cramq/datalog/engine.h"
#include "program.h"
#include "term_catalog.h"

namespace cramq::datalog {

class ValueRenderer {
 public:
  // `task_ids`: tasks print as `Task#N` (row ids) instead of their paths (tasks.path).
  ValueRenderer(sqlite3* db, bool task_ids) : db_(db), task_ids_(task_ids) {}
  ~ValueRenderer();
  ValueRenderer(const ValueRenderer&) = delete;
  ValueRenderer& operator=(const ValueRenderer&) = delete;

  // Column `col` of the current row of `st`, read as `type`. Program-only terms (ids the catalog
  // made for this run) are rendered from the catalog.
  Value render(sqlite3_stmt* st, int col, Type type, const SqliteTermCatalog& catalog);

 private:
  const std::string& term_text(std::int64_t id, const SqliteTermCatalog& catalog);
  const std::string& episode_name(std::int64_t id);
  const std::string& task_text(std::int64_t id);
  sqlite3_stmt* cached(sqlite3_stmt*& st, const char* sql);

  sqlite3* db_;
  bool task_ids_ = false;
  // Node-based, so the references returned stay valid while more are added.
  std::unordered_map<std::int64_t, std::string> episode_names_;
  std::unordered_map<std::int64_t, std::string> term_texts_;
  std::unordered_map<std::int64_t, std::string> task_texts_;
  sqlite3_stmt* term_lookup_ = nullptr;
  sqlite3_stmt* pose_lookup_ = nullptr;
  sqlite3_stmt* episode_lookup_ = nullptr;
  sqlite3_stmt* task_lookup_ = nullptr;
};

// The order answers are printed in: column by column, numbers and times by value, everything else by
// the rendered text.
bool row_less(const std::vector<Value>& a, const std::vector<Value>& b);

}  // namespace cramq::datalog
