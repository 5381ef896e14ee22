// The PostgreSQL SqlSession, over the libpq connection store::Database opened (libpq only).
//
// Read-only guarantees (docs/postgresql.md, "Queries"): the session's default transactions are read
// only (`default_transaction_read_only`), and a run's reads and its temp-table rows happen in one
// `REPEATABLE READ READ ONLY` transaction (one snapshot, as SQLite's read transaction) whose
// `statement_timeout` is the run's --timeout. PostgreSQL refuses CREATE TABLE in a read-only
// transaction, temporary or not, so the run's temp-table DDL (and only that: statements that start
// with `CREATE TEMP ` or drop a `pg_temp.` table or view, without a `;`) runs before it, each in a
// short `BEGIN READ WRITE` transaction of its own; those tables live in the session's private pg_temp
// schema. Parameters are bound (PQexecParams) with their types declared, so that a constant is never
// SQL text and `SELECT $1` has the type of its value.
#include <libpq-fe.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "connection.h"
#include "sql_session.h"

namespace cramq::datalog {

namespace {

// Type OIDs of pg_type (stable: they are part of PostgreSQL's catalog bootstrap).
constexpr Oid kInt2 = 21;
constexpr Oid kInt4 = 23;
constexpr Oid kInt8 = 20;
constexpr Oid kOid = 26;
constexpr Oid kFloat8 = 701;
constexpr Oid kNumeric = 1700;
constexpr Oid kText = 25;
constexpr Oid kBytea = 17;

bool starts_with(const std::string& s, std::string_view prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

bool is_pg_temp_ddl(const std::string& sql) {
  return sql.find(';') == std::string::npos &&
         (is_temp_ddl(sql) || starts_with(sql, "DROP TABLE IF EXISTS pg_temp.") ||
          starts_with(sql, "DROP VIEW IF EXISTS pg_temp."));
}

// The server's primary message (one line), or libpq's.
std::string server_message(const PGresult* r, PGconn* conn) {
  const char* primary = r ? PQresultErrorField(r, PG_DIAG_MESSAGE_PRIMARY) : nullptr;
  std::string m = primary ? primary : PQerrorMessage(conn);
  while (!m.empty() && (m.back() == '\n' || m.back() == ' ')) m.pop_back();
  if (std::size_t nl = m.find('\n'); nl != std::string::npos) m = m.substr(0, nl);
  return m;
}

// A failed result as a Status: a cancelled statement (statement_timeout, SQLSTATE 57014) is Timeout;
// a lost connection IOError; anything else the server refused Internal, as SQLite's errors.
Status result_error(const PGresult* r, PGconn* conn) {
  const char* state = r ? PQresultErrorField(r, PG_DIAG_SQLSTATE) : nullptr;
  const std::string m = "PostgreSQL: " + server_message(r, conn);
  if (state && std::strcmp(state, "57014") == 0) return Status::timeout(m);
  if (PQstatus(conn) != CONNECTION_OK) return Status::io_error(m);
  return Status::internal(m);
}

struct Bound {
  std::vector<Oid> types;
  std::vector<std::string> texts;
  std::vector<const char*> values;
  std::vector<int> lengths;
  std::vector<int> formats;

  explicit Bound(const std::vector<SqlParam>& params) {
    texts.reserve(params.size());
    for (const SqlParam& p : params) {
      switch (p.kind) {
        case SqlParam::Kind::kInt:
          types.push_back(kInt8);
          texts.push_back(std::to_string(p.i));
          formats.push_back(0);
          break;
        case SqlParam::Kind::kReal: {
          types.push_back(kFloat8);
          char number[32];
          if (p.d != p.d)
            std::snprintf(number, sizeof number, "NaN");
          else if (p.d > 1.7976931348623157e308)
            std::snprintf(number, sizeof number, "Infinity");
          else if (p.d < -1.7976931348623157e308)
            std::snprintf(number, sizeof number, "-Infinity");
          else
            std::snprintf(number, sizeof number, "%.17g", p.d);
          texts.emplace_back(number);
          formats.push_back(0);
          break;
        }
        case SqlParam::Kind::kText:
          types.push_back(kText);
          texts.push_back(p.s);
          formats.push_back(0);
          break;
        case SqlParam::Kind::kBlob:
          types.push_back(kBytea);
          texts.push_back(p.s);
          formats.push_back(1);
          break;
      }
    }
    for (const std::string& t : texts) {
      values.push_back(t.c_str());
      lengths.push_back(static_cast<int>(t.size()));
    }
  }
};

class PostgresSession;

class PostgresStatement final : public SqlStatement {
 public:
  PostgresStatement(PostgresSession& session, std::string sql) : session_(session), sql_(std::move(sql)) {}
  ~PostgresStatement() override { PQclear(result_); }
  PostgresStatement(const PostgresStatement&) = delete;
  PostgresStatement& operator=(const PostgresStatement&) = delete;

  Status start(const std::vector<SqlParam>& params) override;
  bool step() override { return result_ != nullptr && ++row_ < PQntuples(result_); }
  Status status() const override { return status_; }
  void reset() override {
    PQclear(result_);
    result_ = nullptr;
    row_ = -1;
  }
  std::int64_t changes() const override { return changes_; }
  std::int64_t work() const override { return 0; }

  bool is_null(int col) const override { return PQgetisnull(result_, row_, col) != 0; }
  bool is_integer(int col) const override {
    const Oid type = PQftype(result_, col);
    if (type == kInt8 || type == kInt4 || type == kInt2 || type == kOid) return true;
    if (type != kNumeric) return false;
    // numeric keeps what it was given: an integer has no point and no exponent.
    const char* v = PQgetvalue(result_, row_, col);
    return std::strpbrk(v, ".eENI") == nullptr;
  }
  std::int64_t integer(int col) const override {
    const char* v = PQgetvalue(result_, row_, col);
    if (is_integer(col)) return std::strtoll(v, nullptr, 10);
    return static_cast<std::int64_t>(std::strtod(v, nullptr));
  }
  double real(int col) const override {
    const char* v = PQgetvalue(result_, row_, col);
    if (std::strcmp(v, "Infinity") == 0) return 1.0 / 0.0;
    if (std::strcmp(v, "-Infinity") == 0) return -1.0 / 0.0;
    return std::strtod(v, nullptr);
  }
  std::string text(int col) const override {
    return std::string(PQgetvalue(result_, row_, col),
                       static_cast<std::size_t>(PQgetlength(result_, row_, col)));
  }

 private:
  PostgresSession& session_;
  std::string sql_;
  PGresult* result_ = nullptr;
  int row_ = -1;
  std::int64_t changes_ = 0;
  Status status_;
};

class PostgresSession final : public SqlSession {
 public:
  PostgresSession(PGconn* conn, Deadline* deadline)
      : conn_(conn), deadline_(deadline), dialect_(make_postgres_dialect()) {}
  ~PostgresSession() override { end_reads(); }
  PostgresSession(const PostgresSession&) = delete;
  PostgresSession& operator=(const PostgresSession&) = delete;

  Status open() { return exec("SET default_transaction_read_only = on"); }

  Kind kind() const override { return Kind::kPostgres; }
  const SqlDialect& dialect() const override { return *dialect_; }

  Result<std::unique_ptr<SqlStatement>> prepare(const std::string& sql) override {
    // The engine's SQL holds constants only as parameters, so a `;` means two statements.
    if (sql.find(';') != std::string::npos)
      return Status::invalid_argument("internal SQL holds more than one statement: " + sql.substr(0, 80));
    return std::unique_ptr<SqlStatement>(new PostgresStatement(*this, sql));
  }

  Status exec(const std::string& sql) override {
    auto st = prepare(sql);
    if (!st) return st.status();
    return (*st)->start({});
  }

  Result<std::string> explain(const std::string& sql, const std::vector<SqlParam>& params) override {
    auto st = prepare("EXPLAIN " + sql);
    if (!st) return st.status();
    CRAMQ_RETURN_IF_ERROR((*st)->start(params));
    std::string out;
    while ((*st)->step()) out += (*st)->text(0) + "\n";
    return out;
  }

  Status begin_run() override { return Status::ok(); }
  void end_run() override {}
  Status begin_reads(double timeout_seconds) override {
    CRAMQ_RETURN_IF_ERROR(raw("BEGIN ISOLATION LEVEL REPEATABLE READ READ ONLY"));
    in_reads_ = true;
    if (timeout_seconds > 0) {
      // The server cancels a statement that runs past it (SQLSTATE 57014 -> Timeout); the Deadline
      // is checked before each statement as well.
      const long long ms = std::max(1LL, static_cast<long long>(timeout_seconds * 1000));
      CRAMQ_RETURN_IF_ERROR(raw("SET LOCAL statement_timeout = " + std::to_string(ms)));
    }
    return Status::ok();
  }
  void end_reads() override {
    if (!in_reads_) return;
    in_reads_ = false;
    if (!raw("COMMIT")) (void)raw("ROLLBACK");
  }

  void limit_memory(std::int64_t) override {}
  std::int64_t memory_used() const override { return 0; }
  bool out_of_memory() const override { return false; }

  // Runs `sql` with `params`: the result (owned by the caller) or the error.
  Result<PGresult*> run(const std::string& sql, const std::vector<SqlParam>& params) {
    if (deadline_ && deadline_->expired()) return Status::timeout("PostgreSQL: the run's deadline passed");
    if (is_pg_temp_ddl(sql)) {
      if (in_reads_)
        return Status::internal("temp-table DDL inside the read-only transaction: " + sql.substr(0, 80));
      if (!params.empty()) return Status::internal("temp-table DDL with parameters: " + sql.substr(0, 80));
      // One simple-query message, one round trip; `sql` holds no `;` (is_pg_temp_ddl).
      return result_of(PQexec(conn_, ("BEGIN READ WRITE; " + sql + "; COMMIT").c_str()));
    }
    Bound b(params);
    return result_of(PQexecParams(conn_, sql.c_str(), static_cast<int>(params.size()), b.types.data(),
                                  b.values.data(), b.lengths.data(), b.formats.data(), 0));
  }

 private:
  Result<PGresult*> result_of(PGresult* r) {
    const ExecStatusType s = r ? PQresultStatus(r) : PGRES_FATAL_ERROR;
    if (s == PGRES_TUPLES_OK || s == PGRES_COMMAND_OK) return r;
    Status status = result_error(r, conn_);
    PQclear(r);
    // A statement that failed outside the run's transaction may leave the DDL's open.
    if (!in_reads_ && PQtransactionStatus(conn_) != PQTRANS_IDLE) PQclear(PQexec(conn_, "ROLLBACK"));
    return status;
  }
  Status raw(const std::string& sql) {
    Result<PGresult*> r = result_of(PQexec(conn_, sql.c_str()));
    if (!r) return r.status();
    PQclear(*r);
    return Status::ok();
  }

  PGconn* conn_;
  Deadline* deadline_;
  std::unique_ptr<SqlDialect> dialect_;
  bool in_reads_ = false;
};

Status PostgresStatement::start(const std::vector<SqlParam>& params) {
  PQclear(result_);
  result_ = nullptr;
  row_ = -1;
  changes_ = 0;
  Result<PGresult*> r = session_.run(sql_, params);
  if (!r) {
    status_ = r.status();
    return status_;
  }
  result_ = *r;
  status_ = Status::ok();
  const char* tuples = PQcmdTuples(result_);
  if (tuples && *tuples) changes_ = std::strtoll(tuples, nullptr, 10);
  return status_;
}

}  // namespace

Result<std::unique_ptr<SqlSession>> make_postgres_session(void* pgconn, Deadline* deadline) {
  if (pgconn == nullptr) return Status::invalid_argument("no PostgreSQL connection");
  auto session = std::make_unique<PostgresSession>(static_cast<PGconn*>(pgconn), deadline);
  CRAMQ_RETURN_IF_ERROR(session->open());
  return std::unique_ptr<SqlSession>(std::move(session));
}

}  // namespace cramq::datalog
