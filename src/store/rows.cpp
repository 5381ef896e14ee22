// for_each_row: an SQLite statement stepped in place, or one PostgreSQL query read as text.
#include "cramq/store/rows.h"

#include <libpq-fe.h>

#include <charconv>
#include <string_view>
#include <vector>

#include "cramq/store/statement.h"
#include "postgres/connection.h"

namespace cramq::store {
namespace {

class SqliteRow final : public Row {
 public:
  explicit SqliteRow(const Statement& s) : s_(s) {}
  bool is_null(int column) const override { return s_.column_is_null(column); }
  std::int64_t integer(int column) const override { return s_.column_int(column); }
  double real(int column) const override { return s_.column_double(column); }
  std::string text(int column) const override { return s_.column_text(column); }
  std::string blob(int column) const override {
    const void* bytes = sqlite3_column_blob(s_.get(), column);
    return bytes != nullptr ? std::string(static_cast<const char*>(bytes),
                                          static_cast<std::size_t>(sqlite3_column_bytes(s_.get(), column)))
                            : std::string();
  }

 private:
  const Statement& s_;
};

// A row of a single-row-mode result, in PostgreSQL's text output: integers in decimal, float8 in the
// shortest text that reads back exactly, bytea in hex.
class PostgresRow final : public Row {
 public:
  explicit PostgresRow(const PGresult* result) : result_(result) {}
  bool is_null(int column) const override { return PQgetisnull(result_, 0, column) != 0; }
  std::int64_t integer(int column) const override { return parse<std::int64_t>(column); }
  double real(int column) const override { return parse<double>(column); }
  std::string text(int column) const override { return std::string(value(column)); }
  std::string blob(int column) const override {
    std::size_t size = 0;
    unsigned char* bytes =
        PQunescapeBytea(reinterpret_cast<const unsigned char*>(PQgetvalue(result_, 0, column)), &size);
    if (bytes == nullptr) return {};
    std::string out(reinterpret_cast<const char*>(bytes), size);
    PQfreemem(bytes);
    return out;
  }

 private:
  std::string_view value(int column) const {
    return {PQgetvalue(result_, 0, column), static_cast<std::size_t>(PQgetlength(result_, 0, column))};
  }
  template <typename T>
  T parse(int column) const {
    const std::string_view v = value(column);
    T out{};
    std::from_chars(v.data(), v.data() + v.size(), out);
    return out;
  }
  const PGresult* result_;
};

// Rows one at a time (libpq's single-row mode), so that a large read (every pose sample for an
// export) is never held whole in memory.
Status for_each_postgres_row(postgres::Connection& pg, const std::string& sql,
                             std::initializer_list<std::int64_t> params,
                             const std::function<Status(const Row&)>& each) {
  std::vector<std::string> texts;
  for (std::int64_t p : params) texts.push_back(std::to_string(p));
  std::vector<const char*> values;
  for (const std::string& t : texts) values.push_back(t.c_str());
  PGconn* conn = pg.get();
  if (PQsendQueryParams(conn, sql.c_str(), static_cast<int>(values.size()), nullptr, values.data(), nullptr,
                        nullptr, 0) == 0) {
    return pg.error(nullptr, sql);
  }
  PQsetSingleRowMode(conn);
  Status status;
  // Every result is read, also after an error, so that the connection is ready for the next query.
  while (PGresult* result = PQgetResult(conn)) {
    const ExecStatusType state = PQresultStatus(result);
    if (state == PGRES_SINGLE_TUPLE) {
      if (status) status = each(PostgresRow(result));
    } else if (state != PGRES_TUPLES_OK && state != PGRES_COMMAND_OK && status) {
      status = pg.error(result, sql);
    }
    PQclear(result);
  }
  return status;
}

}  // namespace

std::string with_postgres_placeholders(std::string_view sql) {
  std::string out;
  out.reserve(sql.size() + 8);
  int next = 1;
  bool quoted = false;
  for (std::size_t i = 0; i < sql.size(); ++i) {
    const char c = sql[i];
    if (c == '\'') quoted = !quoted;
    if (c != '?' || quoted) {
      out += c;
      continue;
    }
    int n = 0;
    while (i + 1 < sql.size() && sql[i + 1] >= '0' && sql[i + 1] <= '9') n = n * 10 + (sql[++i] - '0');
    out += '$' + std::to_string(n > 0 ? n : next++);
  }
  return out;
}

Status for_each_row(Database& db, std::string_view sql, std::initializer_list<std::int64_t> params,
                    const std::function<Status(const Row&)>& each) {
  if (postgres::Connection* pg = db.postgres())
    return for_each_postgres_row(*pg, with_postgres_placeholders(sql), params, each);
  Result<Statement> stmt = db.prepare(sql);
  if (!stmt) return stmt.status();
  int i = 1;
  for (std::int64_t p : params) stmt->bind(i++, p);
  const SqliteRow row(*stmt);
  while (stmt->next()) CRAMQ_RETURN_IF_ERROR(each(row));
  return stmt->status();
}

}  // namespace cramq::store
