#include <algorithm>
#include <cstdio>
#include <functional>
#include <map>
#include <set>

#include "parser.h"
#include "passes.h"

namespace cramq::datalog {

namespace {

void collect_vars(const Expr& e, std::vector<std::string>& out) {
  if (e.kind == ExprKind::kVar) {
    if (std::find(out.begin(), out.end(), e.name) == out.end()) out.push_back(e.name);
    return;
  }
  for (const Expr& a : e.args) collect_vars(a, out);
}

void collect_literal_vars(const Literal& l, std::vector<std::string>& out) {
  if (l.kind == LiteralKind::kCompare) {
    collect_vars(l.lhs, out);
    collect_vars(l.rhs, out);
  } else {
    if (l.atom.episode)
      collect_vars(Expr{ExprKind::kVar, l.atom.episode_span, *l.atom.episode, 0, 0, 0, {}}, out);
    for (const Expr& a : l.atom.args) collect_vars(a, out);
  }
}

Expr var_expr(const std::string& name, Span span) {
  Expr e;
  e.kind = ExprKind::kVar;
  e.name = name;
  e.span = span;
  return e;
}

bool contains_aggregate(const Expr& e) {
  if (e.kind == ExprKind::kAggregate) return true;
  for (const Expr& a : e.args)
    if (contains_aggregate(a)) return true;
  return false;
}

class Resolver {
 public:
  Resolver(ResolvedProgram& out, DiagnosticSink& sink) : out_(out), sink_(sink) {}

  void run(const std::vector<const Unit*>& units, const std::vector<CsvRelation>& csv,
           const std::string& print_predicate) {
    for (const CsvRelation& rel : csv) {
      PredicateDef& def = define(rel.name, rel.arity, Span{});
      def.csv_path = rel.path;
      def.csv_types = rel.types;
    }
    // First: every head, so that bodies may use predicates defined later.
    const Clause* main_query = nullptr;
    for (const Unit* unit : units) {
      for (const Clause& c : unit->program.clauses) {
        if (c.kind == ClauseKind::kQuery || (c.kind == ClauseKind::kFact && fact_is_query(c, *unit, units))) {
          if (!unit->is_main) {
            sink_.error("E021", c.span, "a rule file cannot contain a query");
            continue;
          }
          if (main_query) {
            sink_.error("E021", c.span, "a program has at most one query",
                        {"the first query is at " + sink_.location(main_query->span)});
            continue;
          }
          main_query = &c;
          continue;
        }
        const Atom& h = c.head;
        if (h.closure) {
          sink_.error("E020", h.name_span, "`" + h.display_name() + "` is a closure and cannot be defined",
                      {"define `" + h.pred + "` and use `" + h.pred + "+`"});
          continue;
        }
        if (find_builtin(h.pred, false, h.args.size()) || is_builtin_name(h.pred)) {
          sink_.error("E020", h.name_span,
                      "`" + h.pred + "` is a built-in predicate and cannot be redefined");
          continue;
        }
        if (h.episode && c.kind == ClauseKind::kFact) {
          sink_.error("E020", h.episode_span, "a fact cannot name an episode");
          continue;
        }
        PredicateDef& def = define(h.pred, static_cast<int>(h.args.size()), h.name_span);
        if (def.clauses.empty() && def.doc.empty()) def.doc = c.doc;
        def.clauses.push_back(&c);
        out_.clauses.push_back(&c);
      }
    }
    check_arities();
    // Bodies.
    for (const Clause* c : std::vector<const Clause*>(out_.clauses)) {
      if (c->kind == ClauseKind::kRule) {
        check_head(*c);
        for (const Literal& l : c->body) resolve_literal(l);
      }
    }
    if (!print_predicate.empty()) {
      if (main_query) {
        sink_.error("E021", main_query->span, "the program has a query and a predicate to print was given");
      }
      print(print_predicate, Span{});
    } else if (main_query) {
      synthesize_query(*main_query);
    }
  }

 private:
  bool is_builtin_name(const std::string& name) const {
    for (const BuiltinInfo& b : builtins())
      if (b.name == name) return true;
    return false;
  }

  bool fact_is_query(const Clause& c, const Unit& unit, const std::vector<const Unit*>& units) const {
    if (is_builtin_name(c.head.pred)) return true;
    if (c.head.has_parens || !c.head.args.empty()) return false;
    // A program that is one bare name (`-e 'FailureCont.'`) asks to print it, so that a mistyped
    // name gets a did-you-mean instead of "nothing to answer" (#15).
    if (unit.is_main && unit.program.clauses.size() == 1) return true;
    // `Name.`: a query when Name is defined with arguments.
    for (const Unit* u : units)
      for (const Clause& o : u->program.clauses)
        if (o.kind != ClauseKind::kQuery && o.head.pred == c.head.pred && !o.head.args.empty()) return true;
    return false;
  }

  PredicateDef& define(const std::string& name, int arity, Span span) {
    std::string key = PredicateDef::key_of(name, false, static_cast<std::size_t>(arity));
    auto [it, inserted] = out_.preds.try_emplace(key);
    if (inserted) {
      it->second.name = name;
      it->second.arity = arity;
      it->second.span = span;
    }
    return it->second;
  }

  // W001 for each name defined with several arities. Grouped by name first: comparing every pair of
  // predicates made resolving a program of many predicates quadratic in their number.
  void check_arities() {
    std::map<std::string, std::vector<const PredicateDef*>> by_name;
    for (const auto& [key, def] : out_.preds)
      if (!def.closure) by_name[def.name].push_back(&def);
    for (const auto& [name, defs] : by_name) {
      if (defs.size() < 2) continue;
      for (const PredicateDef* def : defs) {
        for (const PredicateDef* other : defs) {
          if (other->arity >= def->arity) continue;
          Span at = def->clauses.empty() ? def->span : def->clauses.front()->head.name_span;
          sink_.warning("W001", at,
                        "`" + def->name + "` is defined with " + std::to_string(def->arity) + " and with " +
                            std::to_string(other->arity) + " arguments",
                        {"the other definition is at " + sink_.location(other->span)});
        }
      }
    }
  }

  void check_head(const Clause& c) {
    for (const Expr& a : c.head.args) {
      if (a.kind == ExprKind::kAggregate) {
        if (a.args.size() != 1 || a.args[0].kind != ExprKind::kVar) {
          sink_.error("E012", a.span, "an aggregate takes one variable: `" + a.name + "(x)`");
        }
      } else if (contains_aggregate(a)) {
        sink_.error("E012", a.span, "an aggregate must be a whole head argument");
      } else if (a.kind == ExprKind::kCompound && !a.is_ground()) {
        sink_.error("E042", a.span, "a rule head cannot build a term from variables",
                    {"terms are matched, not built: bind the whole term to a variable in the body"});
      }
    }
    for (const Literal& l : c.body) {
      if (l.kind == LiteralKind::kCompare) {
        if (contains_aggregate(l.lhs) || contains_aggregate(l.rhs))
          sink_.error("E012", l.span, "aggregates are only allowed as a rule head argument");
        continue;
      }
      for (const Expr& a : l.atom.args) {
        if (contains_aggregate(a))
          sink_.error("E012", a.span, "aggregates are only allowed as a rule head argument");
        if (a.kind == ExprKind::kArith)
          sink_.error("E043", a.span, "arithmetic is not allowed as an atom argument",
                      {"bind it to a variable: `..., d = t2 - t1`"});
      }
    }
  }

  // Binds an atom to what it names; reports unknown names and arity mismatches.
  void resolve_literal(const Literal& l) {
    if (l.kind == LiteralKind::kCompare) return;
    const Atom& a = l.atom;
    std::size_t n = a.args.size();
    if (find_builtin(a.pred, a.closure, n)) {
      const BuiltinInfo* b = find_builtin(a.pred, a.closure, n);
      if (a.episode && !b->episodic) {
        sink_.error("E032", a.episode_span,
                    "`" + b->name + "` is not tied to an episode; `@" + *a.episode + "` does not apply");
      }
      return;
    }
    std::string full = a.closure ? a.pred + "+" : a.pred;
    for (const BuiltinInfo& b : builtins()) {
      if (b.name == full) {
        sink_.error("E031", a.span,
                    "`" + full + "` takes " + std::to_string(b.columns.size()) + " argument" +
                        (b.columns.size() == 1 ? "" : "s") + ", " + std::to_string(n) + " given",
                    {"usage: " + b.signature});
        return;
      }
    }
    if (a.closure) {
      if (n != 2) {
        sink_.error("E033", a.name_span, "`" + full + "` is a transitive closure and takes 2 arguments");
        return;
      }
      const BuiltinInfo* base = find_builtin(a.pred, false, 2);
      PredicateDef* user = out_.find(PredicateDef::key_of(a.pred, false, 2));
      if (!base && !user) {
        unknown(a);
        return;
      }
      synthesize_closure(a);
      return;
    }
    if (out_.find(PredicateDef::key_of(a.pred, false, n))) return;
    for (const auto& [key, def] : out_.preds) {
      if (def.name == a.pred && !def.closure) {
        sink_.error("E031", a.span,
                    "`" + a.pred + "` takes " + std::to_string(def.arity) + " argument" +
                        (def.arity == 1 ? "" : "s") + ", " + std::to_string(n) + " given",
                    {"`" + a.pred + "` is defined at " + sink_.location(def.span)});
        return;
      }
    }
    unknown(a);
  }

  void unknown(const Atom& a) {
    std::vector<std::string> names = builtin_names();
    for (const auto& [key, def] : out_.preds)
      if (def.name[0] != '$' && !def.closure) names.push_back(def.name);
    std::string full = a.display_name();
    std::string best = closest_name(full, names);
    std::vector<std::string> notes;
    if (!best.empty()) notes.push_back("did you mean `" + best + "`?");
    sink_.error("E030", a.name_span, "unknown predicate `" + full + "`", notes);
  }

  void synthesize_closure(const Atom& use) {
    std::string key = PredicateDef::key_of(use.pred, true, 2);
    if (out_.find(key)) return;
    PredicateDef& def = out_.preds[key];
    def.name = use.pred;
    def.arity = 2;
    def.closure = true;
    def.span = use.name_span;
    def.doc = "transitive closure of " + use.pred;
    Span s = use.name_span;
    auto atom = [&](bool closure, const char* x, const char* y) {
      Atom a;
      a.pred = use.pred;
      a.closure = closure;
      a.has_parens = true;
      a.args = {var_expr(x, s), var_expr(y, s)};
      a.span = s;
      a.name_span = s;
      return a;
    };
    auto lit = [&](Atom a) {
      Literal l;
      l.kind = LiteralKind::kAtom;
      l.atom = std::move(a);
      l.span = s;
      return l;
    };
    auto base = std::make_unique<Clause>();
    base->kind = ClauseKind::kRule;
    base->head = atom(true, "x", "y");
    base->body.push_back(lit(atom(false, "x", "y")));
    base->span = s;
    auto step = std::make_unique<Clause>();
    step->kind = ClauseKind::kRule;
    step->head = atom(true, "x", "z");
    step->body.push_back(lit(atom(true, "x", "y")));
    step->body.push_back(lit(atom(false, "y", "z")));
    step->span = s;
    def.clauses = {base.get(), step.get()};
    out_.clauses.push_back(base.get());
    out_.clauses.push_back(step.get());
    out_.synthesized.push_back(std::move(base));
    out_.synthesized.push_back(std::move(step));
  }

  void print(const std::string& name, Span at) {
    const PredicateDef* found = nullptr;
    for (const auto& [key, def] : out_.preds)
      if (def.name == name && !def.closure && (!found || def.arity > found->arity)) found = &def;
    if (!found) {
      std::vector<std::string> names;
      for (const auto& [key, def] : out_.preds) names.push_back(def.name);
      for (const BuiltinInfo& b : builtins()) names.push_back(b.name);
      std::string best = closest_name(name, names);
      std::vector<std::string> notes;
      if (!best.empty()) notes.push_back("did you mean `" + best + "`?");
      if (find_builtin(name, false, 1) || is_builtin_name(name))
        notes.push_back("built-ins are printed with a query: `?- " + name + "(...).`");
      sink_.error("E030", at, "no rules define `" + name + "`", notes);
      return;
    }
    out_.query_pred = found->key();
    for (int i = 0; i < found->arity; ++i) out_.query_columns.push_back(column_name(*found, i));
  }

  static std::string column_name(const PredicateDef& def, int i) {
    // The first rule's head variable names, when they are plain variables.
    for (const Clause* c : def.clauses) {
      const Expr& a = c->head.args[static_cast<std::size_t>(i)];
      if (a.kind == ExprKind::kVar) return a.name;
      if (a.kind == ExprKind::kAggregate && !a.args.empty()) return a.name + "_" + expr_to_string(a.args[0]);
    }
    return "arg" + std::to_string(i + 1);
  }

  void synthesize_query(const Clause& q) {
    out_.query = &q;
    // `?- Name.` prints a predicate.
    if (q.body.size() == 1 && q.body[0].kind == LiteralKind::kAtom && !q.body[0].atom.has_parens &&
        !q.body[0].atom.closure && !out_.find(PredicateDef::key_of(q.body[0].atom.pred, false, 0))) {
      for (const auto& [key, def] : out_.preds) {
        if (def.name == q.body[0].atom.pred && def.arity > 0) {
          print(def.name, q.body[0].atom.name_span);
          return;
        }
      }
    }
    for (const Literal& l : q.body) resolve_literal(l);
    check_head(q);
    // The answer columns: variables of the positive literals and comparisons (a variable only in a
    // negation is existential there, and the check reports it).
    std::vector<std::string> vars;
    for (const Literal& l : q.body)
      if (l.kind != LiteralKind::kNegated) collect_literal_vars(l, vars);
    auto clause = std::make_unique<Clause>();
    clause->kind = ClauseKind::kRule;
    clause->span = q.span;
    clause->body = q.body;
    clause->head.pred = "$Query";
    clause->head.has_parens = true;
    clause->head.span = q.span;
    clause->head.name_span = q.span;
    for (const std::string& v : vars) {
      if (v.empty() || v[0] == '_') continue;  // `_name` is an anonymous variable with a name
      clause->head.args.push_back(var_expr(v, q.span));
      out_.query_columns.push_back(v);
    }
    PredicateDef& def = define("$Query", static_cast<int>(clause->head.args.size()), q.span);
    def.clauses = {clause.get()};
    out_.clauses.push_back(clause.get());
    out_.query_pred = def.key();
    out_.synthesized_query = std::move(clause);
  }

  ResolvedProgram& out_;
  DiagnosticSink& sink_;
};

}  // namespace

void resolve(const std::vector<const Unit*>& units, const std::vector<CsvRelation>& csv,
             const std::string& print_predicate, ResolvedProgram& out, DiagnosticSink& sink) {
  Resolver(out, sink).run(units, csv, print_predicate);
}

std::string format_estimate(double rows) {
  char buf[32];
  std::snprintf(buf, sizeof buf, rows >= 10 || rows == 0 ? "%.0f" : "%.2g", rows);
  return buf;
}

std::string dump_resolved(const ResolvedProgram& program) {
  std::string s;
  for (const auto& [key, def] : program.preds) {
    s += def.display();
    if (def.episodic) s += " episodic";
    if (!def.types.empty()) {
      s += " (";
      for (std::size_t i = 0; i < def.types.size(); ++i)
        s += (i ? ", " : "") + std::string(type_name(def.types[i]));
      s += ")";
    }
    if (def.csv_path) s += " from " + *def.csv_path;
    s += "\n";
    for (const Clause* c : def.clauses) {
      s += "  " + (c->kind == ClauseKind::kFact ? atom_to_string(c->head) + "." : clause_to_string(*c));
      auto it = program.schedule.find(c);
      if (it != program.schedule.end() && c->kind == ClauseKind::kRule) {
        s += "   % order:";
        for (std::size_t i : it->second) s += " " + std::to_string(i + 1);
        auto rows = program.estimated_rows.find(c);
        if (rows != program.estimated_rows.end()) {
          s += "   % estimated rows:";
          for (double r : rows->second) s += " " + format_estimate(r);
        }
      }
      s += "\n";
    }
  }
  if (!program.query_pred.empty()) s += "query: " + program.query_pred + "\n";
  return s;
}

}  // namespace cramq::datalog
