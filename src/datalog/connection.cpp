#include "connection.h"

#include <cctype>

#include "median_aggregate.h"
#include "pose_functions.h"

namespace cramq::datalog {

namespace {

// Reads allowed everywhere; writes only to the temp schema, where the iteration driver works.
int authorize(void*, int action, const char* a1, const char*, const char* db, const char*) {
  switch (action) {
    case SQLITE_SELECT:
    case SQLITE_READ:
    case SQLITE_FUNCTION:
    case SQLITE_RECURSIVE:
    case SQLITE_CREATE_TEMP_TABLE:
    case SQLITE_CREATE_TEMP_VIEW:
    case SQLITE_CREATE_TEMP_INDEX:
    case SQLITE_DROP_TEMP_TABLE:
    case SQLITE_DROP_TEMP_VIEW:
    case SQLITE_DROP_TEMP_INDEX:
    case SQLITE_TRANSACTION:  // a run's read transaction; the main schema stays read-only
    case SQLITE_SAVEPOINT:    // batches the CSV rows into temp tables within it
      return SQLITE_OK;
    case SQLITE_INSERT:
    case SQLITE_DELETE:
    case SQLITE_UPDATE:
      if (db && std::string(db) == "temp") return SQLITE_OK;
      return SQLITE_DENY;
    case SQLITE_PRAGMA:
      // Only the schema-free read the engine itself uses for its sanity check.
      if (a1 && std::string(a1) == "user_version") return SQLITE_OK;
      return SQLITE_DENY;
    default:
      return SQLITE_DENY;
  }
}

int progress(void* p) {
  return static_cast<Deadline*>(p)->expired() ? 1 : 0;
}

}  // namespace

void Deadline::start(double seconds) {
  fired = false;
  active = seconds > 0;
  end = std::chrono::steady_clock::now() + std::chrono::microseconds(static_cast<long long>(seconds * 1e6));
}

bool Deadline::expired() {
  if (active && std::chrono::steady_clock::now() > end) fired = true;
  return fired && active;
}

Status prepare_connection(sqlite3* db, Deadline* deadline) {
  sqlite3_db_config(db, SQLITE_DBCONFIG_DEFENSIVE, 1, nullptr);
  sqlite3_extended_result_codes(db, 1);
  sqlite3_set_authorizer(db, authorize, nullptr);
  sqlite3_progress_handler(db, 10000, progress, deadline);
  CRAMQ_RETURN_IF_ERROR(register_pose_functions(db));
  return register_median_aggregate(db);
}

void release_connection(sqlite3* db) {
  unregister_pose_functions(db);
  sqlite3_set_authorizer(db, nullptr, nullptr);
  sqlite3_progress_handler(db, 0, nullptr, nullptr);
}

Status sqlite_error(sqlite3* db) {
  return Status::internal(std::string("SQLite: ") + sqlite3_errmsg(db));
}

Status run_statement(sqlite3* db, std::string_view sql) {
  sqlite3_stmt* st = nullptr;
  const char* tail = nullptr;
  int rc = sqlite3_prepare_v2(db, sql.data(), static_cast<int>(sql.size()), &st, &tail);
  if (rc != SQLITE_OK) {
    sqlite3_finalize(st);
    return sqlite_error(db);
  }
  for (const char* p = tail; p != nullptr && p < sql.data() + sql.size(); ++p) {
    if (!std::isspace(static_cast<unsigned char>(*p))) {
      sqlite3_finalize(st);
      return Status::invalid_argument("internal SQL holds more than one statement: " +
                                      std::string(sql.substr(0, 80)));
    }
  }
  if (st == nullptr) return Status::ok();  // only whitespace or a comment
  do {
    rc = sqlite3_step(st);
  } while (rc == SQLITE_ROW);
  Status status = rc == SQLITE_DONE ? Status::ok() : sqlite_error(db);
  sqlite3_finalize(st);
  return status;
}

void bind_param(sqlite3_stmt* st, int idx, const SqlParam& p) {
  if (p.kind == SqlParam::Kind::kInt)
    sqlite3_bind_int64(st, idx, p.i);
  else if (p.kind == SqlParam::Kind::kReal)
    sqlite3_bind_double(st, idx, p.d);
  else if (p.kind == SqlParam::Kind::kBlob)
    sqlite3_bind_blob(st, idx, p.s.data(), static_cast<int>(p.s.size()), SQLITE_TRANSIENT);
  else
    sqlite3_bind_text(st, idx, p.s.c_str(), static_cast<int>(p.s.size()), SQLITE_TRANSIENT);
}

void bind_params(sqlite3_stmt* st, const std::vector<SqlParam>& params) {
  const int count = sqlite3_bind_parameter_count(st);
  for (int idx = 1; idx <= count && idx <= static_cast<int>(params.size()); ++idx)
    bind_param(st, idx, params[static_cast<std::size_t>(idx - 1)]);
}

}  // namespace cramq::datalog
