#include "median_aggregate.h"

#include <algorithm>
#include <new>
#include <vector>

namespace cramq::datalog {

namespace {

using Values = std::vector<double>;

// SQLite hands each group a zeroed buffer; it holds a pointer to the group's values, created on the
// first row and freed in final (which SQLite calls once per group, also after an error).
Values* values_of(sqlite3_context* ctx, bool create) {
  auto** slot = static_cast<Values**>(sqlite3_aggregate_context(ctx, create ? sizeof(Values*) : 0));
  if (!slot) return nullptr;
  if (!*slot && create) *slot = new (std::nothrow) Values();
  return *slot;
}

void step(sqlite3_context* ctx, int, sqlite3_value** argv) {
  if (sqlite3_value_type(argv[0]) == SQLITE_NULL) return;
  Values* v = values_of(ctx, true);
  if (!v) {
    sqlite3_result_error_nomem(ctx);
    return;
  }
  v->push_back(sqlite3_value_double(argv[0]));
}

void finish(sqlite3_context* ctx) {
  Values* v = values_of(ctx, false);
  if (!v || v->empty()) {
    delete v;
    sqlite3_result_null(ctx);
    return;
  }
  const std::size_t mid = v->size() / 2;
  std::nth_element(v->begin(), v->begin() + static_cast<std::ptrdiff_t>(mid), v->end());
  double median = (*v)[mid];
  if (v->size() % 2 == 0) {
    const double below = *std::max_element(v->begin(), v->begin() + static_cast<std::ptrdiff_t>(mid));
    median = (below + median) / 2;
  }
  delete v;
  sqlite3_result_double(ctx, median);
}

}  // namespace

Status register_median_aggregate(sqlite3* db) {
  int rc = sqlite3_create_function_v2(db, "cramq_median", 1, SQLITE_UTF8 | SQLITE_DETERMINISTIC, nullptr,
                                      nullptr, step, finish, nullptr);
  if (rc != SQLITE_OK)
    return Status::internal(std::string("registering cramq_median: ") + sqlite3_errmsg(db));
  return Status::ok();
}

}  // namespace cramq::datalog
