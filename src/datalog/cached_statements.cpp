#include "cached_statements.h"

#include <cctype>
#include <vector>

namespace cramq::datalog {

std::string with_dialect_params(const std::string& sql, const SqlDialect& dialect) {
  std::string out;
  out.reserve(sql.size());
  bool quoted = false;
  for (std::size_t i = 0; i < sql.size(); ++i) {
    const char c = sql[i];
    if (c == '\'') quoted = !quoted;
    if (c != '?' || quoted || i + 1 >= sql.size() || !std::isdigit(static_cast<unsigned char>(sql[i + 1]))) {
      out += c;
      continue;
    }
    int n = 0;
    while (i + 1 < sql.size() && std::isdigit(static_cast<unsigned char>(sql[i + 1])))
      n = n * 10 + (sql[++i] - '0');
    out += dialect.param(n);
  }
  return out;
}

SqlStatement* CachedStatements::run(const char* sql, std::initializer_list<std::int64_t> params) {
  auto it = statements_.find(sql);
  if (it == statements_.end()) {
    Result<std::unique_ptr<SqlStatement>> prepared =
        session_.prepare(with_dialect_params(sql, session_.dialect()));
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
