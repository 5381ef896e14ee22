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

class Sqlite {
 public:
  Sqlite(sqlite3* db, const char* sql) { sqlite3_prepare_v2(db, sql, -1, &st_, nullptr); }
  ~Sqlite() { sqlite3_finalize(st_); }
  Sqlite(const Sqlite&) = delete;
  Sqlite& operator=(const Sqlite&) = delete;
  sqlite3_stmt* get() const { return st_; }
  bool ok() const { return st_ != nullptr; }

 private:
  sqlite3_stmt* st_ = nullptr;
};

class Finder {
 public:
  Finder(const Compilation& c, sqlite3* db)
      : db_(db),
        sink_(c.sources),
        has_term_(db, "SELECT 1 FROM terms WHERE functor = ?1 AND kind = ?2 AND arity = ?3 LIMIT 1"),
        has_episode_(db, "SELECT 1 FROM episodes WHERE name = ?1 LIMIT 1") {}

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
    Sqlite st(db_, "SELECT 1 FROM terms LIMIT 1");
    return st.ok() && sqlite3_step(st.get()) == SQLITE_ROW;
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
    sqlite3_stmt* st = has_term_.get();
    sqlite3_reset(st);
    sqlite3_bind_text(st, 1, name.data(), static_cast<int>(name.size()), SQLITE_TRANSIENT);
    sqlite3_bind_int(st, 2, static_cast<int>(kind));
    sqlite3_bind_int64(st, 3, static_cast<sqlite3_int64>(arity));
    bool found = sqlite3_step(st) == SQLITE_ROW;
    sqlite3_reset(st);
    return found;
  }
  bool is_episode_name(const std::string& name) {
    sqlite3_stmt* st = has_episode_.get();
    sqlite3_reset(st);
    sqlite3_bind_text(st, 1, name.data(), static_cast<int>(name.size()), SQLITE_TRANSIENT);
    bool found = sqlite3_step(st) == SQLITE_ROW;
    sqlite3_reset(st);
    return found;
  }

  // The database's atom and functor names by their normalized spelling, read once, when needed.
  const std::map<std::string, std::vector<std::string>>& names() {
    if (!names_loaded_) {
      names_loaded_ = true;
      Sqlite st(db_, "SELECT DISTINCT functor FROM terms WHERE kind IN (1, 5) AND functor IS NOT NULL");
      while (st.ok() && sqlite3_step(st.get()) == SQLITE_ROW) {
        std::string name = reinterpret_cast<const char*>(sqlite3_column_text(st.get(), 0));
        names_[normalized(name)].push_back(std::move(name));
      }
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

  sqlite3* db_;
  DiagnosticSink sink_;
  Sqlite has_term_;
  Sqlite has_episode_;
  std::set<std::string> in_facts_;
  bool names_loaded_ = false;
  std::map<std::string, std::vector<std::string>> names_;
};

}  // namespace

std::vector<Diagnostic> unknown_constant_warnings(const Compilation& compilation, sqlite3* db) {
  return Finder(compilation, db).run(compilation);
}

}  // namespace cramq::datalog
