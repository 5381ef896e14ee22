// The SQLite SqlSession: prepared statements on the engine's connection, SQLite's EXPLAIN QUERY PLAN,
// and the run's heap ceiling (sqlite3_hard_heap_limit64).
#include <sqlite3.h>

#include <cctype>
#include <cstdint>
#include <map>

#include "connection.h"
#include "sql_session.h"

namespace cramq::datalog {

bool is_temp_ddl(const std::string& sql) {
  return sql.rfind("CREATE TEMP ", 0) == 0;
}

namespace {

class SqliteStatement final : public SqlStatement {
 public:
  SqliteStatement(sqlite3* db, sqlite3_stmt* st) : db_(db), st_(st) {}
  ~SqliteStatement() override { sqlite3_finalize(st_); }
  SqliteStatement(const SqliteStatement&) = delete;
  SqliteStatement& operator=(const SqliteStatement&) = delete;

  Status start(const std::vector<SqlParam>& params) override {
    sqlite3_reset(st_);
    bind_params(st_, params);
    status_ = Status::ok();
    first_ = true;
    changes_ = 0;
    // Statements without rows (INSERT, DELETE) run here, so that changes() is right at once.
    rc_ = sqlite3_step(st_);
    if (rc_ == SQLITE_DONE) changes_ = sqlite3_changes(db_);
    if (rc_ != SQLITE_ROW && rc_ != SQLITE_DONE) status_ = sqlite_error(db_);
    return status_;
  }
  bool step() override {
    if (first_) {
      first_ = false;
      return rc_ == SQLITE_ROW;
    }
    if (rc_ != SQLITE_ROW) return false;
    rc_ = sqlite3_step(st_);
    if (rc_ != SQLITE_ROW && rc_ != SQLITE_DONE) status_ = sqlite_error(db_);
    return rc_ == SQLITE_ROW;
  }
  Status status() const override { return status_; }
  void reset() override {
    sqlite3_reset(st_);
    rc_ = SQLITE_DONE;
    first_ = false;
  }
  std::int64_t changes() const override { return changes_; }
  // SQLite keeps the count as an unsigned 32-bit number and returns it as an int: read back as signed,
  // a statement past 2^31 steps counted negative and the growth test could not see it grow. Exact up
  // to 2^32 steps per statement.
  std::int64_t work() const override {
    return static_cast<std::uint32_t>(sqlite3_stmt_status(st_, SQLITE_STMTSTATUS_VM_STEP, 0));
  }
  bool is_null(int col) const override { return sqlite3_column_type(st_, col) == SQLITE_NULL; }
  bool is_integer(int col) const override { return sqlite3_column_type(st_, col) == SQLITE_INTEGER; }
  std::int64_t integer(int col) const override { return sqlite3_column_int64(st_, col); }
  double real(int col) const override { return sqlite3_column_double(st_, col); }
  std::string text(int col) const override {
    const unsigned char* t = sqlite3_column_text(st_, col);
    if (t == nullptr) return {};
    return std::string(reinterpret_cast<const char*>(t),
                       static_cast<std::size_t>(sqlite3_column_bytes(st_, col)));
  }

 private:
  sqlite3* db_;
  sqlite3_stmt* st_;
  int rc_ = SQLITE_DONE;
  bool first_ = false;
  std::int64_t changes_ = 0;
  Status status_;
};

class SqliteSession final : public SqlSession {
 public:
  explicit SqliteSession(sqlite3* db) : db_(db), dialect_(make_sqlite_dialect()) {}
  ~SqliteSession() override {
    limit_memory(0);
    if (prepared_) release_connection(db_);
  }
  SqliteSession(const SqliteSession&) = delete;
  SqliteSession& operator=(const SqliteSession&) = delete;

  Status open(Deadline* deadline) {
    // Pages read, not mapped, and temp tables and sorts in files whatever the connection was opened
    // for, so that a large sort spills to disk instead of counting against the run's heap limit.
    for (const char* pragma : {"PRAGMA mmap_size = 0", "PRAGMA temp_store = FILE"})
      CRAMQ_RETURN_IF_ERROR(run_statement(db_, pragma));
    CRAMQ_RETURN_IF_ERROR(prepare_connection(db_, deadline));
    prepared_ = true;
    return Status::ok();
  }

  Kind kind() const override { return Kind::kSqlite; }
  const SqlDialect& dialect() const override { return *dialect_; }

  Result<std::unique_ptr<SqlStatement>> prepare(const std::string& sql) override {
    sqlite3_stmt* st = nullptr;
    const char* tail = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), static_cast<int>(sql.size()), &st, &tail) != SQLITE_OK) {
      sqlite3_finalize(st);
      return Status(sqlite_error(db_).code(), sqlite_error(db_).message() + " in: " + sql.substr(0, 200));
    }
    for (const char* p = tail; p != nullptr && *p != '\0'; ++p) {
      if (!std::isspace(static_cast<unsigned char>(*p))) {
        sqlite3_finalize(st);
        return Status::invalid_argument("internal SQL holds more than one statement: " + sql.substr(0, 80));
      }
    }
    if (st == nullptr) return Status::invalid_argument("internal SQL holds no statement");
    return std::unique_ptr<SqlStatement>(new SqliteStatement(db_, st));
  }

  Status exec(const std::string& sql) override { return run_statement(db_, sql); }

  Result<std::string> explain(const std::string& sql, const std::vector<SqlParam>& params) override {
    auto st = prepare("EXPLAIN QUERY PLAN " + sql);
    if (!st) return st.status();
    CRAMQ_RETURN_IF_ERROR((*st)->start(params));
    std::string out;
    std::map<std::int64_t, int> depth;
    while ((*st)->step()) {
      std::int64_t id = (*st)->integer(0);
      std::int64_t parent = (*st)->integer(1);
      int d = depth.count(parent) ? depth[parent] + 1 : 0;
      depth[id] = d;
      out += std::string(static_cast<std::size_t>(2 * d), ' ') + (*st)->text(3) + "\n";
    }
    CRAMQ_RETURN_IF_ERROR((*st)->status());
    return out;
  }

  // One read transaction for the whole run: every statement of it (the constants' lookups, the
  // query, the answers' texts) sees one snapshot while an import may be writing, and SQLite locks
  // the file once instead of once per statement. Committed, not rolled back, on every path: the temp
  // tables a run creates for CSV facts stay for the engine's lifetime.
  Status begin_run() override {
    own_transaction_ = sqlite3_get_autocommit(db_) != 0;
    if (own_transaction_) (void)run_statement(db_, "BEGIN");
    return Status::ok();
  }
  void end_run() override {
    if (own_transaction_ && !run_statement(db_, "COMMIT")) (void)run_statement(db_, "ROLLBACK");
    own_transaction_ = false;
  }
  // The authorizer already keeps the main schema read-only, and the Deadline's progress handler
  // bounds every statement.
  Status begin_reads(double) override { return Status::ok(); }
  void end_reads() override {}

  // SQLite's heap limits are process-wide: set to a run's ceiling for the run and restored after, so
  // that one engine's ceiling does not outlive its run.
  void limit_memory(std::int64_t bytes) override {
    if (bytes > 0 && !limited_) {
      hard_ = sqlite3_hard_heap_limit64(-1);
      soft_ = sqlite3_soft_heap_limit64(-1);
      sqlite3_hard_heap_limit64(bytes);
      limited_ = true;
    } else if (bytes <= 0 && limited_) {
      sqlite3_hard_heap_limit64(hard_);
      sqlite3_soft_heap_limit64(soft_);
      limited_ = false;
    }
  }
  std::int64_t memory_used() const override { return sqlite3_memory_used(); }
  bool out_of_memory() const override { return sqlite3_errcode(db_) == SQLITE_NOMEM; }

 private:
  sqlite3* db_;
  std::unique_ptr<SqlDialect> dialect_;
  bool prepared_ = false;
  bool own_transaction_ = false;
  bool limited_ = false;
  sqlite3_int64 hard_ = 0;
  sqlite3_int64 soft_ = 0;
};

}  // namespace

std::unique_ptr<SqlSession> make_sqlite_reader_session(sqlite3* db) {
  return std::make_unique<SqliteSession>(db);
}

Result<std::unique_ptr<SqlSession>> make_sqlite_session(sqlite3* db, Deadline* deadline) {
  auto session = std::make_unique<SqliteSession>(db);
  CRAMQ_RETURN_IF_ERROR(session->open(deadline));
  return std::unique_ptr<SqlSession>(std::move(session));
}

}  // namespace cramq::datalog
