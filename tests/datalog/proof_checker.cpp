#include "proof_checker.h"

#include <set>

#include "diagnostics.h"
#include "lexer.h"
#include "parser.h"

namespace cramq::testing {

namespace {

using datalog::Expr;
using datalog::ExprKind;
using datalog::ProofNode;
using datalog::Value;
using datalog::ValueKind;

// How many rows `sql` (with integer parameters) returns; -1 when it does not prepare.
long long count_rows(sqlite3* db, const std::string& sql, const std::vector<std::int64_t>& params) {
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr) != SQLITE_OK) {
    sqlite3_finalize(st);
    return -1;
  }
  for (std::size_t i = 0; i < params.size(); ++i) sqlite3_bind_int64(st, static_cast<int>(i + 1), params[i]);
  long long n = 0;
  while (sqlite3_step(st) == SQLITE_ROW) ++n;
  sqlite3_finalize(st);
  return n;
}

std::int64_t one_int(sqlite3* db, const std::string& sql, const std::vector<std::int64_t>& params) {
  sqlite3_stmt* st = nullptr;
  std::int64_t v = 0;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr) == SQLITE_OK) {
    for (std::size_t i = 0; i < params.size(); ++i)
      sqlite3_bind_int64(st, static_cast<int>(i + 1), params[i]);
    if (sqlite3_step(st) == SQLITE_ROW) v = sqlite3_column_int64(st, 0);
  }
  sqlite3_finalize(st);
  return v;
}

// Parses the text of one clause (a rule, a fact, or `?- body.`) with the parser alone.
bool parse_clause(const std::string& text, datalog::Clause& out) {
  datalog::SourceSet sources;
  const int id = sources.add("<proof>", text);
  datalog::DiagnosticSink sink(sources);
  std::vector<datalog::Token> tokens = datalog::lex(id, sources.get(id).text, sink);
  datalog::Program p = datalog::parse(tokens, sink);
  if (sink.has_errors() || p.clauses.size() != 1) return false;
  out = p.clauses[0];
  return true;
}

class Checker {
 public:
  Checker(sqlite3* db, ProofCheck& out) : db_(db), out_(out) {}

  void answer(const datalog::Explanation& e) {
    const ProofNode& root = e.proof;
    std::vector<Value> row(e.row.begin() + (e.row.empty() ? 0 : 1), e.row.end());
    if (!same_values(root.args, row)) problem(root, "the proof's arguments are not the answer's");
    if (root.children.empty()) {
      problem(root, "no proof");
      return;
    }
    if (root.literal.rfind("?- ", 0) == 0) {
      datalog::Clause q;
      if (!parse_clause(root.literal, q)) return problem(root, "the query does not parse");
      body(root, q, root.bindings, root.episode);
    } else if (root.children.size() != 1 || !same_values(root.children[0].args, row)) {
      problem(root, "the printed predicate's proof is not of the answer");
    }
    for (const ProofNode& c : root.children) node(c, root.episode);
  }

 private:
  void problem(const ProofNode& n, const std::string& what) {
    out_.problems.push_back(n.literal + ": " + what);
  }

  static bool same(const Value& a, const Value& b) {
    if (a.kind == ValueKind::kNumber || b.kind == ValueKind::kNumber) return a.number == b.number;
    return a.id == b.id && a.text == b.text;
  }
  static bool same_values(const std::vector<Value>& a, const std::vector<Value>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!same(a[i], b[i]) && !(a[i].kind == ValueKind::kTask && a[i].id == b[i].id)) return false;
    return true;
  }

  // The text a clause argument has under `bindings`, to compare with a proven value's text; nothing
  // for `_` and for a variable the step does not bind (a named `_`).
  std::optional<std::string> text_of(const Expr& e,
                                     const std::vector<std::pair<std::string, Value>>& bindings) {
    switch (e.kind) {
      case ExprKind::kAnon:
        return std::nullopt;
      case ExprKind::kVar:
        for (const auto& [name, v] : bindings)
          if (name == e.name) return v.text;
        return std::nullopt;
      case ExprKind::kCompound: {
        std::string s = e.name + "(";
        for (std::size_t i = 0; i < e.args.size(); ++i) {
          std::optional<std::string> a = text_of(e.args[i], bindings);
          if (!a) return std::nullopt;
          s += (i ? ", " : "") + *a;
        }
        return s + ")";
      }
      default:
        return std::nullopt;  // constants are compared by value in arg_matches
    }
  }

  bool arg_matches(const Expr& e, const Value& v,
                   const std::vector<std::pair<std::string, Value>>& bindings) {
    switch (e.kind) {
      case ExprKind::kTime:
        return v.id == e.ival;
      case ExprKind::kInt:
        return v.kind == ValueKind::kNumber ? v.number == static_cast<double>(e.ival)
                                            : (v.id == e.ival || v.text == std::to_string(e.ival));
      case ExprKind::kFloat:
        return v.number == e.fval || v.text == datalog::expr_to_string(e);
      case ExprKind::kString:
        return v.text == e.name || v.text == datalog::expr_to_string(e);
      case ExprKind::kSymbol:
        return v.text == e.name;
      case ExprKind::kVar:
        for (const auto& [name, b] : bindings)
          if (name == e.name) return same(b, v) || (b.kind == ValueKind::kTask && b.id == v.id);
        return true;  // a variable the witness names only internally (`_`)
      default: {
        std::optional<std::string> t = text_of(e, bindings);
        return !t || *t == v.text;
      }
    }
  }

  // The children of `n` are c's body under n's bindings, literal by literal.
  void body(const ProofNode& n, const datalog::Clause& c,
            const std::vector<std::pair<std::string, Value>>& bindings, std::int64_t episode) {
    ++out_.steps_checked;
    if (n.children.size() != c.body.size()) return problem(n, "the step does not prove every body literal");
    for (std::size_t i = 0; i < c.body.size(); ++i) {
      const datalog::Literal& l = c.body[i];
      const ProofNode& child = n.children[i];
      if (l.kind == datalog::LiteralKind::kCompare) {
        if (child.kind != ProofNode::Kind::kComparison || child.predicate != l.op || child.args.size() != 2)
          return problem(child, "is not the rule's comparison " + datalog::literal_to_string(l));
        if (!arg_matches(l.lhs, child.args[0], bindings) || !arg_matches(l.rhs, child.args[1], bindings))
          problem(child, "compares other values than the rule's");
        continue;
      }
      const bool negated = l.kind == datalog::LiteralKind::kNegated;
      if (negated != (child.kind == ProofNode::Kind::kNegation))
        return problem(child, "is not the rule's literal " + datalog::literal_to_string(l));
      const std::string name = l.atom.display_name() + "/" + std::to_string(l.atom.args.size());
      if (child.predicate != name) return problem(child, "cites " + child.predicate + " for " + name);
      if (child.args.size() != l.atom.args.size()) return problem(child, "has the wrong number of arguments");
      for (std::size_t j = 0; j < l.atom.args.size(); ++j)
        if (!arg_matches(l.atom.args[j], child.args[j], bindings))
          problem(child, "argument " + std::to_string(j + 1) + " is not the rule's under the bindings");
      if (!l.atom.episode && child.episode != 0 && episode != 0 && child.episode != episode)
        problem(child, "is proven in another episode than its rule body");
    }
  }

  void head(const ProofNode& n, const datalog::Clause& c) {
    if (c.head.args.size() != n.args.size()) return problem(n, "the cited clause has another arity");
    for (std::size_t i = 0; i < c.head.args.size(); ++i) {
      if (c.head.args[i].kind == ExprKind::kAggregate) continue;
      if (!arg_matches(c.head.args[i], n.args[i], n.bindings))
        problem(n, "head argument " + std::to_string(i + 1) + " is not the cited rule's under the bindings");
    }
  }

  void node(const ProofNode& n, std::int64_t episode) {
    const std::string key = n.predicate + "@" + std::to_string(n.episode) + "(" + args_key(n.args) + ")";
    const bool derived = n.kind == ProofNode::Kind::kRule || n.kind == ProofNode::Kind::kAggregate;
    if (derived && n.literal != "row" && !branch_.insert(key).second) problem(n, "is proven from itself");
    switch (n.kind) {
      case ProofNode::Kind::kRule:
      case ProofNode::Kind::kFact:
      case ProofNode::Kind::kAggregate: {
        datalog::Clause c;
        if (n.rule.empty() || !parse_clause(n.rule, c)) {
          problem(n, "cites no rule");
          break;
        }
        if (n.literal != "row") head(n, c);
        if (n.kind == ProofNode::Kind::kFact) {
          ++out_.steps_checked;
        } else if (n.kind == ProofNode::Kind::kRule) {
          body(n, c, n.bindings, c.head.episode ? 0 : n.episode != 0 ? n.episode : episode);
        } else {
          for (const ProofNode& row : n.children) {
            datalog::Clause rc = c;
            body(row, rc, row.bindings, n.episode);
          }
        }
        break;
      }
      case ProofNode::Kind::kStored:
        stored(n, false);
        break;
      case ProofNode::Kind::kNegation:
        if (n.predicate.find('/') != std::string::npos && is_builtin(n.predicate)) stored(n, true);
        break;
      case ProofNode::Kind::kComparison:
        comparison(n);
        break;
      default:
        break;
    }
    for (const ProofNode& c : n.children) node(c, n.episode != 0 ? n.episode : episode);
    if (derived && n.literal != "row") branch_.erase(key);
  }

  static std::string args_key(const std::vector<Value>& args) {
    std::string s;
    for (const Value& v : args) s += std::to_string(v.id) + ":" + v.text + ",";
    return s;
  }

  static bool is_builtin(const std::string& key) {
    static const std::set<std::string> kNames = {"Task/1",
                                                 "TaskGoal/2",
                                                 "TaskName/2",
                                                 "TaskStart/2",
                                                 "TaskEnd/2",
                                                 "TaskOutcome/2",
                                                 "TaskResult/2",
                                                 "Subtask/2",
                                                 "Subtask+/2",
                                                 "TopLevel/1",
                                                 "TaskFailureDescription/2",
                                                 "FailureClass/2",
                                                 "FailureAttribute/3",
                                                 "FluentValueAt/3",
                                                 "DesignatorEqual/2",
                                                 "DesignatorValueAt/3",
                                                 "DesignatorPropertyAt/3",
                                                 "Holds/2",
                                                 "Occurs/2",
                                                 "Episode/1",
                                                 "EpisodeName/2"};
    return kNames.count(key) > 0;
  }

  void comparison(const ProofNode& n) {
    if (n.args.size() != 2) return problem(n, "a comparison without two values");
    const Value& a = n.args[0];
    const Value& b = n.args[1];
    const bool numeric = a.kind == ValueKind::kTime || a.kind == ValueKind::kNumber;
    const double x = a.kind == ValueKind::kTime ? static_cast<double>(a.id) : a.number;
    const double y = b.kind == ValueKind::kTime ? static_cast<double>(b.id) : b.number;
    bool holds = false;
    const std::string& op = n.predicate;
    if (op == "=" || op == "!=") {
      const bool equal = numeric ? x == y : a.id == b.id;
      holds = (op == "=") == equal;
    } else if (numeric) {
      holds = op == "<" ? x < y : op == "<=" ? x <= y : op == ">" ? x > y : op == ">=" ? x >= y : false;
    }
    ++out_.facts_checked;
    if (!holds) problem(n, "the comparison does not hold for the cited values");
  }

  // An occasion argument's term: Achieve(s) is s.
  std::int64_t occasion(std::int64_t term) {
    const std::int64_t inner =
        one_int(db_,
                "SELECT a.arg FROM terms t JOIN term_args a ON a.term = t.term AND a.pos = 0 "
                "WHERE t.term = ?1 AND t.functor = 'Achieve' AND t.arity = 1 AND t.kind = 5",
                {term});
    return inner != 0 ? occasion(inner) : term;
  }

  // Whether the fact holds by SQL of this checker's own; `negated`: it must not.
  void stored(const ProofNode& n, bool negated) {
    const std::vector<Value>& a = n.args;
    const std::int64_t ep = n.episode;
    auto id = [&](std::size_t i) { return a[i].id; };
    auto unbound = [&](std::size_t i) { return a[i].kind == ValueKind::kNull; };
    long long rows = -2;
    const std::string& p = n.predicate;
    auto task_column = [&](const char* column) {
      const std::string sql = std::string("SELECT 1 FROM tasks WHERE task = ?1 AND ") + column +
                              (unbound(1) ? " IS NOT NULL" : " = ?2") + " AND episode = ?3";
      return count_rows(db_, sql, {id(0), id(1), ep});
    };
    if (p == "Task/1")
      rows = count_rows(db_, "SELECT 1 FROM tasks WHERE task = ?1 AND episode = ?2", {id(0), ep});
    else if (p == "TopLevel/1")
      rows = count_rows(db_, "SELECT 1 FROM tasks WHERE task = ?1 AND parent IS NULL AND episode = ?2",
                        {id(0), ep});
    else if (p == "TaskGoal/2")
      rows = task_column("goal");
    else if (p == "TaskName/2")
      rows = task_column("name");
    else if (p == "TaskStart/2")
      rows = task_column("t_start");
    else if (p == "TaskEnd/2")
      rows = task_column("t_end");
    else if (p == "TaskOutcome/2")
      rows = task_column("outcome");
    else if (p == "TaskResult/2")
      rows = task_column("result");
    else if (p == "Subtask/2")
      rows = count_rows(db_, "SELECT 1 FROM tasks WHERE task = ?2 AND parent = ?1 AND episode = ?3",
                        {id(0), id(1), ep});
    else if (p == "Subtask+/2")
      rows =
          count_rows(db_,
                     "SELECT 1 FROM task_closure c JOIN tasks t ON t.task = c.ancestor WHERE c.ancestor = ?1 "
                     "AND c.descendant = ?2 AND c.depth >= 1 AND t.episode = ?3",
                     {id(0), id(1), ep});
    else if (p == "TaskFailureDescription/2")
      rows = count_rows(db_,
                        std::string("SELECT 1 FROM failures WHERE task = ?1 AND episode = ?3") +
                            (unbound(1) ? "" : " AND failure = ?2"),
                        {id(0), id(1), ep});
    else if (p == "FailureClass/2")
      rows = count_rows(db_, "SELECT 1 FROM failures WHERE failure = ?1 AND class = ?2 AND episode = ?3",
                        {id(0), id(1), ep});
    else if (p == "Occurs/2")
      rows = count_rows(db_, "SELECT 1 FROM events WHERE term = ?1 AND t = ?2 AND episode = ?3",
                        {id(0), id(1), ep});
    else if (p == "Holds/2" && a[0].kind == ValueKind::kTerm && a[0].id != 0 && a[1].kind == ValueKind::kTime)
      rows = count_rows(
          db_, "SELECT 1 FROM occasions WHERE term = ?1 AND episode = ?3 AND t_begin <= ?2 AND t_end > ?2",
          {occasion(id(0)), id(1), ep});
    else if (p == "DesignatorValueAt/3" && a[0].id > 0 && a[2].kind == ValueKind::kTime)
      rows =
          count_rows(db_,
                     "SELECT 1 FROM designator_values WHERE designator = ?1 AND value = ?2 AND t_begin <= ?3 "
                     "AND t_end > ?3",
                     {id(0), id(1), id(2)});
    else if (p == "DesignatorEqual/2")
      rows = count_rows(db_, "SELECT 1 FROM designator_chain WHERE designator = ?1 AND member = ?2",
                        {id(0), id(1)});
    if (rows == -2) {
      out_.unchecked.push_back(n.literal);
      return;
    }
    ++out_.facts_checked;
    if (rows < 0) return problem(n, "the checker's SQL failed");
    if (negated && rows > 0) problem(n, "is negated, but the database holds it");
    if (!negated && rows == 0) problem(n, "is cited, but the database does not hold it");
  }

  sqlite3* db_;
  ProofCheck& out_;
  std::set<std::string> branch_;
};

}  // namespace

ProofCheck check_proof(sqlite3* db, const datalog::Explanation& explanation) {
  ProofCheck out;
  Checker(db, out).answer(explanation);
  return out;
}

}  // namespace cramq::testing
