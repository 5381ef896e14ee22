#include "cramq/store/database.h"

#include "cramq/store/pose_samples.h"
#include "cramq/store/statement.h"
#include "postgres/connection.h"
#include "postgres/schema.h"
#include "postgres/url.h"

#include <pthread.h>
#include <signal.h>
#include <sqlite3.h>
#include <stdlib.h>  // mkstemps
#include <unistd.h>  // close

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

namespace cramq::store {

namespace {

// Writers wait this long for another process's import transaction before giving up. An import of a
// large episode holds the write lock for its whole transaction (that is what makes it atomic), so the
// wait must cover the longest import, not a short contention window.
constexpr int kWriterBusyTimeoutMs = 10 * 60 * 1000;
constexpr int kReaderBusyTimeoutMs = 30 * 1000;

Status sqlite_status(sqlite3* db, int rc, const std::string& path, const std::string& what) {
  const char* message = db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
  std::string text = path + ": " + what + ": " + message;
  switch (rc & 0xff) {
    case SQLITE_NOTADB:
      return Status::invalid_argument(path + ": not a cramq database (not an SQLite file)");
    case SQLITE_CORRUPT:
      return Status::corruption(text);
    case SQLITE_CANTOPEN:
      return Status::not_found(text);
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
    case SQLITE_IOERR:
    case SQLITE_FULL:
    case SQLITE_READONLY:
    case SQLITE_PERM:
      return Status::io_error(text);
    default:
      return Status::internal(text);
  }
}

// Runs a query whose first column of its first row is an integer.
Result<std::int64_t> query_int(sqlite3* db, const char* sql, const std::string& path) {
  sqlite3_stmt* stmt = nullptr;
  int rc = sqlite3_prepare_v2(db, sql, -1, &stmt, nullptr);
  if (rc != SQLITE_OK) return sqlite_status(db, rc, path, sql);
  rc = sqlite3_step(stmt);
  std::int64_t value = 0;
  if (rc == SQLITE_ROW) {
    value = sqlite3_column_int64(stmt, 0);
  } else if (rc != SQLITE_DONE) {
    Status status = sqlite_status(db, rc, path, sql);
    sqlite3_finalize(stmt);
    return status;
  }
  sqlite3_finalize(stmt);
  return value;
}

Status exec_sql(sqlite3* db, const std::string& sql, const std::string& path) {
  char* error = nullptr;
  int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error);
  if (rc == SQLITE_OK) return Status::ok();
  std::string message = error != nullptr ? error : sqlite3_errstr(rc);
  sqlite3_free(error);
  if ((rc & 0xff) == SQLITE_NOTADB) {
    return Status::invalid_argument(path + ": not a cramq database (not an SQLite file)");
  }
  Status status = sqlite_status(db, rc, path, "SQL failed");
  return Status(status.code(), path + ": " + message);
}

// Switches the file to WAL. The switch writes the header under a lock taken from inside the
// pragma's own read transaction, so SQLite does not call the busy handler when another connection
// holds the write lock (another process creating the same new file's schema, or importing into a
// file still in rollback mode): it returns SQLITE_BUSY at once. Retried here for as long as the
// busy handler would have waited.
Status switch_to_wal(sqlite3* db, const std::string& path) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(kWriterBusyTimeoutMs);
  auto pause = std::chrono::milliseconds(1);
  while (true) {
    int rc = sqlite3_exec(db, "PRAGMA journal_mode = WAL", nullptr, nullptr, nullptr);
    if ((rc & 0xff) != SQLITE_BUSY || std::chrono::steady_clock::now() >= deadline)
      return rc == SQLITE_OK ? Status::ok() : sqlite_status(db, rc, path, "cannot switch to WAL");
    std::this_thread::sleep_for(pause);
    pause = std::min(pause * 2, std::chrono::milliseconds(50));
  }
}

// Creates the schema when the file has none, under the write lock so that two processes creating the
// same new file do not both run the DDL. Returns the user_version found (or written).
Result<std::int64_t> ensure_schema(sqlite3* db, const std::string& path) {
  CRAMQ_RETURN_IF_ERROR(exec_sql(db, "BEGIN IMMEDIATE", path));
  auto rollback = [&](Status status) {
    sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
    return status;
  };
  Result<std::int64_t> version = query_int(db, "PRAGMA user_version", path);
  if (!version) return rollback(version.status());
  Result<std::int64_t> objects = query_int(db, "SELECT count(*) FROM sqlite_master", path);
  if (!objects) return rollback(objects.status());
  if (*version == 0 && *objects == 0) {
    Status status = exec_sql(db, schema_sql(), path);
    if (!status) return rollback(status);
    status = exec_sql(db, "PRAGMA user_version = " + std::to_string(kSchemaVersion), path);
    if (!status) return rollback(status);
    *version = kSchemaVersion;
  }
  CRAMQ_RETURN_IF_ERROR(exec_sql(db, "COMMIT", path));
  return version;
}

Status check_version(sqlite3* db, std::int64_t version, const std::string& path) {
  if (version > kSchemaVersion) {
    return Status::not_supported(path + ": database schema version " + std::to_string(version) +
                                 " is newer than this cramq (" + std::to_string(kSchemaVersion) +
                                 "); use a newer cramq or re-import the logs into a new file");
  }
  if (version == kSchemaVersion) return Status::ok();
  if (version == 0) {
    Result<std::int64_t> objects = query_int(db, "SELECT count(*) FROM sqlite_master", path);
    if (!objects) return objects.status();
    if (*objects == 0) {
      return Status::invalid_argument(path +
                                      ": empty database, not a cramq database; create one with "
                                      "`cramq import LOG -d " +
                                      path + "`");
    }
    return Status::invalid_argument(path +
                                    ": not a cramq database (an SQLite file without a cramq "
                                    "schema version); use another file name");
  }
  return Status::not_supported(path + ": database schema version " + std::to_string(version) +
                               " is older than this cramq (" + std::to_string(kSchemaVersion) +
                               ") and cannot be upgraded; re-import the logs into a new file");
}

// The columns of a table as the file has them (none: no such table).
std::set<std::string> columns_of(sqlite3* db, const std::string& table) {
  std::set<std::string> out;
  Statement st;
  if (!st.prepare(db, "SELECT name FROM pragma_table_info(?1)")) return out;
  st.bind(1, std::string_view(table));
  while (st.next()) out.insert(st.column_text(0));
  return out;
}

// Every table of schema_sql() with its columns, and the poses virtual table's, read once from the
// schema itself (in a private in-memory database), so that this check and the schema cannot drift apart.
const std::map<std::string, std::set<std::string>>& schema_tables() {
  static const std::map<std::string, std::set<std::string>> kTables = [] {
    std::map<std::string, std::set<std::string>> tables;
    sqlite3* mem = nullptr;
    if (sqlite3_open_v2(":memory:", &mem, SQLITE_OPEN_READWRITE, nullptr) == SQLITE_OK &&
        sqlite3_exec(mem, schema_sql(), nullptr, nullptr, nullptr) == SQLITE_OK) {
      Statement st;
      if (st.prepare(mem, "SELECT name FROM sqlite_master WHERE type = 'table'")) {
        while (st.next()) tables[st.column_text(0)];
      }
      for (auto& [name, columns] : tables) columns = columns_of(mem, name);
      // The table the readers read, over pose_blocks.
      if (attach_pose_samples(mem)) tables["poses"] = columns_of(mem, "poses");
    }
    sqlite3_close(mem);
    return tables;
  }();
  return kTables;
}

// A file at the current version must also have cramq's tables: a foreign SQLite file that happens to
// carry user_version 2 and an `episodes` table of its own failed later with "no such column"
// (#14 item 20). The tables every command reads must exist; any table of the schema that exists must
// have all of the schema's columns (tables added later, like the planner's statistics, may be absent).
Status check_tables(sqlite3* db, const std::string& path) {
  static const char* const kRequired[] = {"episodes",    "tasks",     "terms",       "term_args",
                                          "pose_blocks", "occasions", "task_closure"};
  const auto& expected = schema_tables();
  for (const char* table : kRequired) {
    if (expected.count(table) && columns_of(db, table).empty()) {
      return Status::invalid_argument(path + ": not a cramq database (no `" + table + "` table)");
    }
  }
  for (const auto& [table, columns] : expected) {
    std::set<std::string> have = columns_of(db, table);
    if (have.empty()) continue;
    for (const std::string& column : columns) {
      if (!have.count(column)) {
        return Status::invalid_argument(path + ": not a cramq database (table `" + table + "` has no `" +
                                        column + "` column)");
      }
    }
  }
  return Status::ok();
}

}  // namespace

void* Database::postgres_handle() const {
  return pg_ ? pg_->get() : nullptr;
}

bool is_postgres_url(std::string_view name) {
  return name.starts_with("postgresql://") || name.starts_with("postgres://");
}

Result<std::unique_ptr<Database>> Database::open_postgres(const std::string& url, OpenMode mode) {
  CRAMQ_RETURN_IF_ERROR(postgres::check_url(url));
  auto connection = postgres::Connection::connect(url, url);
  if (!connection) return connection.status();
  // PostgreSQL keeps one row per pose sample in a `poses` table: the blocks are SQLite's storage.
  static const postgres::TableColumns kPostgresTables = [] {
    postgres::TableColumns tables = schema_tables();
    tables.erase("pose_blocks");
    return tables;
  }();
  CRAMQ_RETURN_IF_ERROR(postgres::ensure_schema(**connection, mode == OpenMode::kCreate, kPostgresTables));
  // Read-only: the session's transactions are (the query engine's session says so again, and keeps
  // its temp tables in pg_temp).
  if (mode == OpenMode::kReadOnly)
    CRAMQ_RETURN_IF_ERROR((*connection)->exec("SET default_transaction_read_only = on"));
  std::unique_ptr<Database> db(new Database(nullptr, url, mode == OpenMode::kReadOnly, false));
  db->pg_ = std::move(*connection);
  return db;
}

Result<std::unique_ptr<Database>> Database::open(const std::string& path, OpenMode mode) {
  if (is_postgres_url(path)) return open_postgres(path, mode);
  std::error_code ec;
  const bool exists = std::filesystem::exists(path, ec);
  if (mode != OpenMode::kCreate && !exists) {
    return Status::not_found(path + ": no such database file");
  }
  if (exists && std::filesystem::is_directory(path, ec)) {
    return Status::invalid_argument(path + ": is a directory, not a database file");
  }
  int flags = SQLITE_OPEN_NOMUTEX;
  switch (mode) {
    case OpenMode::kReadOnly:
      flags |= SQLITE_OPEN_READONLY;
      break;
    case OpenMode::kReadWrite:
      flags |= SQLITE_OPEN_READWRITE;
      break;
    case OpenMode::kCreate:
      flags |= SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
      break;
  }
  sqlite3* raw = nullptr;
  int rc = sqlite3_open_v2(path.c_str(), &raw, flags, nullptr);
  if (rc != SQLITE_OK) {
    Status status = sqlite_status(raw, rc, path, "cannot open");
    sqlite3_close(raw);
    return status;
  }
  const bool read_only = mode == OpenMode::kReadOnly;
  std::unique_ptr<Database> db(new Database(raw, path, read_only, false));
  sqlite3_extended_result_codes(raw, 1);
  sqlite3_busy_timeout(raw, read_only ? kReaderBusyTimeoutMs : kWriterBusyTimeoutMs);

  Result<std::int64_t> version = query_int(raw, "PRAGMA user_version", path);
  if (!version) return version.status();
  if (mode == OpenMode::kCreate && *version == 0) {
    version = ensure_schema(raw, path);
    if (!version) return version.status();
  }
  CRAMQ_RETURN_IF_ERROR(check_version(raw, *version, path));
  CRAMQ_RETURN_IF_ERROR(check_tables(raw, path));
  CRAMQ_RETURN_IF_ERROR(attach_pose_samples(raw));
  if (!read_only) {
    // WAL: queries keep reading while an import writes; NORMAL sync is durable at checkpoints and
    // never corrupts in WAL mode, which is right for a database rebuildable from its logs.
    CRAMQ_RETURN_IF_ERROR(switch_to_wal(raw, path));
    CRAMQ_RETURN_IF_ERROR(db->exec("PRAGMA synchronous = NORMAL"));
    // Checkpoints every 40 MB of WAL rather than SQLite's 4 MB: an episode's transaction dirties index
    // pages all over the shared indexes (paths, goals, terms), and a page written by several
    // episodes between two checkpoints is copied into the file once.
    CRAMQ_RETURN_IF_ERROR(db->exec("PRAGMA wal_autocheckpoint = 10000"));
    // An import's index builds and sorts are bounded by one episode: they stay in memory.
    CRAMQ_RETURN_IF_ERROR(db->exec("PRAGMA temp_store = MEMORY"));
  }
  // Every connection gets a 64 MB page cache. Readers keep SQLite's default temp store (files): a
  // query's sort can be as large as its answers, and datalog::QueryEngine bounds the heap.
  CRAMQ_RETURN_IF_ERROR(db->exec("PRAGMA cache_size = -65536"));
  return db;
}

Result<std::unique_ptr<Database>> Database::create_temporary() {
  std::error_code ec;
  std::filesystem::path dir = std::filesystem::temp_directory_path(ec);
  if (ec) dir = "/tmp";
  std::string pattern = (dir / "cramq-XXXXXX.db").string();
  // Blocked until the file is registered for removal on signals, so that no signal finds it unlisted.
  sigset_t ending, previous;
  sigemptyset(&ending);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&ending, sig);
  pthread_sigmask(SIG_BLOCK, &ending, &previous);
  int fd = mkstemps(pattern.data(), 3);
  std::unique_ptr<SignalCleanup> cleanup;
  if (fd >= 0) cleanup = std::make_unique<SignalCleanup>(pattern, true);
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  if (fd < 0) return Status::io_error(pattern + ": cannot create a temporary database file");
  ::close(fd);
  Result<std::unique_ptr<Database>> db = open(pattern, OpenMode::kCreate);
  if (!db) {
    std::filesystem::remove(pattern, ec);
    return db.status();
  }
  (*db)->delete_on_close_ = true;
  (*db)->signal_cleanup_ = std::move(cleanup);
  return db;
}

Database::Database(sqlite3* db, std::string path, bool read_only, bool delete_on_close)
    : db_(db), path_(std::move(path)), read_only_(read_only), delete_on_close_(delete_on_close) {}

std::unique_ptr<Database> Database::borrow(sqlite3* connection, std::string path) {
  std::unique_ptr<Database> db(new Database(connection, std::move(path), false, false));
  db->borrowed_ = true;
  // A connection attached already is left as it is; a failure shows at the first read of poses.
  (void)attach_pose_samples(connection);
  return db;
}

Database::~Database() {
  if (db_ != nullptr && !borrowed_) sqlite3_close_v2(db_);
  if (delete_on_close_) {
    std::error_code ec;
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) std::filesystem::remove(path_ + suffix, ec);
  }
}

Status Database::exec(const std::string& sql) {
  if (pg_) return pg_->exec(sql);
  return exec_sql(db_, sql, path_);
}

}  // namespace cramq::store
