// cramq::store::Statement — the one prepared-statement class of cramq (store, report, prolog): owned
// RAII-style, with bind/step/column helpers. Bindings survive reset(), so constant parameters are bound
// once. Get one from Database::prepare (or prepare() on a connection). Not thread-safe: a statement
// belongs to its connection's thread. Never throws.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "cramq/core/status.h"

namespace cramq::store {

class Statement {
 public:
  Statement() = default;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  Statement(Statement&& other) noexcept
      : stmt_(other.stmt_), db_(other.db_), status_(std::move(other.status_)) {
    other.stmt_ = nullptr;
  }
  Statement& operator=(Statement&& other) noexcept {
    if (this != &other) {
      sqlite3_finalize(stmt_);
      stmt_ = other.stmt_;
      db_ = other.db_;
      status_ = std::move(other.status_);
      other.stmt_ = nullptr;
    }
    return *this;
  }
  ~Statement() { sqlite3_finalize(stmt_); }

  // A new statement; the error names the statement's first characters.
  static Result<Statement> make(sqlite3* db, std::string_view sql) {
    Statement statement;
    CRAMQ_RETURN_IF_ERROR(statement.prepare(db, sql));
    return statement;
  }

  Status prepare(sqlite3* db, std::string_view sql) {
    db_ = db;
    sqlite3_finalize(stmt_);
    stmt_ = nullptr;
    int rc = sqlite3_prepare_v3(db, sql.data(), static_cast<int>(sql.size()), SQLITE_PREPARE_PERSISTENT,
                                &stmt_, nullptr);
    if (rc != SQLITE_OK) {
      std::string head(sql.substr(0, 60));
      return Status::internal(std::string("SQLite prepare: ") + sqlite3_errmsg(db) + " (in `" + head +
                              "...`)");
    }
    return Status::ok();
  }

  // Parameter indexes are 1-based, as in SQLite.
  void bind(int i, std::int64_t v) { sqlite3_bind_int64(stmt_, i, v); }
  void bind(int i, double v) { sqlite3_bind_double(stmt_, i, v); }
  void bind(int i, std::string_view v) {
    sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  }
  void bind_static_text(int i, std::string_view v) {  // v must outlive the next step()
    sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_STATIC);
  }
  void bind_static_blob(int i, std::string_view v) {  // v must outlive the next step()
    sqlite3_bind_blob(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_STATIC);
  }
  void bind(int i, std::optional<std::int64_t> v) {
    if (v) {
      sqlite3_bind_int64(stmt_, i, *v);
    } else {
      sqlite3_bind_null(stmt_, i);
    }
  }
  void bind_null(int i) { sqlite3_bind_null(stmt_, i); }

  // Runs a statement that returns no rows, then resets it for the next use.
  Status run() {
    int rc = sqlite3_step(stmt_);
    sqlite3_reset(stmt_);
    if (rc != SQLITE_DONE && rc != SQLITE_ROW) return error_code(rc);
    return Status::ok();
  }
  // Steps once: true with a row, false when done. Call reset() when finished with the rows.
  Result<bool> step() {
    int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    Status status = error_code(rc);
    sqlite3_reset(stmt_);
    return status;
  }
  void reset() { sqlite3_reset(stmt_); }
  // Row iteration that keeps the error: `while (s.next()) {...} CRAMQ_RETURN_IF_ERROR(s.status());`.
  bool next() {
    if (!status_) return false;
    Result<bool> row = step();
    if (!row) status_ = row.status();
    return row && *row;
  }
  const Status& status() const { return status_; }

  std::int64_t column_int(int i) const { return sqlite3_column_int64(stmt_, i); }
  double column_double(int i) const { return sqlite3_column_double(stmt_, i); }
  bool column_is_null(int i) const { return sqlite3_column_type(stmt_, i) == SQLITE_NULL; }
  std::string column_text(int i) const {
    const unsigned char* text = sqlite3_column_text(stmt_, i);
    return text != nullptr ? std::string(reinterpret_cast<const char*>(text),
                                         static_cast<std::size_t>(sqlite3_column_bytes(stmt_, i)))
                           : std::string();
  }

  sqlite3_stmt* get() const { return stmt_; }

 private:
  Status error_code(int rc) const {
    std::string sql = stmt_ != nullptr ? std::string(sqlite3_sql(stmt_)).substr(0, 60) : "";
    std::string message = std::string(sqlite3_errmsg(db_)) + " (in `" + sql + "...`)";
    switch (rc & 0xff) {
      case SQLITE_BUSY:
      case SQLITE_LOCKED:
      case SQLITE_IOERR:
      case SQLITE_FULL:
      case SQLITE_READONLY:
        return Status::io_error(message);
      case SQLITE_CORRUPT:
        return Status::corruption(message);
      default:
        return Status::internal(message);
    }
  }

  sqlite3_stmt* stmt_ = nullptr;
  sqlite3* db_ = nullptr;
  Status status_;
};

}  // namespace cramq::store
