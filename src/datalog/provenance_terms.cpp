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

std::optional<Expr> TermReader::expr(std::int64_t id) {
  auto it = cache_.find(id);
  if (it != cache_.end()) return it->second;
  std::optional<Expr> out;
  SqlStatement* st =
      id > 0 && id < kProgramTermBase
          ? statements_.run("SELECT kind, functor, ival, fval, arity FROM terms WHERE term = ?1", {id})
          : nullptr;
  if (st && st->step()) {
    Expr e;
    const int kind = static_cast<int>(st->integer(0));
    e.name = st->text(1);
    e.ival = st->integer(2);
    e.fval = st->real(3);
    const int arity = static_cast<int>(st->integer(4));
    st->reset();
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
    if (ok && e.kind == ExprKind::kCompound) {
      std::vector<std::int64_t> arg_ids;
      if (SqlStatement* a = statements_.run("SELECT arg FROM term_args WHERE term = ?1 ORDER BY pos", {id})) {
        while (a->step()) arg_ids.push_back(a->integer(0));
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
