// Database::update_planner_statistics: exact sqlite_stat1 rows for every table but the pose samples,
// corrected for skewed columns (see correct_skew).
#include <sqlite3.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "cramq/store/database.h"
#include "statement.h"

namespace cramq::store {

namespace {

// The table whose statistics are sampled: the pose samples are most of a database's rows (15 M in
// 1,000 episodes), and their one index is keyed by (episode, frame, t), which sampling estimates well.
constexpr const char* kSampledTable = "poses";
constexpr std::size_t kEnumerationValues = 16;

std::string quoted(const std::string& name) { return "\"" + name + "\""; }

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

struct IndexStat {
  std::string table, index, stat;
};

// The partial-index condition of `create_sql` ("CREATE INDEX ... WHERE parent IS NULL"), or "".
std::string partial_condition(const std::string& create_sql) {
  std::string upper = create_sql;
  std::transform(upper.begin(), upper.end(), upper.begin(), [](unsigned char c) { return std::toupper(c); });
  std::size_t at = upper.rfind(" WHERE ");
  return at == std::string::npos ? "" : create_sql.substr(at + 7);
}

// SQLite estimates the rows of `column = ?` as rows / distinct values: the mean over values. A skewed
// column's mean is its common value's: tasks.outcome has 278,000 Done, 6,600 Evaporated and 2,600
// Failed in 1,000 episodes, and with the mean, 95,000, `TaskOutcome(t, Failed)` looks worse than a
// scan of the 35,000 tasks with a goal. For columns of at most kEnumerationValues values (outcomes,
// failure classes, task states) the estimate is the smallest value's count instead. The risk is
// lopsided: guessing low for the common value costs an index walk instead of a table scan (at most a
// few times slower), guessing high for a rare value costs a scan of the whole table instead of a few
// rows. A column of many values (term functors) keeps the mean: most functors name one atom each, and
// the smallest count, 1, would make every equality look unique.
Result<std::int64_t> smallest_group_size(sqlite3* db, const std::string& table, const std::string& column,
                                       const std::string& condition) {
  std::string sql = "SELECT count(*) FROM " + quoted(table) + " WHERE " + quoted(column) + " IS NOT NULL" +
                    (condition.empty() ? "" : " AND (" + condition + ")") + " GROUP BY " + quoted(column);
  Statement stmt;
  CRAMQ_RETURN_IF_ERROR(stmt.prepare(db, sql));
  std::vector<std::int64_t> sizes;
  while (true) {
    Result<bool> row = stmt.step();
    if (!row) return row.status();
    if (!*row) break;
    sizes.push_back(stmt.column_int(0));
  }
  if (sizes.empty() || sizes.size() > kEnumerationValues) return std::int64_t{0};
  return *std::min_element(sizes.begin(), sizes.end());
}

Status correct_skew(Database& database) {
  sqlite3* db = database.handle();
  std::vector<IndexStat> stats;
  {
    Statement stmt;
    CRAMQ_RETURN_IF_ERROR(stmt.prepare(
        db, "SELECT s.tbl, s.idx, s.stat FROM sqlite_stat1 AS s JOIN sqlite_schema AS m ON m.name = s.idx "
            "WHERE m.type = 'index' AND s.tbl <> ?1"));
    stmt.bind_static_text(1, kSampledTable);
    while (true) {
      Result<bool> row = stmt.step();
      if (!row) return row.status();
      if (!*row) break;
      stats.push_back({stmt.column_text(0), stmt.column_text(1), stmt.column_text(2)});
    }
  }
  Statement update;
  CRAMQ_RETURN_IF_ERROR(update.prepare(db, "UPDATE sqlite_stat1 SET stat = ?1 WHERE tbl = ?2 AND idx = ?3"));
  for (const IndexStat& s : stats) {
    std::istringstream fields(s.stat);
    std::vector<std::string> parts;
    for (std::string f; fields >> f;) parts.push_back(f);
    if (parts.size() < 2) continue;
    const std::int64_t mean = std::atoll(parts[1].c_str());
    if (mean <= 1) continue;  // unique already
    Result<std::vector<std::string>> leading =
        column_strings(db, "SELECT name FROM pragma_index_info(" + quoted(s.index) + ") WHERE seqno = 0", 0);
    if (!leading) return leading.status();
    if (leading->empty() || (*leading)[0].empty()) continue;  // an expression index
    Result<std::vector<std::string>> create =
        column_strings(db, "SELECT sql FROM sqlite_schema WHERE type = 'index' AND name = '" + s.index + "'", 0);
    if (!create) return create.status();
    const std::string condition = create->empty() ? "" : partial_condition((*create)[0]);
    Result<std::int64_t> smallest = smallest_group_size(db, s.table, (*leading)[0], condition);
    if (!smallest) return smallest.status();
    if (*smallest <= 0 || *smallest >= mean) continue;
    // A longer prefix cannot match more rows than its first column.
    for (std::size_t i = 1; i < parts.size(); ++i)
      if (std::isdigit(static_cast<unsigned char>(parts[i][0])) && std::atoll(parts[i].c_str()) > *smallest)
        parts[i] = std::to_string(*smallest);
    std::string stat;
    for (const std::string& p : parts) stat += (stat.empty() ? "" : " ") + p;
    update.bind(1, std::string_view(stat));
    update.bind(2, std::string_view(s.table));
    update.bind(3, std::string_view(s.index));
    CRAMQ_RETURN_IF_ERROR(update.run());
  }
  return Status::ok();
}

}  // namespace

Status Database::update_planner_statistics() {
  // Exact counts everywhere but the pose samples: sampled statistics read a prefix of each index, and
  // a prefix is not a sample (the NULL parents of the top-level tasks sort first in tasks_by_parent,
  // and made every task look like it had 500 children). Reading the other tables takes about a second
  // for 1,000 episodes.
  Result<std::vector<std::string>> tables = column_strings(
      handle(), "SELECT name FROM sqlite_schema WHERE type = 'table' AND name NOT LIKE 'sqlite_%'", 0);
  if (!tables) return tables.status();
  CRAMQ_RETURN_IF_ERROR(exec("PRAGMA analysis_limit = 0"));
  for (const std::string& t : *tables)
    if (t != kSampledTable) CRAMQ_RETURN_IF_ERROR(exec("ANALYZE " + quoted(t)));
  CRAMQ_RETURN_IF_ERROR(exec(std::string("PRAGMA analysis_limit = 1000; ANALYZE ") + kSampledTable +
                             "; PRAGMA analysis_limit = 0"));
  CRAMQ_RETURN_IF_ERROR(correct_skew(*this));
  // Makes this connection's planner read the corrected rows.
  return exec("ANALYZE sqlite_schema");
}

}  // namespace cramq::store
