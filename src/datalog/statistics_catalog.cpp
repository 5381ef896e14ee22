#include "statistics_catalog.h"

#include <algorithm>
#include <sstream>

namespace cramq::datalog {

namespace {

// Runs `sql` and hands each row to `row`; a missing table (an older database) is no error here.
template <typename Row>
void each_row(sqlite3* db, const char* sql, Row row) {
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(db, sql, -1, &st, nullptr) != SQLITE_OK) {
    sqlite3_finalize(st);
    return;
  }
  while (sqlite3_step(st) == SQLITE_ROW) row(st);
  sqlite3_finalize(st);
}

std::string text(sqlite3_stmt* st, int column) {
  const unsigned char* t = sqlite3_column_text(st, column);
  return t ? reinterpret_cast<const char*>(t) : "";
}

}  // namespace

std::string StatisticsCatalog::shape_key(const std::string& functor, std::size_t arity,
                                         const std::string& inner_functor, std::size_t inner_arity) {
  std::string key = functor + "/" + std::to_string(arity);
  if (!inner_functor.empty()) key += "(" + inner_functor + "/" + std::to_string(inner_arity) + ")";
  return key;
}

void StatisticsCatalog::load(sqlite3* db) {
  each_row(db, "SELECT tbl, idx, stat FROM sqlite_stat1", [&](sqlite3_stmt* st) {
    const std::string table = text(st, 0);
    const std::string index = text(st, 1);
    std::istringstream in(text(st, 2));
    std::vector<double> numbers;
    double v = 0;
    while (in >> v) numbers.push_back(v);
    if (numbers.empty()) return;
    // A partial index (tasks_by_goal: WHERE goal IS NOT NULL) counts fewer rows than its table.
    rows_[table] = std::max(rows_[table], numbers[0]);
    numbers.erase(numbers.begin());
    per_key_[index] = std::move(numbers);
  });
  each_row(db,
           "SELECT functor, arity, inner_functor, inner_arity, terms, goal_tasks, occasions, max_duration "
           "FROM term_shapes",
           [&](sqlite3_stmt* st) {
             Shape s;
             s.terms = sqlite3_column_double(st, 4);
             s.goal_tasks = sqlite3_column_double(st, 5);
             s.occasions = sqlite3_column_double(st, 6);
             s.max_duration = sqlite3_column_double(st, 7);
             const std::string functor = text(st, 0);
             const auto arity = static_cast<std::size_t>(sqlite3_column_int64(st, 1));
             shapes_[shape_key(functor, arity, text(st, 2),
                               static_cast<std::size_t>(sqlite3_column_int64(st, 3)))] = s;
             Shape& all = shapes_[shape_key(functor, arity, "", 0) + "*"];
             all.terms += s.terms;
             all.goal_tasks += s.goal_tasks;
             all.occasions += s.occasions;
             all.max_duration = std::max(all.max_duration, s.max_duration);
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
