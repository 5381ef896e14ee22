// A prepared SQLite statement that finalizes itself; internal to cramq_prolog.
#pragma once

#include <string>

#include <sqlite3.h>

#include "cramq/core/status.h"

namespace cramq::prolog {

class Statement {
 public:
  Statement(sqlite3* db, const char* sql) : db_(db) {
    rc_ = sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr);
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  bool ok() const { return rc_ == SQLITE_OK || rc_ == SQLITE_ROW || rc_ == SQLITE_DONE; }
  // True while a row is available; after false, done() says whether the statement finished cleanly.
  bool step() {
    rc_ = sqlite3_step(stmt_);
    return rc_ == SQLITE_ROW;
  }
  bool done() const { return rc_ == SQLITE_DONE; }
  sqlite3_stmt* get() const { return stmt_; }
  Status error(const std::string& context) const {
    return Status::corruption(context + ": " + sqlite3_errmsg(db_));
  }

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
  int rc_ = SQLITE_OK;
};

}  // namespace cramq::prolog
