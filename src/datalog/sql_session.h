// SqlSession: the one seam through which the engine runs SQL (statements, rows, plans), so that the
// engine, the term catalog, the renderer and the CSV loader do not know which database they talk to.
// Implementations: SQLite (sqlite_session.cpp, over store::Database's sqlite3 connection) and
// PostgreSQL (postgres_session.cpp, over its libpq connection).
//
// Contracts: nothing throws or prints; errors come back as Status with the server's message. A
// session borrows its connection, which must outlive it. Not thread-safe (one engine per thread).
//
// The run's transactions: begin_run() before the run's first statement and end_run() after its last;
// every CREATE TEMP statement of a run comes before begin_reads(), every other statement between
// begin_reads() and end_reads(). SQLite runs all of it in one read transaction (its authorizer lets
// nothing but the temp schema be written); PostgreSQL cannot create a table in a READ ONLY transaction,
// so its session runs the temp-table DDL (and nothing else) in short read-write transactions and
// the run's reads and temp-table writes in one REPEATABLE READ READ ONLY transaction.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cramq/core/status.h"
#include "lower.h"
#include "sql_dialect.h"

struct sqlite3;

namespace cramq::datalog {

struct Deadline;

// A prepared statement that can be run many times. After start(), step() walks its rows; the
// accessors read the current row (columns 0-based).
class SqlStatement {
 public:
  virtual ~SqlStatement() = default;
  // Binds `params` ($1.. / ?1..: as many as the statement uses, in order) and runs the statement from
  // its start. Errors (the server's) come back here or from step()'s status().
  virtual Status start(const std::vector<SqlParam>& params) = 0;
  // Moves to the next row: true when there is one; false at the end or on an error (status()).
  virtual bool step() = 0;
  virtual Status status() const = 0;
  // Ends the current run early (its rows are no longer readable): SQLite refuses to drop a table
  // while a statement of the connection is still in progress.
  virtual void reset() = 0;
  // Rows an INSERT or DELETE of the last start() wrote.
  virtual std::int64_t changes() const = 0;
  // Work done by the statement so far (SQLite's VM steps); 0 where the backend does not count it.
  virtual std::int64_t work() const = 0;

  virtual bool is_null(int col) const = 0;
  // An integer (not a floating-point) value.
  virtual bool is_integer(int col) const = 0;
  virtual std::int64_t integer(int col) const = 0;
  virtual double real(int col) const = 0;
  virtual std::string text(int col) const = 0;
};

class SqlSession {
 public:
  enum class Kind { kSqlite, kPostgres };

  virtual ~SqlSession() = default;
  virtual Kind kind() const = 0;
  virtual const SqlDialect& dialect() const = 0;
  // The statement `sql` (exactly one statement) prepared; InvalidArgument for text holding two.
  virtual Result<std::unique_ptr<SqlStatement>> prepare(const std::string& sql) = 0;
  // Runs one statement without parameters to its end.
  virtual Status exec(const std::string& sql) = 0;
  // The database's plan of `sql` (SQLite's EXPLAIN QUERY PLAN, indented by depth; PostgreSQL's
  // EXPLAIN), one line per plan node.
  virtual Result<std::string> explain(const std::string& sql, const std::vector<SqlParam>& params) = 0;

  // See the header comment. `timeout_seconds` > 0 bounds every statement of the reads on backends that
  // take a statement timeout (the Deadline covers SQLite).
  virtual Status begin_run() = 0;
  virtual void end_run() = 0;
  virtual Status begin_reads(double timeout_seconds) = 0;
  virtual void end_reads() = 0;

  // A run's memory ceiling for the database's own heap (0: none; set, then reset with 0 after).
  virtual void limit_memory(std::int64_t bytes) = 0;
  // Bytes the database's heap holds now (0 when it is another process's).
  virtual std::int64_t memory_used() const = 0;
  // The last error was the database running out of memory (its heap reached the ceiling).
  virtual bool out_of_memory() const = 0;
};

// True for the temp-table DDL a run issues before begin_reads() (`CREATE TEMP ...`).
bool is_temp_ddl(const std::string& sql);

// A session on an open, read-only SQLite connection: SQLITE_DBCONFIG_DEFENSIVE, an authorizer that
// lets only the temp schema be written, a progress handler that interrupts a statement once
// `deadline` has passed, and the pose functions and median aggregate (connection.h). Undone when
// the session is destroyed. `deadline` must outlive the session.
Result<std::unique_ptr<SqlSession>> make_sqlite_session(sqlite3* db, Deadline* deadline);
// A session that only prepares and runs statements on `db`, configuring nothing: for code that reads
// beside an engine's session on the same connection (explanations).
std::unique_ptr<SqlSession> make_sqlite_reader_session(sqlite3* db);
// A session on an open libpq connection (PGconn*, passed as void* so that this header needs no libpq):
// the session's default transactions become read-only (`default_transaction_read_only`).
Result<std::unique_ptr<SqlSession>> make_postgres_session(void* pgconn, Deadline* deadline);

}  // namespace cramq::datalog
