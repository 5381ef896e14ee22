#include "provenance_terms.h"

#include <cmath>

#include "cramq/core/term.h"
#include "cramq/core/time.h"
#include "parser.h"

namespace cramq::datalog {

bool is_plain_symbol(const std::string& name) {
  if (name.empty() || name[0] < 'A' || name[0] > 'Z') return false;
  for (char c : name)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_'))
      return false;
  return true;
}

TermReader::~TermReader() {
  sqlite3_finalize(term_);
  sqlite3_finalize(args_);
}

sqlite3_stmt* TermReader::prepared(sqlite3_stmt*& st, const char* sql) {
  if (!st && sqlite3_prepare_v2(db_, sql, -1, &st, nullptr) != SQLITE_OK) {
    sqlite3_finalize(st);
    st = nullptr;
  }
  return st;
}

std::optional<Expr> TermReader::expr(std::int64_t id) {
  auto it = cache_.find(id);
  if (it != cache_.end()) return it->second;
  std::optional<Expr> out;
  sqlite3_stmt* st = prepared(term_, "SELECT kind, functor, ival, fval, arity FROM terms WHERE term = ?1");
  if (st && id > 0 && id < kProgramTermBase) {
    sqlite3_bind_int64(st, 1, id);
    if (sqlite3_step(st) == SQLITE_ROW) {
      Expr e;
      const int kind = sqlite3_column_int(st, 0);
      const unsigned char* f = sqlite3_column_text(st, 1);
      e.name = f ? reinterpret_cast<const char*>(f) : "";
      e.ival = sqlite3_column_int64(st, 2);
      e.fval = sqlite3_column_double(st, 3);
      const int arity = sqlite3_column_int(st, 4);
      bool ok = true;
      switch (static_cast<TermKind>(kind)) {
        case TermKind::kAtom:
          e.kind = ExprKind::kSymbol;
          ok = is_plain_symbol(e.name);
          break;
        case TermKind::kInteger:
          e.kind = ExprKind::kInt;
          break;
        case TermKind::kFloat:
          e.kind = ExprKind::kFloat;
          ok = std::isfinite(e.fval);
          break;
        case TermKind::kString:
          e.kind = ExprKind::kString;
          break;
        case TermKind::kCompound:
          e.kind = ExprKind::kCompound;
          ok = is_plain_symbol(e.name) && arity > 0;
          break;
        default:
          ok = false;
      }
      sqlite3_reset(st);
      if (ok && e.kind == ExprKind::kCompound) {
        std::vector<std::int64_t> arg_ids;
        sqlite3_stmt* a = prepared(args_, "SELECT arg FROM term_args WHERE term = ?1 ORDER BY pos");
        if (a) {
          sqlite3_bind_int64(a, 1, id);
          while (sqlite3_step(a) == SQLITE_ROW) arg_ids.push_back(sqlite3_column_int64(a, 0));
          sqlite3_reset(a);
        }
        ok = static_cast<int>(arg_ids.size()) == arity;
        for (std::size_t i = 0; ok && i < arg_ids.size(); ++i) {
          std::optional<Expr> arg = expr(arg_ids[i]);
          if (arg)
            e.args.push_back(std::move(*arg));
          else
            ok = false;
        }
      }
      if (ok) out = std::move(e);
    } else {
      sqlite3_reset(st);
    }
  }
  cache_[id] = out;
  return out;
}

std::optional<std::int64_t> TermReader::id(const Expr& ground) {
  if (!ground.is_ground()) return std::nullopt;
  const std::int64_t found = catalog_.id(ground);
  if (found <= 0 || found >= kProgramTermBase) return std::nullopt;
  return found;
}

std::optional<std::string> TermReader::constant(const Value& v) {
  switch (v.kind) {
    case ValueKind::kTerm: {
      // A program-only term's id is per run; its text is the program's own notation for it.
      if (v.id >= kProgramTermBase) return v.text;
      std::optional<Expr> e = expr(v.id);
      if (!e) return std::nullopt;
      return expr_to_string(*e);
    }
    case ValueKind::kTime:
      return std::to_string(v.id) + "ns";
    case ValueKind::kWallTime:
      return format_wall_time(v.id);
    case ValueKind::kTask:
    case ValueKind::kFailure:
      return std::to_string(v.id);
    case ValueKind::kNumber:
      // Integers print as integers and reals in their shortest round-trip form: the text reads back.
      if (v.text.empty() || v.text.find_first_of("ni") != std::string::npos) return std::nullopt;
      return v.text;
    case ValueKind::kString:
      return quote_string(v.text);
    default:
      return std::nullopt;  // episodes are compared, not substituted; poses and nulls have no constant
  }
}

}  // namespace cramq::datalog
