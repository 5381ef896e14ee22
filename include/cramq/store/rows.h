// cramq::store::for_each_row — one query of cramq's own SQL, on either backend: the readers outside
// the query engine (episode loading for diff and timeline, stats, export, the check report's pages)
// run their SQL through it, so that each is written once for SQLite and PostgreSQL alike.
#pragma once

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <string>
#include <string_view>

#include "cramq/core/status.h"
#include "cramq/store/database.h"

namespace cramq::store {

// One row of a for_each_row query. Columns are 0-based. integer() and real() of NULL are 0, text()
// of NULL is "".
class Row {
 public:
  virtual bool is_null(int column) const = 0;
  virtual std::int64_t integer(int column) const = 0;
  virtual double real(int column) const = 0;
  virtual std::string text(int column) const = 0;
  // A BLOB (SQLite) or bytea (PostgreSQL) column's bytes.
  virtual std::string blob(int column) const = 0;

 protected:
  ~Row() = default;
};

// Runs `sql` with `?` placeholders bound to `params` in order, and calls `each` for every row, as
// the database returns it (nothing is held whole), until one returns an error (that error is
// returned; on PostgreSQL the remaining rows are read and dropped). `each` must not query `db`
// itself: PostgreSQL streams one result per connection at a time (collect, then query again).
// The SQL must be valid in both dialects: write integers for booleans (CASE WHEN ... THEN 1 ELSE 0
// END, not `x IS NULL` as a column), and sort text in C++ where the order must not depend on
// PostgreSQL's collation. Never for text built from input. Errors carry the database's message.
Status for_each_row(Database& db, std::string_view sql, std::initializer_list<std::int64_t> params,
                    const std::function<Status(const Row&)>& each);

// `sql` written with SQLite's placeholders (`?` in order, or `?N`) in PostgreSQL's ($1, $N); quoted
// text is left alone. For SQL written in cramq's code that runs on both backends.
std::string with_postgres_placeholders(std::string_view sql);

}  // namespace cramq::store
