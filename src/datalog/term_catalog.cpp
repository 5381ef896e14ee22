#include "term_catalog.h"

#include "cramq/core/term.h"
#include "cramq/core/term_key.h"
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

// One seek on the UNIQUE terms.key: the same hash-cons key the importer interned the term by.
std::int64_t SqliteTermCatalog::lookup(const Expr& e, const std::vector<std::int64_t>& args) {
  std::string key;
  switch (e.kind) {
    case ExprKind::kSymbol:
      key = atom_key(TermKind::kAtom, e.name);
      break;
    case ExprKind::kString:
      key = atom_key(TermKind::kString, e.name);
      break;
    case ExprKind::kInt:
    case ExprKind::kTime:
      key = integer_key(e.ival);
      break;
    case ExprKind::kFloat:
      key = float_key(e.fval);
      break;
    case ExprKind::kCompound:
      key = compound_key(e.name, args);
      break;
    default:
      return 0;
  }
  if (!by_key_ &&
      sqlite3_prepare_v2(db_, "SELECT term FROM terms WHERE key = ?1", -1, &by_key_, nullptr) != SQLITE_OK) {
    sqlite3_finalize(by_key_);
    by_key_ = nullptr;
    return 0;
  }
  sqlite3_bind_blob(by_key_, 1, key.data(), static_cast<int>(key.size()), SQLITE_TRANSIENT);
  std::int64_t id = 0;
  if (sqlite3_step(by_key_) == SQLITE_ROW) id = sqlite3_column_int64(by_key_, 0);
  sqlite3_reset(by_key_);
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

void ColumnShares::load(sqlite3* db) {
  shares_.clear();
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(db, "SELECT tbl, col, value, share FROM column_values", -1, &st, nullptr) ==
      SQLITE_OK) {
    while (sqlite3_step(st) == SQLITE_ROW) {
      std::string key = std::string(reinterpret_cast<const char*>(sqlite3_column_text(st, 0))) + "." +
                        reinterpret_cast<const char*>(sqlite3_column_text(st, 1));
      shares_[key][sqlite3_column_int64(st, 2)] = sqlite3_column_double(st, 3);
    }
  }
  sqlite3_finalize(st);
}

double ColumnShares::share(const std::string& table, const std::string& column, std::int64_t id) const {
  auto column_it = shares_.find(table + "." + column);
  if (column_it == shares_.end()) return -1.0;
  auto value_it = column_it->second.find(id);
  return value_it == column_it->second.end() ? 0.0 : value_it->second;
}

}  // namespace cramq::datalog
