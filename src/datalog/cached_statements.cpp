#include "cached_statements.h"

#include <vector>

#include "cramq/store/rows.h"

namespace cramq::datalog {

SqlStatement* CachedStatements::run(const char* sql, std::initializer_list<std::int64_t> params) {
  auto it = statements_.find(sql);
  if (it == statements_.end()) {
    Result<std::unique_ptr<SqlStatement>> prepared = session_.prepare(
        session_.kind() == SqlSession::Kind::kPostgres ? store::with_postgres_placeholders(sql)
                                                       : std::string(sql));
    it = statements_.emplace(sql, prepared ? std::move(*prepared) : nullptr).first;
  }
  SqlStatement* st = it->second.get();
  if (st == nullptr) return nullptr;
  std::vector<SqlParam> bound;
  for (std::int64_t p : params) {
    SqlParam param;
    param.i = p;
    bound.push_back(param);
  }
  return st->start(bound) ? st : nullptr;
}

}  // namespace cramq::datalog
