#include "unknown_constants.h"

#include <cctype>
#include <map>
#include <set>
#include <string>

#include "cramq/core/quote.h"
#include "cramq/core/term.h"

namespace cramq::datalog {

namespace {

// The spelling a did-you-mean compares: `Navigate`, `'navigate'`, `NAVIGATE` and `navi_gate` are one.
std::string normalized(std::string_view name) {
  std::string out;
  for (char c : name) {
    if (c == '-' || c == '_' || c == '\'' || c == '"' || c == ' ') continue;
    out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return out;
}

// A prepared lookup, or nothing when it cannot be prepared (then it finds nothing).
class Lookup {
 public:
  Lookup(SqlSession& session, const std::string& sql) {
    auto st = session.prepare(sql);
    if (st) st_ = std::move(*st);
  }
  bool ok() const { return st_ != nullptr; }
  // Runs it: true when it has a row.
  bool found(const std::vector<SqlParam>& params) {
    const bool row = st_ && st_->start(params) && st_->step();
    if (st_) st_->reset();
    return row;
  }
  // Runs it and hands column 0 of each row to `f`.
  template <typename F>
  void each(F f) {
    if (!st_ || !st_->start({})) return;
    while (st_->step()) f(st_->text(0));
  }

 private:
  std::unique_ptr<SqlStatement> st_;
};

SqlParam text_param(const std::string& s) {
  SqlParam p;
  p.kind = SqlParam::Kind::kText;
  p.s = s;
  return p;
}

SqlParam int_param(std::int64_t i) {
  SqlParam p;
  p.i = i;
  return p;
}

class Finder {
 public:
  Finder(const Compilation& c, SqlSession& session)
      : session_(session),
        sink_(c.sources),
        has_term_(session, "SELECT 1 FROM terms WHERE functor = " + session.dialect().param(1) +
                               " AND kind = " + session.dialect().param(2) +
                               " AND arity = " + session.dialect().param(3) + " LIMIT 1"),
        has_episode_(session,
                     "SELECT 1 FROM episodes WHERE name = " + session.dialect().param(1) + " LIMIT 1") {}

  std::vector<Diagnostic> run(const Compilation& c) {
    if (!has_term_.ok() || !has_episode_.ok() || !any_term()) return {};
    for (const auto& u : c.units)
      for (const Clause& clause : u->program.clauses)
        if (clause.kind == ClauseKind::kFact)
          for (const Expr& a : clause.head.args) collect_fact_constants(a);
    for (const auto& u : c.units) {
      if (u->library) continue;
      for (const Clause& clause : u->program.clauses) {
        if (clause.kind == ClauseKind::kFact) continue;
        for (const Literal& l : clause.body) {
          if (l.kind == LiteralKind::kCompare) {
            visit(l.lhs);
            visit(l.rhs);
          } else {
            for (const Expr& a : l.atom.args) visit(a);
          }
        }
      }
    }
    return sink_.take();
  }

 private:
  bool any_term() {
    Lookup st(session_, "SELECT 1 FROM terms LIMIT 1");
    return st.found({});
  }

  void collect_fact_constants(const Expr& e) {
    if (e.kind == ExprKind::kSymbol || e.kind == ExprKind::kString) in_facts_.insert(key(e));
    if (e.kind == ExprKind::kCompound) {
      in_facts_.insert(key(e));
      for (const Expr& a : e.args) collect_fact_constants(a);
    }
  }
  static std::string key(const Expr& e) {
    return std::to_string(static_cast<int>(e.kind)) + ":" + std::to_string(e.args.size()) + ":" + e.name;
  }

  bool db_has(const std::string& name, TermKind kind, std::size_t arity) {
    return has_term_.found(
        {text_param(name), int_param(static_cast<int>(kind)), int_param(static_cast<std::int64_t>(arity))});
  }
  bool is_episode_name(const std::string& name) { return has_episode_.found({text_param(name)}); }

  // The database's atom and functor names by their normalized spelling, read once, when needed.
  const std::map<std::string, std::vector<std::string>>& names() {
    if (!names_loaded_) {
      names_loaded_ = true;
      Lookup st(session_, "SELECT DISTINCT functor FROM terms WHERE kind IN (1, 5) AND functor IS NOT NULL");
      st.each([&](std::string name) { names_[normalized(name)].push_back(std::move(name)); });
    }
    return names_;
  }

  // The database's atom spelled like `name` but for case, `-`, `_` and quotes, else the closest one.
  std::string suggestion(const std::string& name) {
    const auto& by_norm = names();
    std::string norm = normalized(name);
    auto it = by_norm.find(norm);
    if (it == by_norm.end()) {
      std::vector<std::string> keys;
      keys.reserve(by_norm.size());
      for (const auto& [k, v] : by_norm) keys.push_back(k);
      std::string best = closest_name(norm, keys);
      if (best.empty()) return {};
      it = by_norm.find(best);
    }
    return it->second.front();
  }

  // Compounds that built-ins read rather than match against stored terms: `Holds(TaskStatus(t, s), ...)`,
  // `Holds(o, During(a, b))`, `Throughout(a, b)`, `Holds(Achieve(s), ...)`.
  static bool is_builtin_form(const Expr& e) {
    return (e.args.size() == 2 && (e.name == "TaskStatus" || e.name == "During" || e.name == "Throughout")) ||
           (e.args.size() == 1 && e.name == "Achieve");
  }

  void visit(const Expr& e) {
    switch (e.kind) {
      case ExprKind::kSymbol:
        if (in_facts_.count(key(e)) || db_has(e.name, TermKind::kAtom, 0)) return;
        report(e, "`" + quote_atom(e.name) + "` occurs in no episode of the database");
        return;
      case ExprKind::kCompound:
        if (!is_builtin_form(e) && !in_facts_.count(key(e)) &&
            !db_has(e.name, TermKind::kCompound, e.args.size())) {
          report(e, "no episode holds a term `" + quote_atom(e.name) + "(...)` with " +
                        std::to_string(e.args.size()) + (e.args.size() == 1 ? " argument" : " arguments"));
          return;
        }
        for (const Expr& a : e.args) visit(a);
        return;
      case ExprKind::kString:
        // A string is also compared with episode names and other text; only a string that is
        // spelled like one of the database's atoms is surely a mistake.
        if (in_facts_.count(key(e)) || db_has(e.name, TermKind::kString, 0) || is_episode_name(e.name))
          return;
        if (std::string s = suggestion(e.name); !s.empty() && normalized(s) == normalized(e.name)) {
          sink_.warning("W002", e.span,
                        "the string " + quote_string(e.name) + " occurs in no episode of the database",
                        {"did you mean the atom `" + quote_atom(s) + "`? (a string never equals an atom)"});
        }
        return;
      case ExprKind::kArith:
        for (const Expr& a : e.args) visit(a);
        return;
      default:
        return;
    }
  }

  void report(const Expr& e, std::string message) {
    std::vector<std::string> notes;
    if (std::string s = suggestion(e.name); !s.empty())
      notes.push_back("did you mean `" + quote_atom(s) + "`?");
    sink_.warning("W002", e.span, std::move(message), std::move(notes));
  }

  SqlSession& session_;
  DiagnosticSink sink_;
  Lookup has_term_;
  Lookup has_episode_;
  std::set<std::string> in_facts_;
  bool names_loaded_ = false;
  std::map<std::string, std::vector<std::string>> names_;
};

}  // namespace

std::vector<Diagnostic> unknown_constant_warnings(const Compilation& compilation, SqlSession& session) {
  return Finder(compilation, session).run(compilation);
}

}  // namespace cramq::datalog
