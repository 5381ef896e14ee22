// Pass 4, check: infers column types and episode-ness of every user predicate (a fixpoint over the
// rules), schedules each rule body so that every variable is bound by a positive literal before a
// negation, comparison or time-indexed built-in reads it (safety), and stratifies negation and
// aggregation. Errors are reported only in the last round, once types have settled.
#include <algorithm>
#include <functional>
#include <set>

#include "dependency_graph.h"
#include "parser.h"
#include "passes.h"

namespace cramq::datalog {

namespace {

// A string, number or time written in a head: its column's type comes from the value itself.
bool literal_constant(const Expr& e) {
  return e.kind == ExprKind::kString || e.kind == ExprKind::kInt || e.kind == ExprKind::kFloat ||
         e.kind == ExprKind::kTime || e.kind == ExprKind::kWallTime;
}

bool numeric(Type t) {
  return t == Type::kNumber || t == Type::kTime || t == Type::kWallTime || t == Type::kTerm ||
         t == Type::kUnknown;
}

// A time (ns since an episode's start) and a wall-clock time (ns since 1970) are both integers, and
// mixing them up gives answers that look right and are not: the pair needs WallClock between them.
bool times_mixed(Type a, Type b) {
  return (a == Type::kTime && b == Type::kWallTime) || (a == Type::kWallTime && b == Type::kTime);
}

// Can a value of type `value` stand where `column` is expected (joins, equality)?
bool compatible(Type value, Type column) {
  if (value == Type::kUnknown || column == Type::kUnknown || value == column) return true;
  if ((value == Type::kNumber && column == Type::kTime) || (value == Type::kTime && column == Type::kNumber))
    return true;
  if ((value == Type::kNumber && column == Type::kWallTime) ||
      (value == Type::kWallTime && column == Type::kNumber))
    return true;
  if (value == Type::kTerm && column == Type::kNumber) return true;  // via the term's number value
  if (value == Type::kNumber && column == Type::kTerm) return true;  // compared by number value
  // A string value and a string term compare by their text.
  if ((value == Type::kString && column == Type::kTerm) || (value == Type::kTerm && column == Type::kString))
    return true;
  return false;
}

Type merge(Type a, Type b, bool& conflict) {
  if (a == Type::kUnknown) return b;
  if (b == Type::kUnknown || a == b) return a;
  if ((a == Type::kNumber && b == Type::kTime) || (a == Type::kTime && b == Type::kNumber))
    return Type::kTime;
  if ((a == Type::kNumber && b == Type::kWallTime) || (a == Type::kWallTime && b == Type::kNumber))
    return Type::kWallTime;
  conflict = true;
  return a;
}

void vars_of(const Expr& e, std::vector<const Expr*>& out) {
  if (e.kind == ExprKind::kVar) out.push_back(&e);
  for (const Expr& a : e.args) vars_of(a, out);
}

class Checker {
 public:
  Checker(ResolvedProgram& p, DiagnosticSink& sink) : p_(p), sink_(sink) {}

  void run() {
    for (auto& [key, def] : p_.preds) {
      def.types.assign(static_cast<std::size_t>(def.arity), Type::kUnknown);
      if (def.csv_path) {
        def.types = def.csv_types;
        def.types.resize(static_cast<std::size_t>(def.arity), Type::kTerm);
      }
      infer_fact_types(def);
    }
    // Fixpoint over types and episode-ness; both only grow, so this ends.
    for (int round = 0; round < 64; ++round) {
      changed_ = false;
      for (auto& [key, def] : p_.preds)
        for (const Clause* c : def.clauses) analyze(def, *c, false);
      if (!changed_) break;
    }
    for (auto& [key, def] : p_.preds) {
      for (Type& t : def.types)
        if (t == Type::kUnknown) t = Type::kTerm;
    }
    for (auto& [key, def] : p_.preds) {
      for (const Clause* c : def.clauses) analyze(def, *c, true);
    }
    stratify();
  }

 private:
  struct RuleState {
    std::map<std::string, Type> types;
    std::set<std::string> bound;
    bool report = false;
  };

  bool is_bound(const RuleState& s, const Expr& e) const {
    std::vector<const Expr*> vs;
    vars_of(e, vs);
    for (const Expr* v : vs)
      if (!s.bound.count(v->name)) return false;
    return true;
  }

  Type expr_type(RuleState& s, const Expr& e) {
    switch (e.kind) {
      case ExprKind::kVar: {
        auto it = s.types.find(e.name);
        return it == s.types.end() ? Type::kUnknown : it->second;
      }
      case ExprKind::kInt:
      case ExprKind::kFloat:
        return Type::kNumber;
      case ExprKind::kTime:
        return Type::kTime;
      case ExprKind::kWallTime:
        return Type::kWallTime;
      case ExprKind::kString:
        return Type::kUnknown;  // a string term or an EpisodeName string
      case ExprKind::kSymbol:
      case ExprKind::kCompound:
        return Type::kTerm;
      case ExprKind::kArith: {
        Type a = expr_type(s, e.args[0]);
        Type b = expr_type(s, e.args[1]);
        for (std::size_t i = 0; i < 2; ++i) {
          Type t = i == 0 ? a : b;
          if (!numeric(t) && s.report)
            sink_.error(
                "E051", e.args[i].span,
                std::string("arithmetic on a ") + type_name(t) + " (`" + expr_to_string(e.args[i]) + "`)");
        }
        const Type t = arith_type(e.op, a, b);
        if (t != Type::kUnknown) return t;
        if (s.report && numeric(a) && numeric(b)) {
          const bool sum = e.op == '+' || e.op == '-';
          sink_.error("E051", e.span,
                      std::string("cannot ") +
                          (e.op == '+'   ? "add two wall-clock times"
                           : e.op == '-' ? "subtract a wall-clock time from a time"
                           : e.op == '*' ? "multiply a wall-clock time"
                                         : "divide a wall-clock time") +
                          " (`" + expr_to_string(e) + "`)",
                      {sum ? "a wall-clock time plus or minus a time is a wall-clock time; two wall-clock "
                             "times differ by a time"
                           : "only the difference of two wall-clock times (a time) can be scaled"});
        }
        return Type::kNumber;
      }
      case ExprKind::kAggregate:
      case ExprKind::kAnon:
        return Type::kUnknown;
    }
    return Type::kUnknown;
  }

  void bind_var(RuleState& s, const Expr& v, Type t) {
    s.bound.insert(v.name);
    auto it = s.types.find(v.name);
    if (it == s.types.end() || it->second == Type::kUnknown) {
      s.types[v.name] = t;
    } else if (s.report && !compatible(it->second, t)) {
      sink_.error("E050", v.span,
                  "type mismatch: `" + v.name + "` is a " + type_name(it->second) +
                      " but is used here as a " + type_name(t));
    }
  }

  // Types (and, for positive atoms, binds) one argument against a column type.
  void match(RuleState& s, const Expr& e, Type column, bool binds) {
    switch (e.kind) {
      case ExprKind::kAnon:
        return;
      case ExprKind::kVar:
        if (binds || s.bound.count(e.name)) {
          bind_var(s, e, column);
        }
        return;
      case ExprKind::kSymbol:
      case ExprKind::kCompound:
        if (s.report && column != Type::kTerm && column != Type::kUnknown)
          sink_.error("E050", e.span,
                      "type mismatch: the term `" + expr_to_string(e) + "` where a " + type_name(column) +
                          " is expected");
        for (const Expr& a : e.args) match(s, a, Type::kTerm, binds);
        return;
      case ExprKind::kTime:
      case ExprKind::kWallTime: {
        const Type t = e.kind == ExprKind::kTime ? Type::kTime : Type::kWallTime;
        if (s.report && !compatible(t, column)) {
          std::vector<std::string> notes;
          if (times_mixed(t, column))
            notes.push_back("`WallClock(t, w)` maps an episode's time t to its wall-clock time w and back");
          sink_.error("E050", e.span,
                      std::string("type mismatch: a ") + type_name(t) + " where a " + type_name(column) +
                          " is expected",
                      notes);
        }
        return;
      }
      case ExprKind::kString:
        if (s.report && column != Type::kTerm && column != Type::kString && column != Type::kUnknown)
          sink_.error("E050", e.span,
                      std::string("type mismatch: a string where a ") + type_name(column) + " is expected");
        return;
      default:
        return;
    }
  }

  // The occasion argument of Holds: Achieve(s) is s; TaskStatus(task, s) has a task argument.
  void match_occasion(RuleState& s, const Expr& e, bool binds) {
    if (e.kind == ExprKind::kCompound && e.name == "Achieve" && e.args.size() == 1) {
      match_occasion(s, e.args[0], binds);
      return;
    }
    if (e.kind == ExprKind::kCompound && e.name == "TaskStatus" && e.args.size() == 2) {
      match(s, e.args[0], Type::kTask, binds);
      match(s, e.args[1], Type::kTerm, binds);
      return;
    }
    match(s, e, Type::kTerm, binds);
  }

  const Expr* time_interval(const Expr& e) const {
    if (e.kind == ExprKind::kCompound && (e.name == "During" || e.name == "Throughout") && e.args.size() == 2)
      return &e;
    return nullptr;
  }

  // Whether the always-needed inputs of built-in `b` are bound (its one_of positions aside).
  bool ready_inputs(const RuleState& s, const Atom& a, const BuiltinInfo& b) const {
    for (std::size_t i = 0; i < a.args.size(); ++i)
      if (b.inputs[i] && !is_bound(s, a.args[i])) return false;
    return true;
  }

  // Variables an atom needs bound before it can be evaluated.
  bool ready_atom(const RuleState& s, const Atom& a) const {
    const BuiltinInfo* b = find_builtin(a.pred, a.closure, a.args.size());
    if (!b) return true;
    for (std::size_t i = 0; i < a.args.size(); ++i)
      if (b->inputs[i] && !is_bound(s, a.args[i])) return false;
    if (b->one_of.empty()) return true;
    for (std::size_t i : b->one_of)
      if (a.args[i].kind != ExprKind::kAnon && is_bound(s, a.args[i])) return true;
    return false;
  }

  bool atom_episodic(const Atom& a) const {
    if (const BuiltinInfo* b = find_builtin(a.pred, a.closure, a.args.size())) return b->episodic;
    const PredicateDef* d = p_.find(PredicateDef::key_of(a.pred, a.closure, a.args.size()));
    return d && d->episodic;
  }

  void place_atom(RuleState& s, const Atom& a, bool positive) {
    const BuiltinInfo* b = find_builtin(a.pred, a.closure, a.args.size());
    if (b) {
      for (std::size_t i = 0; i < a.args.size(); ++i) {
        if (b->id == BuiltinId::kHolds && i == 0) {
          match_occasion(s, a.args[0], positive);
        } else if (b->id == BuiltinId::kHolds && i == 1 && time_interval(a.args[1])) {
          for (const Expr& t : a.args[1].args) match(s, t, Type::kTime, false);
        } else {
          match(s, a.args[i], b->columns[i], positive && !b->inputs[i]);
        }
      }
    } else if (const PredicateDef* d = p_.find(PredicateDef::key_of(a.pred, a.closure, a.args.size()))) {
      for (std::size_t i = 0; i < a.args.size(); ++i) match(s, a.args[i], d->types[i], positive);
    }
    if (positive && atom_episodic(a)) {
      Expr ev;
      ev.kind = ExprKind::kVar;
      ev.name = episode_var_of(a);
      ev.span = a.episode ? a.episode_span : a.span;
      bind_var(s, ev, Type::kEpisode);
    }
    if (!positive && a.episode && !s.bound.count(*a.episode) && s.report) {
      sink_.error("E040", a.episode_span,
                  "episode variable `" + *a.episode + "` of a negated atom is not bound");
    }
  }

  void check_compare(RuleState& s, const Literal& l) {
    Type a = expr_type(s, l.lhs);
    Type b = expr_type(s, l.rhs);
    if (!s.report) return;
    auto bad = [&](const std::string& why) {
      sink_.error("E051", l.span, "cannot compare " + why + ": `" + literal_to_string(l) + "`");
    };
    // `s > 100` would compare nanoseconds without saying so: a time compares with a time literal. Zero
    // is zero in every unit, so `d > 0` stays valid.
    auto bare_number = [](const Expr& e) {
      return (e.kind == ExprKind::kInt && e.ival != 0) || (e.kind == ExprKind::kFloat && e.fval != 0.0);
    };
    if ((a == Type::kWallTime && bare_number(l.rhs)) || (b == Type::kWallTime && bare_number(l.lhs))) {
      const std::string number = expr_to_string(a == Type::kWallTime ? l.rhs : l.lhs);
      sink_.error("E054", a == Type::kWallTime ? l.rhs.span : l.lhs.span,
                  "cannot compare a wall-clock time with the bare number `" + number + "`",
                  {"help: write the wall-clock time in ISO 8601, e.g. `2026-12-17T14:03:07Z`"});
      return;
    }
    if (times_mixed(a, b)) {
      sink_.error("E051", l.span,
                  "cannot compare a time with a wall-clock time: `" + literal_to_string(l) + "`",
                  {"a time counts from its episode's start; `WallClock(t, w)` maps it to the wall-clock "
                   "time w and back"});
      return;
    }
    if ((a == Type::kWallTime && b == Type::kTerm) || (a == Type::kTerm && b == Type::kWallTime)) {
      bad("a wall-clock time with a term");
      return;
    }
    if ((a == Type::kTime && bare_number(l.rhs)) || (b == Type::kTime && bare_number(l.lhs))) {
      const bool right = a == Type::kTime && bare_number(l.rhs);
      const std::string number = expr_to_string(right ? l.rhs : l.lhs);
      const std::string fixed = right ? expr_to_string(l.lhs) + " " + l.op + " " + number + "ms"
                                      : number + "ms " + l.op + " " + expr_to_string(l.rhs);
      sink_.error("E054", right ? l.rhs.span : l.lhs.span,
                  "cannot compare a time with the bare number `" + number + "`: give it a unit",
                  {"help: `" + fixed + "` (time literals: ns, us, ms, s, min, h)"});
      return;
    }
    if ((a == Type::kTime && b == Type::kTerm) || (a == Type::kTerm && b == Type::kTime)) {
      bad("a time with a term");
      return;
    }
    auto entity = [](Type t) {
      return t == Type::kTask || t == Type::kFailure || t == Type::kEpisode || t == Type::kString;
    };
    if ((entity(a) || entity(b)) && a != b && a != Type::kUnknown && b != Type::kUnknown &&
        !(a == Type::kNumber || b == Type::kNumber)) {
      bad(std::string("a ") + type_name(a) + " with a " + type_name(b));
      return;
    }
    if (l.op != "=" && l.op != "!=" && (entity(a) || entity(b)) && a != Type::kString)
      bad(std::string("the order of ") + type_name(entity(a) ? a : b) + "s");
  }

  // Schedules and types one clause; updates the head predicate's types and episode-ness.
  void analyze(PredicateDef& def, const Clause& c, bool report) {
    RuleState s;
    s.report = report;
    std::size_t errors_before = sink_.diagnostics().size();
    std::vector<std::size_t> order;
    if (c.kind == ClauseKind::kFact) {
      for (std::size_t i = 0; i < c.head.args.size(); ++i) {
        const Expr& a = c.head.args[i];
        Type t = literal_constant(a) ? head_constant_type(def, i, a) : Type::kTerm;
        update_type(def, i, t, a.span, report);
      }
      return;
    }
    std::vector<bool> placed(c.body.size(), false);
    for (std::size_t n = 0; n < c.body.size(); ++n) {
      std::size_t pick = c.body.size();
      for (int priority = 0; priority < 3 && pick == c.body.size(); ++priority) {
        for (std::size_t i = 0; i < c.body.size() && pick == c.body.size(); ++i) {
          if (placed[i]) continue;
          const Literal& l = c.body[i];
          if (priority == 0 && l.kind == LiteralKind::kAtom && ready_atom(s, l.atom)) pick = i;
          if (priority == 1 && l.kind == LiteralKind::kCompare && l.op == "=" &&
              (is_bound(s, l.lhs) || is_bound(s, l.rhs)))
            pick = i;
          if (priority == 2 && l.kind == LiteralKind::kCompare && is_bound(s, l.lhs) && is_bound(s, l.rhs))
            pick = i;
          if (priority == 2 && l.kind == LiteralKind::kNegated) {
            bool ok = true;
            for (const Expr& a : l.atom.args)
              if (!is_bound(s, a)) ok = false;
            if (ok) pick = i;
          }
        }
      }
      if (pick == c.body.size()) break;
      placed[pick] = true;
      order.push_back(pick);
      const Literal& l = c.body[pick];
      if (l.kind == LiteralKind::kAtom) {
        place_atom(s, l.atom, true);
      } else if (l.kind == LiteralKind::kNegated) {
        place_atom(s, l.atom, false);
      } else if (l.op == "=" && !(is_bound(s, l.lhs) && is_bound(s, l.rhs))) {
        const Expr& known = is_bound(s, l.lhs) ? l.lhs : l.rhs;
        const Expr& target = is_bound(s, l.lhs) ? l.rhs : l.lhs;
        Type t = expr_type(s, known);
        if (target.kind == ExprKind::kVar) {
          bind_var(s, target, t == Type::kUnknown ? Type::kTerm : t);
        } else if (target.kind == ExprKind::kCompound) {
          if (report && t != Type::kTerm && t != Type::kUnknown)
            sink_.error("E050", target.span,
                        std::string("a ") + type_name(t) + " cannot match a term pattern");
          match(s, target, Type::kTerm, true);
        } else if (report) {
          sink_.error("E040", target.span, "`" + expr_to_string(target) + "` has unbound variables",
                      {"only a variable or a term pattern can be bound by `=`"});
          std::vector<const Expr*> vs;
          vars_of(target, vs);
          for (const Expr* v : vs) s.bound.insert(v->name);
        }
      } else {
        check_compare(s, l);
      }
    }
    if (report) {
      for (std::size_t i = 0; i < c.body.size(); ++i) {
        if (placed[i]) continue;
        report_unsafe(s, c.body[i]);
      }
    }
    // The head.
    bool episodic = c.head.episode.has_value() || s.bound.count(kImplicitEpisode) > 0;
    if (c.head.episode && report && !s.bound.count(*c.head.episode)) {
      sink_.error("E041", c.head.episode_span,
                  "head episode variable `" + *c.head.episode + "` is not bound");
    }
    for (std::size_t i = 0; i < c.head.args.size(); ++i) {
      const Expr& a = c.head.args[i];
      Type t = Type::kUnknown;
      if (a.kind == ExprKind::kAggregate) {
        Type inner = a.args.empty() ? Type::kUnknown : expr_type(s, a.args[0]);
        if (!a.args.empty() && report && !s.bound.count(a.args[0].name) && a.args[0].kind == ExprKind::kVar)
          sink_.error("E041", a.args[0].span,
                      "aggregated variable `" + a.args[0].name + "` is not bound in the body");
        if (a.name == "count")
          t = Type::kNumber;
        else if (inner == Type::kTime || inner == Type::kWallTime)
          t = inner;
        else
          t = Type::kNumber;
        if (report && inner == Type::kWallTime && a.name == "sum")
          sink_.error("E051", a.span, "`sum` of wall-clock times",
                      {"subtract a wall-clock time to get times, which add up"});
        if (report &&
            (inner == Type::kTask || inner == Type::kFailure || inner == Type::kEpisode ||
             inner == Type::kString) &&
            a.name != "count")
          sink_.error("E051", a.span, "`" + a.name + "` of a " + type_name(inner));
      } else if (a.kind == ExprKind::kAnon) {
        if (report) sink_.error("E041", a.span, "`_` in a rule head");
      } else {
        std::vector<const Expr*> vs;
        vars_of(a, vs);
        // A query's columns are its variables: one already reported unsafe needs no second error.
        bool quiet = c.head.pred == "$Query" && sink_.diagnostics().size() > errors_before;
        for (const Expr* v : vs)
          if (report && !quiet && !s.bound.count(v->name))
            sink_.error("E041", v->span,
                        "head variable `" + v->name + "` is not bound by a positive literal of the body");
        t = expr_type(s, a);
        if (literal_constant(a)) t = head_constant_type(def, i, a);
      }
      update_type(def, i, t, a.span, report);
    }
    if (episodic && !def.episodic) {
      def.episodic = true;
      changed_ = true;
    }
    if (report) {
      p_.schedule[&c] = order;
      p_.var_types[&c] = s.types;
    }
  }

  // The column types the predicate's inline facts give it (fact_column_type per column).
  void infer_fact_types(const PredicateDef& def) {
    std::vector<std::vector<const Expr*>> columns(static_cast<std::size_t>(def.arity));
    bool any = false;
    for (const Clause* c : def.clauses) {
      if (c->kind != ClauseKind::kFact) continue;
      any = true;
      for (std::size_t i = 0; i < c->head.args.size() && i < columns.size(); ++i)
        columns[i].push_back(&c->head.args[i]);
    }
    if (!any) return;
    std::vector<Type>& types = fact_types_[def.key()];
    for (const auto& column : columns) types.push_back(fact_column_type(column));
  }

  // A constant in a head: a string, number or time takes the type its column has in the facts (or the
  // CSV) when it fits there; otherwise numbers and strings are stored as terms, times as times.
  Type head_constant_type(const PredicateDef& def, std::size_t i, const Expr& a) const {
    Type column = Type::kUnknown;
    if (def.csv_path && i < def.csv_types.size()) column = def.csv_types[i];
    auto it = fact_types_.find(def.key());
    if (column == Type::kUnknown && it != fact_types_.end() && i < it->second.size()) column = it->second[i];
    bool number = a.kind == ExprKind::kInt || a.kind == ExprKind::kFloat || a.kind == ExprKind::kTime;
    if (a.kind == ExprKind::kWallTime) return Type::kWallTime;
    if (column == Type::kString && a.kind == ExprKind::kString) return Type::kString;
    if ((column == Type::kNumber || column == Type::kTime) && number)
      return a.kind == ExprKind::kTime ? Type::kTime : column;
    return a.kind == ExprKind::kTime ? Type::kTime : Type::kTerm;
  }

  void update_type(PredicateDef& def, std::size_t i, Type t, Span at, bool report) {
    bool conflict = false;
    Type merged = merge(def.types[i], t, conflict);
    if (conflict) {
      if (report && !reported_conflict_.count(def.key() + std::to_string(i))) {
        reported_conflict_.insert(def.key() + std::to_string(i));
        sink_.error("E052", at,
                    "argument " + std::to_string(i + 1) + " of `" + def.display() + "` is a " + type_name(t) +
                        " here but a " + type_name(def.types[i]) + " elsewhere");
      }
      return;
    }
    if (merged != def.types[i]) {
      def.types[i] = merged;
      changed_ = true;
    }
  }

  void report_unsafe(const RuleState& s, const Literal& l) {
    std::vector<const Expr*> vs;
    if (l.kind == LiteralKind::kCompare) {
      vars_of(l.lhs, vs);
      vars_of(l.rhs, vs);
    } else {
      const BuiltinInfo* b = find_builtin(l.atom.pred, l.atom.closure, l.atom.args.size());
      for (std::size_t i = 0; i < l.atom.args.size(); ++i)
        if (l.kind == LiteralKind::kNegated || (b && b->inputs[i])) vars_of(l.atom.args[i], vs);
      if (l.kind == LiteralKind::kAtom && b && !b->one_of.empty() && ready_inputs(s, l.atom, *b)) {
        // None of the positions of which one must be bound is (WallClock(t, w) with neither).
        std::string names;
        for (std::size_t i : b->one_of) {
          const std::string text = expr_to_string(l.atom.args[i]);
          names += names.empty() ? "`" + text + "`" : " or `" + text + "`";
        }
        sink_.error(
            "E040", l.atom.span, "`" + l.atom.display_name() + "` needs " + names + " bound",
            {"bind one with another literal, e.g. `TaskStart(task, t), " + atom_to_string(l.atom) + "`"});
        return;
      }
    }
    for (const Expr* v : vs) {
      if (s.bound.count(v->name)) continue;
      std::vector<std::string> notes;
      std::string what;
      if (l.kind == LiteralKind::kNegated) {
        what = "in a negated atom";
        notes.push_back("bind `" + v->name + "` with a positive atom, or write `_` if any value will do");
      } else if (l.kind == LiteralKind::kCompare) {
        what = "in a comparison";
        notes.push_back("bind `" + v->name + "` with a positive atom");
      } else {
        what = "in `" + l.atom.display_name() + "`, which needs it bound";
        notes.push_back("bind `" + v->name + "` with another literal, e.g. `TaskEnd(task, " + v->name + ")`");
      }
      sink_.error("E040", v->span, "unsafe variable `" + v->name + "` " + what, notes);
      return;
    }
  }

  struct Edge {
    std::string to;
    bool negative;
    const Literal* lit;  // the literal (negated atom) or nullptr for an aggregate rule
    const Clause* clause;
  };

  void stratify() {
    std::map<std::string, std::vector<Edge>> graph;
    for (auto& [key, def] : p_.preds) {
      for (const Clause* c : def.clauses) {
        if (c->kind != ClauseKind::kRule) continue;
        bool aggregate = false;
        for (const Expr& a : c->head.args) aggregate |= a.kind == ExprKind::kAggregate;
        for (const Literal& l : c->body) {
          if (l.kind == LiteralKind::kCompare) continue;
          std::string to = PredicateDef::key_of(l.atom.pred, l.atom.closure, l.atom.args.size());
          if (!p_.find(to)) continue;
          graph[key].push_back(Edge{to, l.kind == LiteralKind::kNegated || aggregate, &l, c});
        }
      }
    }
    std::map<std::string, std::vector<std::string>> successors;
    for (const auto& [from, edges] : graph)
      for (const Edge& e : edges) successors[from].push_back(e.to);
    std::vector<std::string> roots;
    for (const auto& entry : p_.preds) roots.push_back(entry.first);
    std::map<std::string, int> component;
    int components = 0;
    for (const auto& members : strongly_connected_components(roots, successors)) {
      for (const std::string& m : members) component[m] = components;
      ++components;
    }
    for (auto& [from, edges] : graph) {
      for (const Edge& e : edges) {
        if (!e.negative || component[from] != component[e.to]) continue;
        // A path back from e.to to `from` inside the component, for the note.
        std::vector<std::string> path = find_path(graph, component, e.to, from);
        std::string cycle =
            p_.preds[from].display() + (e.lit->kind == LiteralKind::kNegated ? " -not-> " : " -aggregate-> ");
        for (std::size_t i = 0; i < path.size(); ++i)
          cycle += p_.preds[path[i]].display() + (i + 1 < path.size() ? " -> " : "");
        Span at = e.lit->kind == LiteralKind::kNegated ? e.lit->span : e.clause->head.span;
        sink_.error("E060", at,
                    e.lit->kind == LiteralKind::kNegated
                        ? "negation of `" + p_.preds[e.to].display() +
                              "` inside its own recursion cannot be stratified"
                        : "aggregate over `" + p_.preds[e.to].display() +
                              "` inside its own recursion cannot be stratified",
                    {"cycle: " + cycle});
      }
    }
  }

  std::vector<std::string> find_path(std::map<std::string, std::vector<Edge>>& graph,
                                     std::map<std::string, int>& component, const std::string& from,
                                     const std::string& to) {
    std::map<std::string, std::string> prev;
    std::vector<std::string> queue{from};
    prev[from] = "";
    for (std::size_t qi = 0; qi < queue.size(); ++qi) {
      std::string v = queue[qi];
      if (v == to) break;
      for (const Edge& e : graph[v]) {
        if (component[e.to] != component[from] || prev.count(e.to)) continue;
        prev[e.to] = v;
        queue.push_back(e.to);
      }
    }
    std::vector<std::string> path;
    for (std::string v = to; !v.empty(); v = prev[v]) {
      path.push_back(v);
      if (v == from) break;
    }
    std::reverse(path.begin(), path.end());
    return path;
  }

  ResolvedProgram& p_;
  DiagnosticSink& sink_;
  bool changed_ = false;
  std::set<std::string> reported_conflict_;
  std::map<std::string, std::vector<Type>> fact_types_;  // by predicate key
};

}  // namespace

void check(ResolvedProgram& program, DiagnosticSink& sink) {
  Checker(program, sink).run();
}

}  // namespace cramq::datalog
