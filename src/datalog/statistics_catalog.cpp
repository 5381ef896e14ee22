#include "statistics_catalog.h"

#include <algorithm>
#include <sstream>

#include "sql_session.h"

namespace cramq::datalog {

namespace {

// Runs `sql` and hands each row to `row`; a missing table (an older database) is no error here.
template <typename Row>
void each_row(SqlSession& session, const char* sql, Row row) {
  auto st = session.prepare(sql);
  if (!st || !(*st)->start({})) return;
  while ((*st)->step()) row(**st);
}

}  // namespace

std::string StatisticsCatalog::shape_key(const std::string& functor, std::size_t arity,
                                         const std::string& inner_functor, std::size_t inner_arity) {
  std::string key = functor + "/" + std::to_string(arity);
  if (!inner_functor.empty()) key += "(" + inner_functor + "/" + std::to_string(inner_arity) + ")";
  return key;
}

void StatisticsCatalog::load(SqlSession& session) {
  if (session.kind() == SqlSession::Kind::kPostgres) {
    // sqlite_stat1's numbers rebuilt: rows, then rows per distinct key of each index prefix (the
    // columns taken as independent, which is what SQLite's own estimate of a prefix amounts to).
    std::string last;
    double distinct = 1;
    bool known = true;
    // index_statistics: written from pg_stats by every import's statistics refresh (absent in a
    // database imported before it existed: then the planner's defaults, until the next import).
    each_row(session, "SELECT tbl, idx, rows, n_distinct FROM index_statistics ORDER BY tbl, idx, pos",
             [&](const SqlStatement& st) {
               const std::string table = st.text(0);
               const std::string index = st.text(1);
               const double rows = st.real(2);
               if (rows <= 0) return;
               rows_[table] = std::max(rows_[table], rows);
               if (index != last) {
                 last = index;
                 distinct = 1;
                 known = true;
               }
               if (st.is_null(4)) known = false;
               if (!known) return;
               const double n = st.real(4);
               distinct = std::min(rows, distinct * (n < 0 ? -n * rows : std::max(n, 1.0)));
               per_key_[index].push_back(rows / std::max(distinct, 1.0));
             });
  } else {
    each_row(session, "SELECT tbl, idx, stat FROM sqlite_stat1", [&](const SqlStatement& st) {
      const std::string table = st.text(0);
      const std::string index = st.text(1);
      std::istringstream in(st.text(2));
      std::vector<double> numbers;
      double v = 0;
      while (in >> v) numbers.push_back(v);
      if (numbers.empty()) return;
      // A partial index (tasks_by_goal: WHERE goal IS NOT NULL) counts fewer rows than its table.
      rows_[table] = std::max(rows_[table], numbers[0]);
      if (!index.empty() && index != table)
        rows_[index] = numbers[0];  // rows("tasks_by_goal"): tasks with a goal
      numbers.erase(numbers.begin());
      per_key_[index] = std::move(numbers);
    });
  }
  each_row(session,
           "SELECT functor, arity, inner_functor, inner_arity, terms, goal_tasks, occasions, max_duration "
           "FROM term_shapes",
           [&](const SqlStatement& st) {
             Shape s;
             s.terms = st.real(4);
             s.goal_tasks = st.real(5);
             s.occasions = st.real(6);
             s.max_duration = st.real(7);
             const std::string functor = st.text(0);
             const auto arity = static_cast<std::size_t>(st.integer(1));
             shapes_[shape_key(functor, arity, st.text(2), static_cast<std::size_t>(st.integer(3)))] = s;
             Shape& all = shapes_[shape_key(functor, arity, "", 0) + "*"];
             all.terms += s.terms;
             all.goal_tasks += s.goal_tasks;
             all.occasions += s.occasions;
             all.max_duration = std::max(all.max_duration, s.max_duration);
           });
  each_row(
      session,
      "SELECT functor, arity, inner_functor, inner_arity, descendants, ancestors FROM goal_closure_shapes",
      [&](const SqlStatement& st) {
        const std::string functor = st.text(0);
        const auto arity = static_cast<std::size_t>(st.integer(1));
        auto it =
            shapes_.find(shape_key(functor, arity, st.text(2), static_cast<std::size_t>(st.integer(3))));
        if (it == shapes_.end()) return;
        it->second.descendants = st.real(4);
        it->second.ancestors = st.real(5);
        Shape& all = shapes_[shape_key(functor, arity, "", 0) + "*"];
        all.descendants += st.real(4);
        all.ancestors += st.real(5);
      });
}

double StatisticsCatalog::rows(const std::string& table, double fallback) const {
  auto it = rows_.find(table);
  return it == rows_.end() ? fallback : it->second;
}

double StatisticsCatalog::rows_per_key(const std::string& index, std::size_t columns, double fallback) const {
  auto it = per_key_.find(index);
  if (it == per_key_.end() || columns == 0 || columns > it->second.size()) return fallback;
  return it->second[columns - 1];
}

const StatisticsCatalog::Shape* StatisticsCatalog::shape(const std::string& functor, std::size_t arity,
                                                         const std::string& inner_functor,
                                                         std::size_t inner_arity) const {
  auto it = shapes_.find(shape_key(functor, arity, inner_functor, inner_arity));
  return it == shapes_.end() ? nullptr : &it->second;
}

const StatisticsCatalog::Shape* StatisticsCatalog::shape(const std::string& functor,
                                                         std::size_t arity) const {
  auto it = shapes_.find(shape_key(functor, arity, "", 0) + "*");
  return it == shapes_.end() ? nullptr : &it->second;
}

}  // namespace cramq::datalog
