#include "lower.h"

#include <algorithm>
#include <cctype>
#include <functional>

#include "cramq/core/term.h"
#include "dependency_graph.h"
#include "lower_internal.h"
#include "parser.h"
#include "plan.h"
#include "table_names.h"

namespace cramq::datalog {

std::string SqlParam::to_string() const {
  switch (kind) {
    case Kind::kInt:
      return std::to_string(i);
    case Kind::kReal:
      return format_float(d);
    case Kind::kText:
      return quote_string(s);
    case Kind::kBlob:
      return "<" + std::to_string(s.size()) + " bytes>";
  }
  return "?";
}

namespace {

std::string join(const std::vector<std::string>& parts, const std::string& sep) {
  std::string s;
  for (std::size_t i = 0; i < parts.size(); ++i) s += (i ? sep : "") + parts[i];
  return s;
}

// Conditions in order, each once (reused rows and shared episodes repeat some).
std::vector<std::string> unique(const std::vector<std::string>& parts) {
  std::vector<std::string> out;
  for (const std::string& p : parts)
    if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
  return out;
}

std::string from_sql(const Scope& s, const std::string& terms, const std::string& term_args);
std::string union_of(const std::vector<std::string>& selects);
bool is_pattern_table(const std::string& from_item, const std::string& terms, const std::string& term_args);
void vars_in(const Expr& e, std::set<std::string>& out);

}  // namespace

std::string Lowerer::param(const SqlParam& value) {
  std::string key = std::to_string(static_cast<int>(value.kind)) + ":" + value.to_string();
  auto it = param_index_.find(key);
  if (it != param_index_.end()) return d_.param(it->second);
  params_.push_back(value);
  int index = static_cast<int>(params_.size());
  param_index_[key] = index;
  return d_.param(index);
}

std::string Lowerer::int_param(std::int64_t v) {
  SqlParam p;
  p.kind = SqlParam::Kind::kInt;
  p.i = v;
  return param(p);
}

std::string Lowerer::text_param(const std::string& v) {
  SqlParam p;
  p.kind = SqlParam::Kind::kText;
  p.s = v;
  return param(p);
}

std::string Lowerer::fval(const std::string& term_sql) const {
  return "(SELECT fval FROM " + terms_src_ + " WHERE term = " + term_sql + ")";
}

std::string Lowerer::const_sql(const Expr& e, Type column) {
  switch (column) {
    case Type::kTerm:
    case Type::kUnknown:
      if (e.kind == ExprKind::kTime || e.kind == ExprKind::kWallTime) return int_param(e.ival);
      return term_param(e);
    case Type::kString:
      if (e.kind == ExprKind::kString) return text_param(e.name);
      return text_param(expr_to_string(e));
    case Type::kNumber:
    case Type::kTime:
    case Type::kWallTime:
      if (e.kind == ExprKind::kFloat) {
        SqlParam p;
        p.kind = SqlParam::Kind::kReal;
        p.d = e.fval;
        return param(p);
      }
      return int_param(e.ival);
    default:
      return int_param(e.ival);
  }
}

std::string Lowerer::string_of(const std::string& term_sql) const {
  return "(SELECT functor FROM " + terms_src_ + " WHERE term = " + term_sql + " AND kind = 4)";
}

void Lowerer::equate(Scope& s, const Binding& b, const std::string& sql, Type column) {
  if (b.sql == sql) return;
  if (b.type == Type::kTerm && column == Type::kString) {
    s.where.push_back(string_of(b.sql) + " = " + sql);
  } else if (b.type == Type::kString && column == Type::kTerm) {
    s.where.push_back(b.sql + " = " + string_of(sql));
  } else if (b.type == Type::kTerm &&
             (column == Type::kNumber || column == Type::kTime || column == Type::kWallTime)) {
    s.where.push_back(fval(b.sql) + " = " + sql);
  } else if ((b.type == Type::kNumber || b.type == Type::kTime || b.type == Type::kWallTime) &&
             column == Type::kTerm) {
    s.where.push_back(b.sql + " = " + fval(sql));
  } else {
    s.where.push_back(b.sql + " = " + sql);
  }
}

void Lowerer::bind(Scope& s, const Expr& e, const std::string& sql, Type column) {
  switch (e.kind) {
    case ExprKind::kAnon:
      return;
    case ExprKind::kVar: {
      if (const Binding* b = s.lookup(e.name)) {
        equate(s, *b, sql, column);
      } else {
        s.vars[e.name] = Binding{sql, column};
      }
      return;
    }
    case ExprKind::kCompound:
      if (!e.is_ground()) {
        std::string t = alias("t");
        match_compound(s, e, t, stored_value(sql));
        s.where.push_back(t + ".term = " + sql);
        return;
      }
      [[fallthrough]];
    default:
      s.where.push_back(sql + " = " + const_sql(e, column));
      return;
  }
}

bool Lowerer::stored_value(const std::string& sql) const {
  if (terms_src_ == "terms") return true;  // no program terms: every source is the database's
  const std::size_t dot = sql.find('.');
  if (dot == std::string::npos) return false;
  for (char c : sql)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.')) return false;
  return stored_aliases_.count(sql.substr(0, dot)) > 0;
}

std::string Lowerer::stored_alias(const char* prefix) {
  std::string a = alias(prefix);
  stored_aliases_.insert(a);
  return a;
}

bool Lowerer::holds_known_value(const Scope& s, const Expr& e, bool variables_only) const {
  if (e.kind == ExprKind::kVar) {
    const Binding* b = s.lookup(e.name);
    return b && b->type == Type::kTerm;
  }
  if (e.kind == ExprKind::kAnon) return false;
  if (e.kind != ExprKind::kCompound) return !variables_only;
  if (e.is_ground()) return !variables_only;
  for (const Expr& a : e.args)
    if (holds_known_value(s, a, variables_only)) return true;
  return false;
}

bool Lowerer::singleton(const std::string& var) {
  if (!current_) return false;
  auto it = occurrences_.find(current_);
  if (it == occurrences_.end()) {
    std::map<std::string, int> counts;
    std::function<void(const Expr&)> count = [&](const Expr& e) {
      if (e.kind == ExprKind::kVar) ++counts[e.name];
      for (const Expr& a : e.args) count(a);
    };
    for (const Expr& a : current_->head.args) count(a);
    for (const Literal& l : current_->body) {
      if (l.kind == LiteralKind::kCompare) {
        count(l.lhs);
        count(l.rhs);
      } else {
        if (l.atom.episode) ++counts[*l.atom.episode];
        for (const Expr& a : l.atom.args) count(a);
      }
    }
    it = occurrences_.emplace(current_, std::move(counts)).first;
  }
  auto n = it->second.find(var);
  return n != it->second.end() && n->second == 1;
}

void Lowerer::match_compound(Scope& s, const Expr& e, const std::string& t, bool stored) {
  // A term read from the database's own tables is one of its terms, and so are its arguments: only a
  // value that may be the program's own term needs the view that adds the program's terms, which
  // SQLite can only materialise, without an index, once per use.
  const std::string terms = stored ? "terms" : terms_src_;
  const std::string term_args = stored ? "term_args" : term_args_src_;
  if (stored) stored_aliases_.insert(t);
  // An argument that holds a known value (a variable bound by an earlier literal, or a ground term) is
  // matched first, bottom-up: its terms are found through term_args' (arg, pos) index, and from them
  // the terms that hold them, each by key. Terms first would list every term of the functor for each
  // row (Fragile(o), Holds(ObjectInHand(o), t) walked every ObjectInHand term per object; a second
  // TaskGoal(b, Achieve(ObjectInHand(obj))) every Achieve term per first task). Where the known value
  // is a variable of an earlier literal, the pattern's tables keep this order (pinned, see from_sql).
  std::size_t first = e.args.size();
  for (std::size_t i = 0; i < e.args.size() && first == e.args.size(); ++i)
    if (holds_known_value(s, e.args[i], false)) first = i;
  const bool pin = holds_known_value(s, e, true);
  auto match_argument = [&](std::size_t i) {
    std::string a = stored ? stored_alias("a") : alias("a");
    if (pin) s.pinned_patterns.insert(a);
    const Expr& arg = e.args[i];
    if (i == first && arg.kind == ExprKind::kCompound && !arg.is_ground()) {
      // The argument's own terms first, then the rows of term_args that hold them.
      std::string inner = alias("t");
      match_compound(s, arg, inner, stored);
      s.from.push_back(term_args + " AS " + a);
      s.where.push_back(a + ".arg = " + inner + ".term");
    } else {
      s.from.push_back(term_args + " AS " + a);
      bind(s, arg, a + ".arg", Type::kTerm);
    }
    s.where.push_back(a + ".term = " + t + ".term");
    s.where.push_back(a + ".pos = " + std::to_string(i));
  };
  if (first < e.args.size()) match_argument(first);
  s.from.push_back(terms + " AS " + t);
  s.where.push_back(t + ".functor = " + text_param(e.name));
  s.where.push_back(t + ".arity = " + std::to_string(e.args.size()));
  s.where.push_back(t + ".kind = 5");
  // A variable that occurs nowhere else in the rule (`loc` of Achieve(Loc(Robot, loc)) in a rule that
  // does not read it) matches any argument, as `_` does: no row of term_args for it.
  for (std::size_t i = 0; i < e.args.size(); ++i)
    if (i != first && e.args[i].kind != ExprKind::kAnon &&
        !(e.args[i].kind == ExprKind::kVar && singleton(e.args[i].name)))
      match_argument(i);
  if (pin) s.pinned_patterns.insert(t);
}

void Lowerer::bind_pattern_once(Scope& s, const Expr& e, const std::string& sql) {
  std::set<std::string> vars;
  vars_in(e, vars);
  bool fresh = true;
  for (const std::string& v : vars) fresh = fresh && s.lookup(v) == nullptr;
  // Pinned as from_sql pins: a table of a later literal precedes it (pattern tables stay free until then).
  bool pinned = false;
  if (s.free_tables != static_cast<std::size_t>(-1))
    for (std::size_t i = s.free_tables; i < s.from.size(); ++i)
      pinned = pinned || !is_pattern_table(s.from[i], terms_src_, term_args_src_);
  if (e.kind != ExprKind::kCompound || e.is_ground() || !fresh || !pinned) {
    bind(s, e, sql, Type::kTerm);
    return;
  }
  // A pattern that depends on no earlier literal, in the pinned part of the join: its matching terms
  // are the same for every row before it, so they are found once (DISTINCT keeps SQLite from
  // flattening the subquery back into the join) instead of once per row (Holds(Loc(Robot, p), t) at
  // 1,000 query times walked every Loc term 1,000 times; a task's goal pattern cost four seeks per
  // task where a lookup in the listed terms is one).
  Scope inner;
  std::string t = alias("t");
  const bool stored = stored_value(sql);
  match_compound(inner, e, t, stored);
  std::string p = stored ? stored_alias("p") : alias("p");
  add_pattern_list(s, inner, p, t + ".term AS term", stored);
  s.where.push_back(p + ".term = " + sql);
}

void Lowerer::add_pattern_list(Scope& s, const Scope& inner, const std::string& p, std::string columns,
                               bool stored) {
  int k = 0;
  for (const auto& [name, b] : inner.vars) {
    std::string column = "v" + std::to_string(k++);
    columns += ", " + b.sql + " AS " + column;
    s.vars[name] = Binding{p + "." + column, Type::kTerm};
  }
  check_join_width(inner.from.size());
  s.from.push_back("(SELECT DISTINCT " + columns +
                   from_sql(inner, stored ? "terms" : terms_src_, stored ? "term_args" : term_args_src_) +
                   " WHERE " + join(unique(inner.where), " AND ") + ") AS " + p);
}

void Lowerer::episode_pattern_terms(Scope& s, const Expr& pattern, const std::string& episode,
                                    const std::string& sql) {
  // Per episode, the pattern's terms that have an occasion in it, listed once per statement (DISTINCT
  // keeps SQLite from flattening it; it indexes the list on the episode). A row then tries only its
  // episode's few terms (Loc(Robot, p): the places this episode's robot was at), where a list of the
  // pattern's terms over all episodes would be tried whole for each row, and grow with the corpus.
  Scope inner;
  std::string t = alias("t");
  match_compound(inner, pattern, t, true);
  std::string o = stored_alias("oc");
  inner.from.push_back("occasions AS " + o);
  inner.where.push_back(o + ".term = " + t + ".term");
  std::string p = stored_alias("pe");
  add_pattern_list(s, inner, p, o + ".episode AS episode, " + t + ".term AS term", true);
  s.where.push_back(p + ".episode = " + episode);
  s.where.push_back(p + ".term = " + sql);
}

double Lowerer::bind_constant(Scope& s, const std::string& table, const std::string& column,
                              const std::string& sql, const Expr& e) {
  const std::int64_t id = cat_.id(e);
  std::string condition = sql + " = " + int_param(id);
  const double share = cat_.share(table, column, id);
  // A value the column does not hold gets a small share, not 0: the plan must stay sane if it appears.
  s.where.push_back(share < 0 ? condition : d_.with_share(condition, std::max(share, 1e-6)));
  return share;
}

void Lowerer::bind_episode(Scope& s, const Atom& a, const std::string& sql) {
  Expr v;
  v.kind = ExprKind::kVar;
  v.name = episode_var_of(a);
  bind(s, v, sql, Type::kEpisode);
}

void Lowerer::anchor(Scope& s, const Atom& a, const Expr& entity) {
  if (entity.kind == ExprKind::kVar) s.anchors.insert({episode_var_of(a), entity.name});
}

void Lowerer::defer_episode(Scope& s, const Atom& a, const std::vector<const Expr*>& entities,
                            const std::string& lookup) {
  Scope::Deferred d{episode_var_of(a), lookup, {}};
  for (const Expr* e : entities)
    if (e->kind == ExprKind::kVar) d.anchors.push_back(e->name);
  s.deferred.push_back(std::move(d));
}

void Lowerer::flush_deferred(Scope& s) {
  std::vector<Scope::Deferred> pending;
  pending.swap(s.deferred);
  for (const Scope::Deferred& d : pending) {
    bool anchored = false;
    for (const std::string& e : d.anchors) anchored |= s.anchored(d.episode_var, e);
    if (anchored) continue;
    Expr v;
    v.kind = ExprKind::kVar;
    v.name = d.episode_var;
    bind(s, v, d.lookup, Type::kEpisode);
  }
}

std::string Lowerer::expr_sql(Scope& s, const Expr& e, Type hint, Type* type) {
  Type dummy;
  if (!type) type = &dummy;
  switch (e.kind) {
    case ExprKind::kVar: {
      const Binding* b = s.lookup(e.name);
      if (!b) {
        *type = Type::kUnknown;
        return "NULL";  // unreachable after check: every read variable is bound
      }
      *type = b->type;
      return b->sql;
    }
    case ExprKind::kInt:
      *type = Type::kNumber;
      return int_param(e.ival);
    case ExprKind::kFloat: {
      *type = Type::kNumber;
      SqlParam p;
      p.kind = SqlParam::Kind::kReal;
      p.d = e.fval;
      return param(p);
    }
    case ExprKind::kTime:
      *type = Type::kTime;
      return int_param(e.ival);
    case ExprKind::kWallTime:
      *type = Type::kWallTime;
      return int_param(e.ival);
    case ExprKind::kString:
      if (hint == Type::kString) {
        *type = Type::kString;
        return text_param(e.name);
      }
      *type = Type::kTerm;
      return term_param(e);
    case ExprKind::kSymbol:
    case ExprKind::kCompound:
      *type = Type::kTerm;
      return term_param(e);
    case ExprKind::kArith: {
      Type ta, tb;
      std::string a = expr_sql(s, e.args[0], Type::kNumber, &ta);
      std::string b = expr_sql(s, e.args[1], Type::kNumber, &tb);
      a = numeric(a, ta);
      b = numeric(b, tb);
      *type = arith_type(e.op, ta, tb);
      if (*type == Type::kUnknown) *type = Type::kNumber;  // E051 already (check.cpp)
      // NULLIF: x / 0 is NULL (no answer) on every backend; PostgreSQL would raise an error instead.
      if (e.op == '/') return "(" + d_.to_real(a) + " / NULLIF(" + b + ", 0))";
      return "(" + a + " " + std::string(1, e.op) + " " + b + ")";
    }
    default:
      *type = Type::kUnknown;
      return "NULL";
  }
}

std::string Lowerer::relation(const std::string& key, std::size_t literal_index) const {
  if (literal_index == delta_literal_) {
    auto it = delta_rel_.find(key);
    if (it != delta_rel_.end()) return it->second;
  }
  auto it = rel_.find(key);
  return it == rel_.end() ? "missing_" + key_identifier(key) : it->second;
}

void Lowerer::lower_atom(Scope& s, const Atom& a, int variant, std::size_t literal_index) {
  if (const BuiltinInfo* b = find_builtin(a.pred, a.closure, a.args.size())) {
    lower_builtin(s, *b, a, variant);
    return;
  }
  std::string key = PredicateDef::key_of(a.pred, a.closure, a.args.size());
  const PredicateDef& def = p_.preds.at(key);
  std::string u = alias("u");
  s.from.push_back(relation(key, literal_index) + " AS " + u);
  if (def.episodic) bind_episode(s, a, u + ".ep");
  for (std::size_t i = 0; i < a.args.size(); ++i)
    bind(s, a.args[i], u + ".c" + std::to_string(i), def.types[i]);
}

namespace {
// A FROM item that takes a term pattern apart (terms or term_args).
// A pattern's tables are the database's terms tables or, where the value may be a program term, `terms`
// and `term_args` (the views that add the program's terms).
bool is_pattern_table(const std::string& from_item, const std::string& terms, const std::string& term_args) {
  for (const std::string& table : {std::string("terms"), std::string("term_args"), terms, term_args})
    if (from_item.rfind(table + " AS ", 0) == 0) return true;
  return false;
}

// ` FROM a, b CROSS JOIN c ...` (see Scope::free_tables), or "" without tables. Tables that take a
// term pattern apart also stay free while no later literal's table has been pinned: they match a
// column of the first literal's rows (TaskGoal(t, Achieve(ObjectInHand(o))) after Task(t)), hold each
// term once for all episodes, and starting from them (the goal terms that match, then their tasks) is
// often the best order.
// `selects` joined by UNION, nested so that no compound SELECT has more terms than SQLite allows
// (SQLITE_MAX_COMPOUND_SELECT, 500 by default): the rules of a predicate with 600 rules are a UNION of
// two subqueries of at most 500.
std::string union_of(const std::vector<std::string>& selects) {
  constexpr std::size_t kMaxTerms = 500;
  if (selects.size() <= kMaxTerms) return join(selects, "\n    UNION ");
  std::vector<std::string> groups;
  for (std::size_t i = 0; i < selects.size(); i += kMaxTerms) {
    const auto end = selects.begin() + static_cast<std::ptrdiff_t>(std::min(selects.size(), i + kMaxTerms));
    const std::vector<std::string> part(selects.begin() + static_cast<std::ptrdiff_t>(i), end);
    groups.push_back("SELECT * FROM (" + join(part, "\n    UNION ") + ") AS cramq_u" +
                     std::to_string(i / kMaxTerms));
  }
  return union_of(groups);
}

std::string from_sql(const Scope& s, const std::string& terms, const std::string& term_args) {
  if (s.from.empty()) return "";
  std::string out = " FROM " + s.from[0];
  bool pinned = false;
  for (std::size_t i = 1; i < s.from.size(); ++i) {
    pinned = pinned || (i >= s.free_tables &&
                        (!is_pattern_table(s.from[i], terms, term_args) ||
                         s.pinned_patterns.count(s.from[i].substr(s.from[i].rfind(' ') + 1)) > 0));
    out += (pinned ? " CROSS JOIN " : ", ") + s.from[i];
  }
  return out;
}

void vars_in(const Expr& e, std::set<std::string>& out) {
  if (e.kind == ExprKind::kVar) out.insert(e.name);
  for (const Expr& a : e.args) vars_in(a, out);
}

// The variables a literal mentions, with the episode variable of an atom tied to an episode.
std::set<std::string> literal_vars(const ResolvedProgram& p, const Literal& l) {
  std::set<std::string> out;
  if (l.kind == LiteralKind::kCompare) {
    vars_in(l.lhs, out);
    vars_in(l.rhs, out);
    return out;
  }
  for (const Expr& a : l.atom.args) vars_in(a, out);
  const BuiltinInfo* b = find_builtin(l.atom.pred, l.atom.closure, l.atom.args.size());
  bool episodic = b ? b->episodic : false;
  if (!b) {
    auto it = p.preds.find(PredicateDef::key_of(l.atom.pred, l.atom.closure, l.atom.args.size()));
    episodic = it == p.preds.end() || it->second.episodic;
  }
  if (episodic || l.atom.episode) out.insert(episode_var_of(l.atom));
  return out;
}

std::string exists_sql(const Scope& sub, const std::string& terms, const std::string& term_args) {
  std::string s = "SELECT 1";
  if (!sub.from.empty()) s += from_sql(sub, terms, term_args);
  if (!sub.where.empty()) s += " WHERE " + join(unique(sub.where), " AND ");
  return s;
}
}  // namespace

void Lowerer::lower_literal(Scope& s, const Clause& c, const Literal& l, std::size_t index, int mask) {
  (void)c;
  switch (l.kind) {
    case LiteralKind::kAtom: {
      int variant = 0;
      if (const BuiltinInfo* b = find_builtin(l.atom.pred, l.atom.closure, l.atom.args.size())) {
        if (builtin_variants(*b, l.atom) > 1) variant = (mask >> index) & 1;
      }
      lower_atom(s, l.atom, variant, index);
      return;
    }
    case LiteralKind::kNegated: {
      flush_deferred(s);
      if (inline_negation(s, l.atom)) return;
      int variants = 1;
      if (const BuiltinInfo* b = find_builtin(l.atom.pred, l.atom.closure, l.atom.args.size()))
        variants = builtin_variants(*b, l.atom);
      for (int v = 0; v < variants; ++v) {
        Scope sub;
        sub.outer = &s;
        lower_atom(sub, l.atom, v, index);
        flush_deferred(sub);
        s.where.push_back("NOT EXISTS (" + exists_sql(sub, terms_src_, term_args_src_) + ")");
      }
      return;
    }
    case LiteralKind::kCompare: {
      flush_deferred(s);
      bool lhs_bound = true, rhs_bound = true;
      std::function<bool(const Expr&)> bound = [&](const Expr& e) {
        if (e.kind == ExprKind::kVar) return s.lookup(e.name) != nullptr;
        if (e.kind == ExprKind::kAnon) return false;
        for (const Expr& a : e.args)
          if (!bound(a)) return false;
        return true;
      };
      lhs_bound = bound(l.lhs);
      rhs_bound = bound(l.rhs);
      if (l.op == "=" && (!lhs_bound || !rhs_bound)) {
        const Expr& known = lhs_bound ? l.lhs : l.rhs;
        const Expr& target = lhs_bound ? l.rhs : l.lhs;
        Type t;
        std::string sql = expr_sql(s, known, Type::kUnknown, &t);
        if (target.kind == ExprKind::kVar) {
          s.vars[target.name] = Binding{sql, t == Type::kUnknown ? Type::kTerm : t};
          if (sql.rfind("cramq_", 0) == 0 || sql.find("SELECT") != std::string::npos)
            s.where.push_back(sql + " IS NOT NULL");
        } else {
          bind(s, target, sql, Type::kTerm);
        }
        return;
      }
      Type ta, tb;
      Type hint_a = Type::kUnknown, hint_b = Type::kUnknown;
      // A string literal compared with a string-typed value is text, else a string term.
      if (l.lhs.kind == ExprKind::kVar)
        if (const Binding* b = s.lookup(l.lhs.name)) hint_b = b->type;
      if (l.rhs.kind == ExprKind::kVar)
        if (const Binding* b = s.lookup(l.rhs.name)) hint_a = b->type;
      std::string a = expr_sql(s, l.lhs, hint_a, &ta);
      std::string b = expr_sql(s, l.rhs, hint_b, &tb);
      std::string op = l.op == "!=" ? "<>" : l.op;
      bool ordering = l.op != "=" && l.op != "!=";
      if (ta == Type::kTerm && tb == Type::kTerm && !ordering) {
        s.where.push_back(a + " " + op + " " + b);
      } else if ((ta == Type::kString && tb == Type::kTerm) || (ta == Type::kTerm && tb == Type::kString)) {
        s.where.push_back((ta == Type::kTerm ? string_of(a) : a) + " " + op + " " +
                          (tb == Type::kTerm ? string_of(b) : b));
      } else if (ta == Type::kTerm || tb == Type::kTerm) {
        s.where.push_back(numeric(a, ta) + " " + op + " " + numeric(b, tb));
      } else {
        s.where.push_back(a + " " + op + " " + b);
      }
      return;
    }
  }
}

// `not P(args)` for a user predicate P that is not recursive, has rules only (no facts or CSV rows)
// and no aggregates: one NOT EXISTS per rule of P, over that rule's body with its head bound to the
// outer values. A correlated seek per outer row, where NOT EXISTS over P's CTE would compute P for the
// whole corpus first (TopLevelFailureError's `not Recovered(e)`). Returns false when P does not
// qualify; the caller then uses the CTE.
bool Lowerer::inline_negation(Scope& s, const Atom& a) {
  if (find_builtin(a.pred, a.closure, a.args.size()) || delta_literal_ != static_cast<std::size_t>(-1))
    return false;
  const std::string key = PredicateDef::key_of(a.pred, a.closure, a.args.size());
  auto it = p_.preds.find(key);
  if (it == p_.preds.end() || it->second.csv_path || it->second.closure || it->second.clauses.empty())
    return false;
  const PredicateDef& def = it->second;
  for (const Clause* c : def.clauses) {
    if (c->kind != ClauseKind::kRule || !p_.schedule.count(c)) return false;
    for (const Expr& h : c->head.args)
      if (h.kind == ExprKind::kAggregate || h.kind == ExprKind::kCompound || h.kind == ExprKind::kArith)
        return false;
    for (const Literal& l : c->body)
      if (l.kind != LiteralKind::kCompare)
        if (const BuiltinInfo* b = find_builtin(l.atom.pred, l.atom.closure, l.atom.args.size()))
          if (builtin_variants(*b, l.atom) > 1) return false;
  }
  if (recursive_keys_.count(key)) return false;
  for (const Clause* c : def.clauses) {
    // The rule's variables live in their own scope (no outer lookups: its `t` is not the caller's `t`);
    // its head variables start bound to the caller's values.
    Scope sub;
    sub.free_tables = 0;
    std::vector<std::string> conditions;
    for (std::size_t i = 0; i < a.args.size(); ++i) {
      const Expr& arg = a.args[i];
      if (arg.kind == ExprKind::kAnon) continue;
      Type t;
      std::string value = expr_sql(s, arg, def.types[i], &t);
      const Expr& h = c->head.args[i];
      if (h.kind == ExprKind::kVar && !sub.vars.count(h.name)) {
        sub.vars[h.name] = Binding{value, t == Type::kUnknown ? def.types[i] : t};
      } else if (h.kind == ExprKind::kVar) {
        conditions.push_back(sub.vars[h.name].sql + " = " + value);
      } else {
        conditions.push_back(value + " = " + const_sql(h, def.types[i]));
      }
    }
    if (def.episodic) {
      const Binding* e = s.lookup(episode_var_of(a));
      if (!e) return false;  // unreachable after check: a negated episode atom has its episode bound
      sub.vars[c->head.episode ? *c->head.episode : std::string(kImplicitEpisode)] = *e;
    }
    const Clause* saved = current_;
    current_ = c;
    // Planned again with the head's variables bound: the rule's own order assumed nothing known
    // (GoalBelowGoal(task) listed every task with a goal for each caller row).
    std::set<std::string> bound;
    for (const auto& v : sub.vars) bound.insert(v.first);
    for (std::size_t index : plan_body(p_, statistics_, *c, bound))
      lower_literal(sub, *c, c->body[index], index, 0);
    flush_deferred(sub);
    current_ = saved;
    sub.where.insert(sub.where.end(), conditions.begin(), conditions.end());
    s.where.push_back("NOT EXISTS (" + exists_sql(sub, terms_src_, term_args_src_) + ")");
  }
  return true;
}

std::string Lowerer::columns_list(const PredicateDef& def) const {
  std::string s = "ep";
  for (int i = 0; i < def.arity; ++i) s += ", c" + std::to_string(i);
  return s;
}

std::string Lowerer::every_episode(const PredicateDef& def, const std::string& source, bool values) const {
  // Aliased: PostgreSQL requires a name for a subquery in FROM.
  if (!def.episodic) return "SELECT * FROM " + source + " AS f";
  // VALUES names its columns column1 (the episode placeholder 0), column2, ...; a relation ep, c0, ...
  std::string s = "SELECT e.episode";
  for (int i = 0; i < def.arity; ++i)
    s += values ? ", f.column" + std::to_string(i + 2) : ", f.c" + std::to_string(i);
  return s + " FROM episodes AS e, " + source + " AS f";
}

std::string Lowerer::empty_select(const PredicateDef& def) const {
  // Typed NULLs and a boolean condition: PostgreSQL gives an untyped NULL the type text, which no
  // term column compares with, and refuses an integer as a condition.
  std::string s = "SELECT 0";
  for (int i = 0; i < def.arity; ++i)
    s += def.types[static_cast<std::size_t>(i)] == Type::kString ? ", CAST(NULL AS TEXT)"
                                                                 : ", CAST(NULL AS BIGINT)";
  return s + " WHERE 1 = 0";
}

// `Q(x, y) :- P(x, y).` (any order of the variables, P's episode for an episode-tied Q): the rows of P
// again. P's relation has no duplicate rows when it is computed by rules only (facts and CSV rows may
// repeat), so the copy needs no DISTINCT: the query predicate of `P(x, y).` is such a rule.
bool Lowerer::renames_a_distinct_relation(const Clause& c) const {
  if (c.kind != ClauseKind::kRule || c.body.size() != 1 || c.body[0].kind != LiteralKind::kAtom) return false;
  const Atom& a = c.body[0].atom;
  if (find_builtin(a.pred, a.closure, a.args.size()) || delta_literal_ != static_cast<std::size_t>(-1))
    return false;
  auto it = p_.preds.find(PredicateDef::key_of(a.pred, a.closure, a.args.size()));
  if (it == p_.preds.end() || it->second.csv_path || it->second.closure) return false;
  for (const Clause* other : it->second.clauses)
    if (other->kind != ClauseKind::kRule) return false;
  if (a.episode || c.head.episode || a.args.size() != c.head.args.size()) return false;
  std::set<std::string> body_vars, head_vars;
  for (const Expr& e : a.args)
    if (e.kind != ExprKind::kVar || !body_vars.insert(e.name).second) return false;
  for (const Expr& e : c.head.args)
    if (e.kind != ExprKind::kVar || !head_vars.insert(e.name).second) return false;
  return body_vars == head_vars;
}

// The key of R when the query is `$Query(x, y) :- R(x, y).` with the variables in R's order and R not
// recursive (its relation is one CTE); "" otherwise.
std::string Lowerer::relation_asked_for(const PredicateDef& query) const {
  if (query.clauses.size() != 1 || !renames_a_distinct_relation(*query.clauses[0])) return "";
  const Clause& c = *query.clauses[0];
  const Atom& a = c.body[0].atom;
  for (std::size_t i = 0; i < c.head.args.size(); ++i)
    if (c.head.args[i].name != a.args[i].name) return "";
  const std::string key = PredicateDef::key_of(a.pred, a.closure, a.args.size());
  return recursive_keys_.count(key) ? "" : key;
}

void Lowerer::check_join_width(std::size_t tables) {
  const std::size_t limit = d_.max_join_tables();
  if (limit == 0 || tables <= limit || current_ == nullptr || !too_wide_.insert(current_).second) return;
  sink_.error("E071", current_->span,
              "this rule needs " + std::to_string(tables) + " tables in one join; SQLite joins at most " +
                  std::to_string(limit),
              {"help: nest its term patterns less deeply, or move part of the body into a rule of its own "
               "and use that rule here"});
}

std::string Lowerer::rule_select(const PredicateDef& def, const Clause& c, int mask, bool distinct) {
  current_ = &c;
  if (c.kind == ClauseKind::kFact) {
    std::string values = "0";
    for (std::size_t i = 0; i < c.head.args.size(); ++i)
      values += ", " + const_sql(c.head.args[i], def.types[i]);
    return def.episodic ? every_episode(def, "(VALUES (" + values + "))", true) : "SELECT " + values;
  }
  Scope s;
  const std::vector<std::size_t>& order = p_.schedule.at(&c);
  std::vector<std::set<std::string>> vars;  // of each scheduled literal, in schedule order
  for (std::size_t index : order) vars.push_back(literal_vars(p_, c.body[index]));
  const std::size_t tail = existential_tail(def, c, order, vars);
  for (std::size_t n = 0; n < tail; ++n) {
    lower_literal(s, c, c.body[order[n]], order[n], mask);
    if (s.free_tables == static_cast<std::size_t>(-1) && !s.from.empty()) s.free_tables = s.from.size();
  }
  if (tail < order.size()) {
    // A semi-join: the tail only tests the rows so far, so EXISTS stops at its first match where a join
    // would produce every match and DISTINCT would throw the copies away.
    // Tail literals over variables the literals before it bind (TaskOutcome(t1, Failed) of a task in
    // hand) are conditions on those rows: they stay outside, where they filter before the EXISTS runs.
    std::set<std::string> prefix_vars;
    for (std::size_t n = 0; n < tail; ++n) prefix_vars.insert(vars[n].begin(), vars[n].end());
    std::vector<std::size_t> inner;
    for (std::size_t n = tail; n < order.size(); ++n) {
      const std::set<std::string>& v = vars[n];
      bool filter = std::includes(prefix_vars.begin(), prefix_vars.end(), v.begin(), v.end());
      if (filter)
        lower_literal(s, c, c.body[order[n]], order[n], mask);
      else
        inner.push_back(order[n]);
    }
    flush_deferred(s);
    Scope sub;
    sub.outer = &s;
    sub.free_tables = 0;
    for (std::size_t index : inner) lower_literal(sub, c, c.body[index], index, mask);
    flush_deferred(sub);
    check_join_width(sub.from.size());
    if (!sub.from.empty()) {
      s.where.push_back("EXISTS (" + exists_sql(sub, terms_src_, term_args_src_) + ")");
    } else {
      // Only conditions on columns already joined: no subquery needed.
      for (std::size_t index : inner) lower_literal(s, c, c.body[index], index, mask);
    }
  }
  flush_deferred(s);
  std::string ep = "0";
  if (def.episodic) {
    const Binding* b = s.lookup(c.head.episode ? *c.head.episode : std::string(kImplicitEpisode));
    if (b) {
      ep = b->sql;
    } else {
      // A rule without trace atoms in a predicate tied to episodes: it holds in every episode.
      std::string e = stored_alias("e");
      s.from.push_back("episodes AS " + e);
      ep = e + ".episode";
    }
  }
  bool aggregate = false;
  for (const Expr& a : c.head.args) aggregate |= a.kind == ExprKind::kAggregate;
  check_join_width(s.from.size());
  std::string from = from_sql(s, terms_src_, term_args_src_);
  std::string where = s.where.empty() ? "" : " WHERE " + join(unique(s.where), " AND ");
  if (!aggregate) {
    if (distinct && renames_a_distinct_relation(c)) distinct = false;
    std::string sel = std::string("SELECT ") + (distinct ? "DISTINCT " : "") + ep;
    for (std::size_t i = 0; i < c.head.args.size(); ++i) {
      Type t;
      std::string v = expr_sql(s, c.head.args[i], def.types[i], &t);
      if (def.types[i] == Type::kTerm && c.head.args[i].kind != ExprKind::kVar && t != Type::kTerm) {
        v = const_sql(c.head.args[i], Type::kTerm);
      }
      sel += ", " + v;
    }
    return sel + from + where;
  }
  // Aggregates range over the distinct solutions of the body (every bound variable), grouped by the
  // head's other arguments; count(x) counts distinct values of x.
  std::vector<std::string> inner{ep + " AS ep"};
  std::vector<std::string> outer{"ep"};
  std::vector<std::string> group{"ep"};
  for (std::size_t i = 0; i < c.head.args.size(); ++i) {
    const Expr& a = c.head.args[i];
    std::string col = "h" + std::to_string(i);
    if (a.kind == ExprKind::kAggregate) {
      Type t;
      std::string v = expr_sql(s, a.args[0], Type::kUnknown, &t);
      if (a.name != "count") v = numeric(v, t);
      inner.push_back(v + " AS " + col);
      std::string fn = a.name == "count"    ? "COUNT(DISTINCT " + col + ")"
                       : a.name == "sum"    ? "SUM(" + col + ")"
                       : a.name == "avg"    ? "AVG(" + col + ")"
                       : a.name == "median" ? d_.median(col)
                       : a.name == "min"    ? "MIN(" + col + ")"
                                            : "MAX(" + col + ")";
      outer.push_back(fn);
    } else {
      Type t;
      inner.push_back(expr_sql(s, a, def.types[i], &t) + " AS " + col);
      outer.push_back(col);
      group.push_back(col);
    }
  }
  int k = 0;
  for (const auto& [name, b] : s.vars) inner.push_back(b.sql + " AS x" + std::to_string(k++));
  return "SELECT " + join(outer, ", ") + " FROM (SELECT DISTINCT " + join(inner, ", ") + from + where +
         ") AS g GROUP BY " + join(group, ", ");
}

std::vector<int> Lowerer::variant_masks(const Clause& c, const std::vector<std::size_t>& literals) const {
  std::vector<std::size_t> multi;
  for (std::size_t i : literals) {
    const Literal& l = c.body[i];
    if (l.kind != LiteralKind::kAtom) continue;
    if (const BuiltinInfo* b = find_builtin(l.atom.pred, l.atom.closure, l.atom.args.size()))
      if (builtin_variants(*b, l.atom) > 1 && i < 30) multi.push_back(i);
  }
  std::vector<int> masks;
  for (int combo = 0; combo < (1 << multi.size()); ++combo) {
    int mask = 0;
    for (std::size_t j = 0; j < multi.size(); ++j)
      if (combo & (1 << j)) mask |= 1 << multi[j];
    masks.push_back(mask);
  }
  return masks;
}

std::string Lowerer::prefix_count(const Clause& c, std::size_t n) {
  // The first n literals in the schedule's order, each alternative reading of a literal (the pose
  // samples beside the occasions) a SELECT of its own; UNION counts a binding once.
  const std::vector<std::size_t>& order = p_.schedule.at(&c);
  std::vector<std::string> selects;
  for (int mask : variant_masks(
           c, std::vector<std::size_t>(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n)))) {
    current_ = &c;
    Scope s;
    for (std::size_t i = 0; i < n; ++i) {
      lower_literal(s, c, c.body[order[i]], order[i], mask);
      if (s.free_tables == static_cast<std::size_t>(-1) && !s.from.empty()) s.free_tables = s.from.size();
    }
    flush_deferred(s);
    std::string columns;
    int k = 0;
    for (const auto& var : s.vars) {
      columns += (k ? ", " : "") + var.second.sql + " AS v" + std::to_string(k);
      ++k;
    }
    if (columns.empty()) columns = "1 AS v0";
    const std::string where = s.where.empty() ? "" : " WHERE " + join(unique(s.where), " AND ");
    selects.push_back("SELECT DISTINCT " + columns + from_sql(s, terms_src_, term_args_src_) + where);
  }
  return "SELECT count(*) FROM (" + join(selects, " UNION ") + " LIMIT " +
         std::to_string(kPrefixCountCap + 1) + ") AS cramq_prefix";
}

std::vector<std::string> Lowerer::rule_selects(const PredicateDef& def, const Clause& c, bool distinct) {
  // One SELECT per combination of the alternative readings of its atoms (Holds(Loc(f, p), t) reads
  // both the occasions and the pose samples).
  std::vector<std::size_t> literals;
  if (c.kind == ClauseKind::kRule)
    for (std::size_t i = 0; i < c.body.size(); ++i) literals.push_back(i);
  std::vector<std::string> out;
  for (int mask : variant_masks(c, literals)) {
    out.push_back(rule_select(def, c, mask, distinct));
  }
  return out;
}

// Where the body's scheduled literals stop binding anything the head needs: from there on (to the end)
// they are trace atoms, comparisons and negations whose new variables the head does not read, so they
// only decide whether a row of the literals before them is an answer. order.size() when there is no
// such tail. Aggregates range over all of the body's variables, so they keep the whole join.
std::size_t Lowerer::existential_tail(const PredicateDef& def, const Clause& c,
                                      const std::vector<std::size_t>& order,
                                      const std::vector<std::set<std::string>>& vars) const {
  for (const Expr& a : c.head.args)
    if (a.kind == ExprKind::kAggregate) return order.size();
  std::set<std::string> needed;
  for (const Expr& a : c.head.args) vars_in(a, needed);
  if (def.episodic) needed.insert(c.head.episode ? *c.head.episode : std::string(kImplicitEpisode));
  // before[n]: the variables of the literals scheduled before the n-th.
  std::vector<std::set<std::string>> before(order.size());
  for (std::size_t n = 1; n < order.size(); ++n) {
    before[n] = before[n - 1];
    before[n].insert(vars[n - 1].begin(), vars[n - 1].end());
  }
  std::size_t tail = order.size();
  std::set<std::string> in_tail;
  for (std::size_t n = order.size(); n-- > 1;) {
    const Literal& l = c.body[order[n]];
    bool eligible =
        l.kind != LiteralKind::kAtom || find_builtin(l.atom.pred, l.atom.closure, l.atom.args.size());
    if (!eligible) break;
    in_tail.insert(vars[n].begin(), vars[n].end());
    bool ok = true;
    for (const std::string& v : in_tail)
      if (needed.count(v) && !before[n].count(v)) ok = false;
    if (ok) tail = n;
  }
  return tail;
}

bool Lowerer::references(const Clause& c, const std::set<std::string>& keys, int* count) const {
  int n = 0;
  if (c.kind == ClauseKind::kRule)
    for (const Literal& l : c.body)
      if (l.kind == LiteralKind::kAtom &&
          keys.count(PredicateDef::key_of(l.atom.pred, l.atom.closure, l.atom.args.size())))
        ++n;
  if (count) *count = n;
  return n > 0;
}

void Lowerer::intern_expr(const Expr& e, bool term_position, bool stored) {
  if (e.kind == ExprKind::kSymbol || e.kind == ExprKind::kString ||
      (e.kind == ExprKind::kCompound && e.is_ground()) ||
      (term_position && (e.kind == ExprKind::kInt || e.kind == ExprKind::kFloat))) {
    if (stored)
      cat_.mark_stored(e);
    else
      cat_.id(e);
    return;
  }
  for (const Expr& a : e.args) intern_expr(a, e.kind == ExprKind::kCompound, stored);
}

void Lowerer::intern_constants(const Clause& c) {
  for (const Expr& a : c.head.args) intern_expr(a, true, true);
  if (c.kind == ClauseKind::kFact) return;
  for (const Literal& l : c.body) {
    if (l.kind == LiteralKind::kCompare) {
      intern_expr(l.lhs, false, true);
      intern_expr(l.rhs, false, true);
    } else {
      for (const Expr& a : l.atom.args) intern_expr(a, true, false);
    }
  }
}

LoweredProgram Lowerer::run() {
  LoweredProgram out;
  const PredicateDef* query = nullptr;
  auto qit = p_.preds.find(p_.query_pred);
  if (qit == p_.preds.end()) return out;
  query = &qit->second;
  // Predicates the query needs, and their dependency graph.
  std::map<std::string, std::set<std::string>> deps;
  std::vector<std::string> stack{query->key()};
  std::set<std::string> needed;
  while (!stack.empty()) {
    std::string k = stack.back();
    stack.pop_back();
    if (!needed.insert(k).second) continue;
    for (const Clause* c : p_.preds.at(k).clauses) {
      if (c->kind != ClauseKind::kRule) continue;
      for (const Literal& l : c->body) {
        if (l.kind == LiteralKind::kCompare) continue;
        std::string to = PredicateDef::key_of(l.atom.pred, l.atom.closure, l.atom.args.size());
        if (!p_.preds.count(to)) continue;
        deps[k].insert(to);
        stack.push_back(to);
      }
    }
  }
  for (const std::string& k : needed)
    for (const Clause* c : p_.preds.at(k).clauses) intern_constants(*c);
  if (cat_.has_program_terms()) {
    terms_src_ = d_.temp_table(kAllTermsView);
    term_args_src_ = d_.temp_table(kAllTermArgsView);
  }
  // Components in dependency order (callees first), each sorted by key.
  std::map<std::string, std::vector<std::string>> successors;
  for (const auto& [from, to] : deps) successors[from].assign(to.begin(), to.end());
  std::vector<std::vector<std::string>> sccs =
      strongly_connected_components(std::vector<std::string>(needed.begin(), needed.end()), successors);
  for (auto& comp : sccs) std::sort(comp.begin(), comp.end());
  // Which components the recursive CTE can express: one predicate, each rule reading it at most once;
  // where the dialect takes one recursive SELECT (PostgreSQL), at most one SELECT reading it.
  auto recursive = [&](const std::vector<std::string>& comp) {
    if (comp.size() > 1) return true;
    return deps[comp[0]].count(comp[0]) > 0;
  };
  auto cte_expressible = [&](const std::vector<std::string>& comp) {
    if (comp.size() > 1) return false;
    std::set<std::string> keys(comp.begin(), comp.end());
    int recursive_selects = 0;
    for (const Clause* c : p_.preds.at(comp[0]).clauses) {
      int n = 0;
      references(*c, keys, &n);
      if (n > 1) return false;
      if (n == 1) {
        for (const Expr& a : c->head.args)
          if (a.kind == ExprKind::kAggregate) return false;
        int selects = 1;
        for (const Literal& l : c->body)
          if (l.kind == LiteralKind::kAtom)
            if (const BuiltinInfo* b = find_builtin(l.atom.pred, l.atom.closure, l.atom.args.size()))
              selects *= builtin_variants(*b, l.atom);
        recursive_selects += selects;
      }
    }
    return recursive_selects <= 1 || !d_.one_recursive_select();
  };
  bool materialize = false;
  for (const auto& comp : sccs) {
    if (recursive(comp) && !cte_expressible(comp)) materialize = true;
    if (recursive(comp)) recursive_keys_.insert(comp.begin(), comp.end());
  }

  // The synthesized query predicate is never recursive, so its rows come from DISTINCT selects joined by
  // UNION: already distinct, and another DISTINCT would only sort them again.
  const bool distinct_already = query->name == "$Query";
  // `R(x, y).` asks for the rows of one relation: R's own SELECT is the statement, and neither R nor
  // the query gets a CTE. As a CTE, SQLite runs a DISTINCT relation as a co-routine and copies every
  // row out of it (race Q1: 7% of the steps).
  const std::string asked = !materialize && distinct_already ? relation_asked_for(*query) : std::string();
  std::string asked_select;
  std::vector<std::string> ctes;
  std::vector<std::string> every_cte;  // also the asked relation's and the query's: for prefix counts
  for (const auto& comp : sccs) {
    std::set<std::string> keys(comp.begin(), comp.end());
    for (const std::string& k : comp)
      rel_[k] = materialize ? d_.temp_table("cramq_r_" + key_identifier(k)) : "r_" + key_identifier(k);
    if (!materialize || !recursive(comp) || cte_expressible(comp)) {
      // One predicate: a CTE (or one INSERT of it into its temp table). Its own recursive
      // references read the CTE, also when it is then materialized.
      const PredicateDef& def = p_.preds.at(comp[0]);
      std::string materialized = rel_[comp[0]];
      rel_[comp[0]] = "r_" + key_identifier(comp[0]);
      std::vector<std::string> base, rec;
      std::vector<std::string> facts;
      for (const Clause* c : def.clauses) {
        if (c->kind == ClauseKind::kFact) {
          std::string row = "(0";
          for (std::size_t i = 0; i < c->head.args.size(); ++i)
            row += ", " + const_sql(c->head.args[i], def.types[i]);
          facts.push_back(row + ")");
          continue;
        }
        bool is_rec = recursive(comp) && references(*c, keys, nullptr);
        for (std::string& s : rule_selects(def, *c, !recursive(comp))) (is_rec ? rec : base).push_back(s);
      }
      if (!facts.empty()) {
        // VALUES keeps thousands of facts in one statement (no compound-SELECT limit).
        base.insert(base.begin(), every_episode(def, "(VALUES " + join(facts, ", ") + ")", true));
      }
      if (def.csv_path) base.push_back(every_episode(def, d_.temp_table(csv_table_name(def.key())), false));
      if (base.empty()) base.push_back(empty_select(def));
      // The recursive SELECTs stay at the top of the CTE's compound, as a recursive CTE requires; the
      // others are nested where there are too many for one compound.
      std::vector<std::string> all;
      if (base.size() + rec.size() <= 500 || rec.empty())
        all = base;
      else
        all.push_back("SELECT * FROM (" + union_of(base) + ") AS cramq_ub");
      all.insert(all.end(), rec.begin(), rec.end());
      std::string body = rec.empty() ? union_of(all) : join(all, "\n    UNION ");
      std::string name = "r_" + key_identifier(comp[0]);
      rel_[comp[0]] = materialized;
      std::string cte = name + "(" + columns_list(def) + ") AS (\n    " + body + ")";
      if (!materialize) every_cte.push_back(cte);
      if (!materialize) {
        if (comp[0] == asked)
          asked_select = body;
        else if (asked.empty() || comp[0] != query->key())
          ctes.push_back(cte);
      } else {
        ScriptStep create;
        create.statements.push_back(d_.create_temp_table(rel_[comp[0]], def.types));
        create.statements.push_back(d_.with_recursive() + " " + cte + "\nINSERT INTO " + rel_[comp[0]] +
                                    " SELECT * FROM " + name);
        out.script.push_back(create);
        out.cleanup.push_back(rel_[comp[0]]);
      }
      continue;
    }
    // Mutual or non-linear recursion: semi-naive iteration over temp tables. Each round, every rule
    // is evaluated once per recursive literal with that literal reading last round's new facts.
    ScriptStep init;
    ScriptStep loop;
    loop.loop = true;
    for (const std::string& k : comp) {
      const PredicateDef& def = p_.preds.at(k);
      std::string full = rel_[k];
      std::string delta = d_.temp_table("cramq_d_" + key_identifier(k));
      std::string next = d_.temp_table("cramq_n_" + key_identifier(k));
      delta_rel_[k] = delta;
      for (const std::string& t : {full, delta, next}) {
        init.statements.push_back(d_.create_temp_table(t, def.types));
        out.cleanup.push_back(t);
      }
    }
    for (const std::string& k : comp) {
      const PredicateDef& def = p_.preds.at(k);
      std::vector<std::string> base;
      for (const Clause* c : def.clauses) {
        if (c->kind == ClauseKind::kFact) {
          base.push_back(rule_select(def, *c, 0, false));
          continue;
        }
        if (references(*c, keys, nullptr)) continue;
        for (std::string& s : rule_selects(def, *c, false)) base.push_back(s);
      }
      if (def.csv_path) base.push_back(every_episode(def, d_.temp_table(csv_table_name(def.key())), false));
      if (!base.empty()) init.statements.push_back("INSERT INTO " + rel_[k] + " " + union_of(base));
      init.statements.push_back("INSERT INTO " + delta_rel_[k] + " SELECT * FROM " + rel_[k]);
    }
    for (const std::string& k : comp)
      loop.statements.push_back("DELETE FROM " + d_.temp_table("cramq_n_" + key_identifier(k)));
    for (const std::string& k : comp) {
      const PredicateDef& def = p_.preds.at(k);
      std::string next = d_.temp_table("cramq_n_" + key_identifier(k));
      for (const Clause* c : def.clauses) {
        if (c->kind != ClauseKind::kRule || !references(*c, keys, nullptr)) continue;
        for (std::size_t i = 0; i < c->body.size(); ++i) {
          const Literal& l = c->body[i];
          if (l.kind != LiteralKind::kAtom ||
              !keys.count(PredicateDef::key_of(l.atom.pred, l.atom.closure, l.atom.args.size())))
            continue;
          delta_literal_ = i;
          for (std::string& s : rule_selects(def, *c, false))
            loop.statements.push_back("INSERT INTO " + next + " " + s + " EXCEPT SELECT * FROM " + rel_[k]);
          delta_literal_ = static_cast<std::size_t>(-1);
        }
      }
    }
    for (const std::string& k : comp) {
      std::string next = d_.temp_table("cramq_n_" + key_identifier(k));
      loop.statements.push_back("DELETE FROM " + delta_rel_[k]);
      loop.counted.push_back(loop.statements.size());
      loop.statements.push_back("INSERT INTO " + delta_rel_[k] + " SELECT DISTINCT * FROM " + next);
      loop.statements.push_back("INSERT INTO " + rel_[k] + " SELECT * FROM " + delta_rel_[k]);
    }
    out.script.push_back(init);
    out.script.push_back(loop);
    for (const std::string& k : comp) delta_rel_.erase(k);
  }
  std::string final_select =
      !asked.empty()
          ? asked_select
          : std::string(distinct_already ? "SELECT * FROM " : "SELECT DISTINCT * FROM ") + rel_[query->key()];
  if (!materialize) {
    out.query = (ctes.empty() ? std::string() : d_.with_recursive() + "\n  " + join(ctes, ",\n  ") + "\n") +
                final_select;
  } else {
    out.query = final_select;
  }
  if (count_prefixes_) {
    const std::string with =
        every_cte.empty() ? std::string() : d_.with_recursive() + "\n  " + join(every_cte, ",\n  ") + "\n";
    for (const std::string& k : needed) {
      const PredicateDef& def = p_.preds.at(k);
      for (const Clause* c : def.clauses) {
        // A body of one literal has no order to show.
        if (c->kind != ClauseKind::kRule || !p_.schedule.count(c) || c->body.size() < 2) continue;
        RulePrefixCounts counts;
        counts.clause = c;
        counts.order = p_.schedule.at(c);
        auto estimated = p_.estimated_rows.find(c);
        if (estimated != p_.estimated_rows.end()) counts.estimated = estimated->second;
        for (std::size_t n = 1; n <= counts.order.size(); ++n)
          counts.count_queries.push_back(with + prefix_count(*c, n));
        out.prefix_counts.push_back(std::move(counts));
      }
    }
  }
  out.params = params_;
  out.column_types = query->types;
  out.columns = p_.query_columns;
  out.episodic = query->episodic;
  return out;
}

LoweredProgram lower(const ResolvedProgram& program, const SqlDialect& dialect, TermCatalog& catalog,
                     DiagnosticSink& sink, const StatisticsCatalog* statistics, bool count_prefixes) {
  Lowerer lowerer(program, dialect, catalog, sink, statistics);
  lowerer.count_prefixes(count_prefixes);
  return lowerer.run();
}

std::string dump_lowered(const LoweredProgram& lowered, const SqlDialect& dialect) {
  std::string s;
  for (const ScriptStep& step : lowered.script) {
    if (step.loop) s += "-- repeat until no new rows:\n";
    for (const std::string& st : step.statements) s += (step.loop ? "  " : "") + st + ";\n";
    if (step.loop) s += "-- end repeat\n";
  }
  s += lowered.query + ";\n";
  if (!lowered.params.empty()) {
    s += "-- parameters:";
    for (std::size_t i = 0; i < lowered.params.size(); ++i)
      s += " " + dialect.param(static_cast<int>(i + 1)) + "=" + lowered.params[i].to_string();
    s += "\n";
  }
  return s;
}

}  // namespace cramq::datalog
