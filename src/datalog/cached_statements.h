// CachedStatements: the fixed SELECTs of the explanation readers (provenance_terms.h,
// provenance_evidence.h), prepared once per session on either backend. Their SQL is written with
// SQLite's numbered parameters (?1, ?2, a number used as often as needed), written as $1, $2 for a
// PostgreSQL session when first prepared (store::with_postgres_placeholders).
#pragma once

#include <cstdint>
#include <initializer_list>
#include <map>
#include <memory>
#include <string>

#include "sql_session.h"

namespace cramq::datalog {

class CachedStatements {
 public:
  explicit CachedStatements(SqlSession& session) : session_(session) {}

  // The statement of `sql` started with `params` (integers), ready for step(); nullptr when it cannot
  // be prepared or started (the caller reads that as "no row": explanations are best effort).
  // The statement stays the cache's; the next run() of the same SQL restarts it.
  SqlStatement* run(const char* sql, std::initializer_list<std::int64_t> params);

 private:
  SqlSession& session_;
  std::map<const char*, std::unique_ptr<SqlStatement>> statements_;  // by the literal's address
};

}  // namespace cramq::datalog
