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
    case ExprKind::kWallTime:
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

const std::string* DatabaseTermCatalog::text(std::int64_t id) const {
  if (id < kProgramTermBase) return nullptr;
  std::size_t i = static_cast<std::size_t>(id - kProgramTermBase);
  return i < program_.size() ? &program_[i].text : nullptr;
}

// One seek on the UNIQUE terms.key: the same hash-cons key the importer interned the term by.
std::int64_t DatabaseTermCatalog::lookup(const Expr& e, const std::vector<std::int64_t>& args) {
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
    case ExprKind::kWallTime:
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
  if (!by_key_ && !by_key_failed_) {
    auto st = session_.prepare("SELECT term FROM terms WHERE key = " + session_.dialect().param(1));
    if (st)
      by_key_ = std::move(*st);
    else
      by_key_failed_ = true;
  }
  if (!by_key_) return 0;
  std::vector<SqlParam> params(1);
  params[0].kind = SqlParam::Kind::kBlob;
  params[0].s = std::move(key);
  std::int64_t id = 0;
  if (by_key_->start(params) && by_key_->step()) id = by_key_->integer(0);
  by_key_->reset();
  return id;
}

std::int64_t DatabaseTermCatalog::id(const Expr& e) {
  Expr g = e;
  if (g.kind == ExprKind::kTime || g.kind == ExprKind::kWallTime) g.kind = ExprKind::kInt;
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

void ColumnShares::load(SqlSession& session) {
  shares_.clear();
  auto st = session.prepare("SELECT tbl, col, value, share FROM column_values");
  if (!st || !(*st)->start({})) return;
  while ((*st)->step()) shares_[(*st)->text(0) + "." + (*st)->text(1)][(*st)->integer(2)] = (*st)->real(3);
}

double ColumnShares::share(const std::string& table, const std::string& column, std::int64_t id) const {
  auto column_it = shares_.find(table + "." + column);
  if (column_it == shares_.end()) return -1.0;
  auto value_it = column_it->second.find(id);
  return value_it == column_it->second.end() ? 0.0 : value_it->second;
}

}  // namespace cramq::datalog
