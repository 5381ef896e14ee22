#include "term_catalog.h"

#include "cramq/core/term.h"
#include "parser.h"

namespace cramq::datalog {

namespace {

Term to_term(const Expr& e) {
  switch (e.kind) {
    case ExprKind::kSymbol:
      return Term::atom(e.name);
    case ExprKind::kInt:
      return Term::integer(e.ival);
    case ExprKind::kTime:
      return Term::integer(e.ival);
    case ExprKind::kFloat:
      return Term::real(e.fval);
    case ExprKind::kString:
      return Term::string(e.name);
    case ExprKind::kCompound: {
      std::vector<Term> args;
      for (const Expr& a : e.args) args.push_back(to_term(a));
      return Term::compound(e.name, std::move(args));
    }
    default:
      return Term::atom("_");
  }
}

}  // namespace

const std::string* SqliteTermCatalog::text(std::int64_t id) const {
  if (id < kProgramTermBase) return nullptr;
  std::size_t i = static_cast<std::size_t>(id - kProgramTermBase);
  return i < program_.size() ? &program_[i].text : nullptr;
}

std::int64_t SqliteTermCatalog::lookup(const Expr& e, const std::vector<std::int64_t>& args) {
  std::string sql;
  switch (e.kind) {
    case ExprKind::kSymbol:
      sql = "SELECT term FROM terms WHERE functor = ?1 AND arity = 0 AND kind = 1";
      break;
    case ExprKind::kString:
      sql = "SELECT term FROM terms WHERE functor = ?1 AND arity = 0 AND kind = 4";
      break;
    case ExprKind::kInt:
    case ExprKind::kTime:
      sql = "SELECT term FROM terms WHERE kind = 2 AND ival = ?2";
      break;
    case ExprKind::kFloat:
      sql = "SELECT term FROM terms WHERE kind = 3 AND fval = ?3";
      break;
    case ExprKind::kCompound:
      sql = "SELECT t.term FROM terms t WHERE t.functor = ?1 AND t.arity = " + std::to_string(args.size()) +
            " AND t.kind = 5";
      for (std::size_t i = 0; i < args.size(); ++i) {
        sql +=
            " AND EXISTS (SELECT 1 FROM term_args a WHERE a.term = t.term AND a.pos = " + std::to_string(i) +
            " AND a.arg = " + std::to_string(args[i]) + ")";
      }
      break;
    default:
      return 0;
  }
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &st, nullptr) != SQLITE_OK) {
    sqlite3_finalize(st);
    return 0;
  }
  sqlite3_bind_text(st, 1, e.name.c_str(), static_cast<int>(e.name.size()), SQLITE_TRANSIENT);
  if (sql.find("?2") != std::string::npos) sqlite3_bind_int64(st, 2, e.ival);
  if (sql.find("?3") != std::string::npos) sqlite3_bind_double(st, 3, e.fval);
  std::int64_t id = 0;
  if (sqlite3_step(st) == SQLITE_ROW) id = sqlite3_column_int64(st, 0);
  sqlite3_finalize(st);
  return id;
}

std::int64_t SqliteTermCatalog::id(const Expr& e) {
  Expr g = e;
  if (g.kind == ExprKind::kTime) g.kind = ExprKind::kInt;
  std::string key = std::to_string(static_cast<int>(g.kind)) + ":" + expr_to_string(g);
  auto it = cache_.find(key);
  if (it != cache_.end()) return it->second;
  std::vector<std::int64_t> args;
  bool program_arg = false;
  for (const Expr& a : g.args) {
    args.push_back(id(a));
    program_arg |= args.back() >= kProgramTermBase;
  }
  std::int64_t found = program_arg ? 0 : lookup(g, args);
  if (found == 0) {
    ProgramTerm t;
    t.id = kProgramTermBase + static_cast<std::int64_t>(program_.size());
    Term term = to_term(g);
    t.kind = static_cast<int>(term.kind());
    t.functor = g.kind == ExprKind::kInt || g.kind == ExprKind::kFloat ? "" : g.name;
    t.arity = static_cast<int>(args.size());
    t.ival = g.ival;
    t.has_fval = g.kind == ExprKind::kInt || g.kind == ExprKind::kFloat;
    t.fval = g.kind == ExprKind::kInt ? static_cast<double>(g.ival) : g.fval;
    t.text = term.to_string();
    t.args = args;
    program_.push_back(t);
    found = t.id;
  }
  cache_[key] = found;
  return found;
}

}  // namespace cramq::datalog
