#include "sqlite_statement.h"

namespace cramq::report {

Statement& Statement::operator=(Statement&& other) noexcept {
  if (this != &other) {
    sqlite3_finalize(stmt_);
    stmt_ = other.stmt_;
    status_ = std::move(other.status_);
    other.stmt_ = nullptr;
  }
  return *this;
}

Result<Statement> Statement::prepare(sqlite3* db, std::string_view sql) {
  if (db == nullptr) return Status::invalid_argument("no database handle");
  Statement statement;
  if (sqlite3_prepare_v2(db, sql.data(), static_cast<int>(sql.size()), &statement.stmt_, nullptr) !=
      SQLITE_OK) {
    // A failed prepare on a cramq database means the schema is not the one this code was written for.
    return Status::not_supported(std::string("database does not have the cramq schema (") +
                                 sqlite3_errmsg(db) + ")");
  }
  return statement;
}

bool Statement::step() {
  if (!status_.is_ok()) return false;
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc != SQLITE_DONE)
    status_ = Status::io_error(std::string("sqlite: ") + sqlite3_errmsg(sqlite3_db_handle(stmt_)));
  return false;
}

std::string Statement::text(int column) const {
  const unsigned char* p = sqlite3_column_text(stmt_, column);
  if (p == nullptr) return {};
  return std::string(reinterpret_cast<const char*>(p),
                     static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column)));
}

}  // namespace cramq::report
