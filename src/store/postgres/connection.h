// cramq::store::postgres::Connection — one libpq connection (PGconn) owned RAII-style, with the few
// operations the PostgreSQL backend needs: statements without rows, queries with text parameters and
// text results, and binary COPY FROM STDIN (copy_writer.h). Credentials are libpq's business
// (PGPASSFILE, PGSERVICE, PG* environment variables); the URL given must not hold a password
// (url.cpp refuses it before a connection is made). Not thread-safe: one Connection per thread.
// Never throws, never prints (libpq's notices are discarded).
#pragma once

#include <libpq-fe.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cramq/core/status.h"

namespace cramq::store::postgres {

// The rows of one query, every value as text (NULL as nullopt).
struct Rows {
  std::vector<std::vector<std::optional<std::string>>> rows;
  std::size_t size() const { return rows.size(); }
  // The value at (row, column) as an integer; 0 for NULL.
  std::int64_t integer(std::size_t row, std::size_t column) const;
  std::string text(std::size_t row, std::size_t column) const;
};

class Connection {
 public:
  // Connects to `url` (a postgresql:// or postgres:// URI as libpq reads it). IOError with libpq's
  // reason when the server cannot be reached or refuses; messages start with `display`.
  static Result<std::unique_ptr<Connection>> connect(const std::string& url, const std::string& display);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  // Runs SQL written in cramq's code (one or more statements, no parameters).
  Status exec(const std::string& sql);
  // Runs one statement with text parameters ($1, $2, ...) and returns its rows.
  Result<Rows> query(const std::string& sql, const std::vector<std::optional<std::string>>& params = {});
  // Rolls back the current transaction, if any, ignoring errors (on a failure path).
  void rollback();

  PGconn* get() const { return conn_; }
  const std::string& display() const { return display_; }
  // A Status for a failed libpq call or result: IOError for a lost connection or a serialization or
  // lock failure, Timeout for a cancelled statement, InvalidArgument for data exceptions (SQLSTATE
  // class 22, e.g. text that is not UTF-8), Internal otherwise (a constraint the server adds); the message
  // names the server's SQLSTATE reason and the statement's first characters.
  Status error(const PGresult* result, const std::string& sql) const;

 private:
  Connection(PGconn* conn, std::string display) : conn_(conn), display_(std::move(display)) {}
  PGconn* conn_ = nullptr;
  std::string display_;
};

}  // namespace cramq::store::postgres
