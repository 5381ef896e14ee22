// cramq::store::Database — one open episode database: an SQLite file (schema: src/store/schema.sql,
// documented in docs/schema.md) or a PostgreSQL database named by a URL (schema:
// src/store/postgres/schema.sql, docs/postgresql.md). Every command opens its database here.
//
// The database is a rebuildable index of the logs, which stay the source of truth. Every connection is
// put in WAL mode (readers run while an import writes) with a busy timeout, so that two importer
// processes writing into one file both succeed: the second waits for the first's transaction.
// Ownership: a Database owns its sqlite3 connection and closes it in the destructor. handle() stays
// valid for the Database's lifetime; do not sqlite3_close() it. One Database per thread (SQLite's
// connection rules); open several for several threads. Never throws, never prints.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cramq/core/signal_cleanup.h"
#include "cramq/core/status.h"
#include "cramq/store/statement.h"

namespace cramq::store {

namespace postgres {
class Connection;
}

enum class Backend { kSqlite, kPostgres };

// True when `name` is a PostgreSQL URL (`postgresql://...` or `postgres://...`, libpq's connection
// URI) rather than a file path.
bool is_postgres_url(std::string_view name);

// The schema version this cramq writes and reads (PRAGMA user_version).
inline constexpr int kSchemaVersion = 5;
// The database file the CLI uses when -d is not given.
inline constexpr const char* kDefaultDatabaseName = "episodes.db";

// The full text of src/store/schema.sql (embedded at build time): every CREATE TABLE / CREATE INDEX.
const char* schema_sql();

enum class OpenMode {
  kReadOnly,   // the file must exist and have a known schema version; writes fail
  kReadWrite,  // the file must exist and have a known schema version
  kCreate,     // like kReadWrite, but a missing or empty file gets the schema (version kSchemaVersion)
};

class Database {
 public:
  // Opens `path`: an SQLite file, or a PostgreSQL database when is_postgres_url(path).
  // PostgreSQL: the URL is handed to libpq, so user, host (a socket directory for a Unix socket),
  // port, database and libpq's parameters work as documented there, and credentials come from libpq's
  // usual places (PGPASSFILE / ~/.pgpass, PGSERVICE, PG* environment variables). Errors:
  //  - InvalidArgument: the URL holds a password ("the command line is visible in `ps`"; the message
  //    does not repeat the URL), or libpq cannot parse it;
  //  - IOError: the server cannot be reached or refuses the connection;
  //  - NotSupported: a schema version other than kSchemaVersion;
  //  - InvalidArgument: a database with tables that are not cramq's, or empty without kCreate.
  // kReadOnly makes the session's transactions read-only (default_transaction_read_only). handle() is
  // nullptr there: the query engine and store::for_each_row read it through postgres().
  // kCreate creates the schema in an empty database (one transaction under an advisory lock, so that
  // concurrent importers creating it at once do not collide). SQLite errors:
  //  - NotFound: the file does not exist (kReadOnly, kReadWrite);
  //  - NotSupported: user_version is newer than kSchemaVersion ("database schema version 7 is newer
  //    than this cramq (1); use a newer cramq or re-import the logs into a new file");
  //  - InvalidArgument: the file is not a cramq database: not an SQLite file, an empty file opened
  //    without kCreate, an SQLite file with tables but user_version 0, or one whose tables are not
  //    cramq's (a table of the schema missing, or without one of its columns), whatever its version;
  //  - IOError: SQLite could not open or lock the file.
  // Every message starts with the path.
  static Result<std::unique_ptr<Database>> open(const std::string& path, OpenMode mode);

  // A fresh database in a new file under the system temporary directory, deleted (with its -wal and
  // -shm files) when the Database is destroyed. For querying logs without an explicit database.
  static Result<std::unique_ptr<Database>> create_temporary();

  // A Database over an SQLite connection the caller opened and keeps (it is not closed here), named
  // `path` in messages; no schema check, no pragmas. For code that holds a cramq database's
  // connection already (the test fixtures build theirs row by row) and hands it to the readers here.
  static std::unique_ptr<Database> borrow(sqlite3* connection, std::string path);

  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  // The SQLite connection, for code that must use the C API itself (the query engine registers
  // functions and an authorizer on it). Prefer prepare() and exec().
  // nullptr for a PostgreSQL database.
  sqlite3* handle() const { return db_; }
  Backend backend() const { return pg_ ? Backend::kPostgres : Backend::kSqlite; }
  // The PostgreSQL connection (nullptr for SQLite); valid while the Database lives.
  postgres::Connection* postgres() const { return pg_.get(); }
  // Its libpq connection (a PGconn*, so that this header needs no libpq); nullptr for SQLite.
  void* postgres_handle() const;
  // The file's schema version (kSchemaVersion: open() refuses every other).
  int schema_version() const { return kSchemaVersion; }

  // A prepared statement on this connection; valid while the Database lives.
  // NotSupported on PostgreSQL (statements there go through postgres()).
  Result<Statement> prepare(std::string_view sql) {
    if (db_ == nullptr) return Status::not_supported(path_ + ": SQLite statement on a PostgreSQL database");
    return Statement::make(db_, sql);
  }
  const std::string& path() const { return path_; }
  bool read_only() const { return read_only_; }

  // Runs one or more SQL statements that return no rows we need (DDL, PRAGMA, BEGIN/COMMIT), on
  // either backend (so in that backend's dialect). Only for
  // SQL written in cramq's code: never for text built from input.
  // Error messages carry SQLite's message and the path.
  Status exec(const std::string& sql);

  // Refreshes the statistics SQLite's query planner reads (sqlite_stat1): exact for every table but
  // the pose samples (sampled); and column_values, each value's share of the rows in the indexed
  // columns of at most 64 values (src/store/planner_statistics.cpp says why); term_shapes and
  // goal_closure_shapes, for cramq's own planner. Without them the planner cannot tell that
  // tasks_by_goal matches thousands of rows per goal and task_closure's primary key one, and picks
  // quadratic join orders for the compiled queries. The importers call it after each batch.
  // PostgreSQL: ANALYZE (the server's own statistics, pg_stats, copied into index_statistics).
  Status update_planner_statistics();

  // Rewrites the file (VACUUM) so that each table's and index's pages are contiguous. An import writes
  // the pages of every table and index interleaved as the file grows, and a query then reads pages
  // scattered over the file. Takes about the time of writing the file once and needs that much free
  // space; worth it after a bulk import (`cramq import --compact`), not after each episode.
  // PostgreSQL: VACUUM ANALYZE.
  Status compact();

 private:
  Database(sqlite3* db, std::string path, bool read_only, bool delete_on_close);
  static Result<std::unique_ptr<Database>> open_postgres(const std::string& url, OpenMode mode);
  sqlite3* db_ = nullptr;
  std::unique_ptr<postgres::Connection> pg_;
  std::string path_;
  bool read_only_ = false;
  bool delete_on_close_ = false;
  bool borrowed_ = false;  // borrow(): the connection is the caller's to close
  // A scratch database (create_temporary) is removed on SIGINT, SIGTERM and SIGHUP too.
  std::unique_ptr<SignalCleanup> signal_cleanup_;
};

}  // namespace cramq::store
