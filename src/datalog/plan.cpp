// The planning pass: for every rule body, the literal order of least estimated cost. The cost model
// (docs/query-language.md, "How a rule body is planned"):
//
// - A partial order has an estimated number of rows (start: 1). Placing literal L after it costs
//   rows × cost(L | bound) and leaves rows × fanout(L | bound) rows, where `bound` is the set of
//   variables the literals before L bind. An order's cost is the sum over its literals.
// - cost and fanout per literal come from how lowering reads it (lower_builtins.cpp) and from the
//   database's statistics (StatisticsCatalog): a task with a known id is one key lookup (a check,
//   fanout at most 1); an unknown task with a goal pattern is the tasks whose goal has the pattern's
//   shape (term_shapes); Subtask+ with a known ancestor is its mean descendants (sqlite_stat1 of the
//   closure's key), with a known descendant its mean ancestors; Holds with a pattern costs a seek
//   per term of the pattern's shape. Trace tables are divided by the episodes when the episode is
//   already known (every literal after the first trace literal shares its episode).
// - A literal is placed only when it can be evaluated (its inputs bound, a negation's or comparison's
//   variables bound, one side of `=` bound, and `=` after the atoms that bind its variables): orders
//   the check pass accepts.
// - A literal whose variables are all bound is a check: fanout at most 1, cost at most one seek.
//
// Bodies of up to kExhaustivePlanLiterals literals are planned by dynamic programming over the subsets
// of placed literals (the variables bound after a subset do not depend on its order); longer ones
// greedily (the next literal is the one that leaves the fewest rows, then the cheapest).
#include "plan.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <set>

namespace cramq::datalog {

namespace {

using Mask = std::uint64_t;

constexpr double kDefaultTasks = 1000;
constexpr double kDefaultRows = 1000;   // a trace table the statistics do not know
constexpr double kUserRows = 100;       // per episode, a rule-defined relation
constexpr double kBoundArgument = 0.1;  // a user relation's rows kept per bound argument
constexpr double kFilter = 0.5;         // negations, `=`/`!=` on bound values, an unknown check
constexpr double kRangeFilter = 0.33;   // `<`, `<=`, `>`, `>=`
constexpr double kHoldingShare = 0.1;   // of a term shape's intervals in an episode, those holding at a time

struct Estimate {
  double fanout = 1;
  double cost = 1;
};

class BodyPlanner {
 public:
  BodyPlanner(const ResolvedProgram& p, const StatisticsCatalog* stats, const Clause& c)
      : p_(p), stats_(stats), c_(c) {}

  // Variables bound before the body starts (a negated call's arguments); after prepare().
  void bind_first(const std::set<std::string>& names) {
    for (const std::string& n : names) {
      auto it = index_.find(n);
      if (it != index_.end()) initial_ |= Mask{1} << it->second;
    }
  }

  // False when the body has more variables than a mask holds (then check's order stays).
  bool prepare() {
    for (const Literal& l : c_.body) {
      Lit info;
      info.literal = &l;
      if (l.kind == LiteralKind::kCompare) {
        info.lhs = vars(l.lhs);
        info.rhs = vars(l.rhs);
        info.vars = info.lhs | info.rhs;
        info.needs = l.op == "=" ? 0 : info.vars;
        info.binds = l.op == "=" ? info.vars : 0;
      } else {
        info.builtin = find_builtin(l.atom.pred, l.atom.closure, l.atom.args.size());
        if (!info.builtin) info.def = find_def(l.atom);
        for (std::size_t i = 0; i < l.atom.args.size(); ++i) {
          Mask m = vars(l.atom.args[i]);
          info.vars |= m;
          if (info.builtin && info.builtin->inputs[i]) info.needs |= m;
        }
        // WallClock(t, w): ready once t or w is (`_` is never bound).
        if (info.builtin && l.kind == LiteralKind::kAtom)
          for (std::size_t i : info.builtin->one_of)
            if (l.atom.args[i].kind != ExprKind::kAnon) info.one_of.push_back(vars(l.atom.args[i]));
        info.episodic = info.builtin ? info.builtin->episodic : (info.def && info.def->episodic);
        if (info.episodic || l.atom.episode) info.episode = var(episode_var_of(l.atom));
        if (l.kind == LiteralKind::kAtom) {
          info.binds = info.vars | info.episode;
        } else {
          info.needs = info.vars;
          if (l.atom.episode) info.needs |= info.episode;
        }
      }
      lits_.push_back(info);
    }
    if (overflow_) return false;
    // `x = e` binds x only when no positive atom of the body would: bound by `=` first, x would hold
    // e's value as e's type (a number) where the atom's column holds a term (W(o, w), w = 3), and the
    // rows would be rendered as the other type. So the variables atoms bind are bound by atoms.
    Mask atom_bound = 0;
    for (const Lit& l : lits_)
      if (l.literal->kind == LiteralKind::kAtom) atom_bound |= l.binds & ~l.needs;
    for (Lit& l : lits_)
      if (l.literal->kind == LiteralKind::kCompare && l.literal->op == "=") l.needs = l.vars & atom_bound;
    // A negated atom tied to the rule's episode waits for a positive literal that binds the episode.
    Mask positive_episodes = 0;
    for (const Lit& l : lits_)
      if (l.literal->kind == LiteralKind::kAtom) positive_episodes |= l.episode;
    for (Lit& l : lits_)
      if (l.literal->kind == LiteralKind::kNegated) l.needs |= l.episode & positive_episodes;
    return true;
  }

  // The cheapest order found, with the rows estimated after each literal; empty when none is valid.
  std::vector<std::size_t> best(std::vector<double>& rows) const {
    return lits_.size() <= kExhaustivePlanLiterals ? exhaustive(rows) : greedy(rows);
  }

 private:
  struct Lit {
    const Literal* literal = nullptr;
    const BuiltinInfo* builtin = nullptr;
    const PredicateDef* def = nullptr;
    Mask vars = 0, needs = 0, binds = 0, episode = 0;
    Mask lhs = 0, rhs = 0;  // comparisons
    bool episodic = false;
    // A built-in's one_of positions: bound together with `needs`, at least one of these must be.
    std::vector<Mask> one_of;
  };

  const PredicateDef* find_def(const Atom& a) const {
    auto it = p_.preds.find(PredicateDef::key_of(a.pred, a.closure, a.args.size()));
    return it == p_.preds.end() ? nullptr : &it->second;
  }

  Mask var(const std::string& name) {
    auto it = index_.find(name);
    if (it == index_.end()) {
      if (index_.size() == 64) {
        overflow_ = true;
        return 0;
      }
      it = index_.emplace(name, index_.size()).first;
    }
    return Mask{1} << it->second;
  }

  Mask vars(const Expr& e) {
    Mask m = e.kind == ExprKind::kVar ? var(e.name) : 0;
    for (const Expr& a : e.args) m |= vars(a);
    return m;
  }

  Mask expr_vars(const Expr& e) const {
    Mask m = 0;
    if (e.kind == ExprKind::kVar) m = Mask{1} << index_.at(e.name);
    for (const Expr& a : e.args) m |= expr_vars(a);
    return m;
  }

  static bool subset(Mask m, Mask of) { return (m & ~of) == 0; }

  bool ready(const Lit& l, Mask bound) const {
    if (!subset(l.needs, bound)) return false;
    if (l.builtin && !l.builtin->one_of.empty() && l.literal->kind == LiteralKind::kAtom &&
        std::none_of(l.one_of.begin(), l.one_of.end(), [&](Mask m) { return subset(m, bound); }))
      return false;
    if (l.literal->kind == LiteralKind::kCompare && l.literal->op == "=")
      return subset(l.lhs, bound) || subset(l.rhs, bound);
    return true;
  }

  double rows(const char* table, double fallback) const {
    return stats_ ? stats_->rows(table, fallback) : fallback;
  }
  double per_key(const char* index, std::size_t columns, double fallback) const {
    return stats_ ? stats_->rows_per_key(index, columns, fallback) : fallback;
  }
  double episodes() const { return std::max(1.0, rows("episodes", 1)); }
  double tasks() const { return std::max(1.0, rows("tasks", kDefaultTasks)); }

  // The shape counts of a term pattern (its functor, and its first argument's when a compound).
  const StatisticsCatalog::Shape* shape(const Expr& pattern) const {
    if (!stats_ || pattern.kind != ExprKind::kCompound) return nullptr;
    if (!pattern.args.empty() && pattern.args[0].kind == ExprKind::kCompound)
      if (auto* s = stats_->shape(pattern.name, pattern.args.size(), pattern.args[0].name,
                                  pattern.args[0].args.size()))
        return s;
    if (!pattern.args.empty() && pattern.args[0].kind != ExprKind::kCompound &&
        pattern.args[0].kind != ExprKind::kVar && pattern.args[0].kind != ExprKind::kAnon)
      if (auto* s = stats_->shape(pattern.name, pattern.args.size(), "", 0)) return s;
    return stats_->shape(pattern.name, pattern.args.size());
  }

  // Whether a variable of `pattern`'s arguments is bound: then the pattern's terms are those holding
  // that value, found through term_args' (arg, pos) index, not every term of the shape.
  bool narrowed(const Expr& pattern, Mask bound) const {
    return pattern.kind == ExprKind::kCompound && (expr_vars(pattern) & bound) != 0;
  }
  // Scales a shape's `terms` and the `rows` they have to the terms that hold one known argument value.
  void narrow(double& terms, double& rows_of_terms) const {
    const double holding = std::min(terms, per_key("term_args_by_arg", 2, 2));
    rows_of_terms *= holding / std::max(1.0, terms);
    terms = holding;
  }

  // Rows per episode when the episode is known, else over all of them.
  double in_episode(double total, const Lit& l, Mask bound) const {
    return (l.episode && subset(l.episode, bound)) ? total / episodes() : total;
  }

  // Subtask+'s rows per known task `task` (below it when `below`, else above), when a literal already
  // placed gives that task's goal a pattern: the closure rows of the tasks whose goal has the
  // pattern's shape (goal_closure_shapes), per such task. Grasp tasks have many times the mean
  // descendants of a task; navigation tasks far fewer ancestors than descendants.
  std::optional<double> closure_fanout(const Expr& task, Mask placed, bool below) const {
    if (task.kind != ExprKind::kVar || !stats_) return std::nullopt;
    for (std::size_t i = 0; i < lits_.size() && i < 64; ++i) {
      if (!(placed & (Mask{1} << i))) continue;
      const Lit& l = lits_[i];
      if (!l.builtin || l.builtin->id != BuiltinId::kTaskGoal || l.literal->kind != LiteralKind::kAtom)
        continue;
      const std::vector<Expr>& a = l.literal->atom.args;
      if (a.size() != 2 || a[0].kind != ExprKind::kVar || a[0].name != task.name) continue;
      const auto* s = shape(a[1]);
      const double rows = s ? (below ? s->descendants : s->ancestors) : 0;
      if (s && s->goal_tasks > 0 && rows > 0) return std::max(1.0, rows / s->goal_tasks);
    }
    return std::nullopt;
  }

  // `placed`: the literals (bit i: lits_[i]) before this one, 0 when unknown (more than 64).
  Estimate builtin(const Lit& l, Mask bound, Mask placed) const {
    const std::vector<Expr>& x = l.literal->atom.args;
    // `_` is not known: it matches any value (TaskGoal(a, _) lists the tasks that have a goal).
    auto known = [&](std::size_t i) {
      return i < x.size() && x[i].kind != ExprKind::kAnon && subset(expr_vars(x[i]), bound);
    };
    auto scan = [&](double total) {
      double r = std::max(1.0, in_episode(total, l, bound));
      return Estimate{r, r};
    };
    switch (l.builtin->id) {
      case BuiltinId::kTask:
      case BuiltinId::kTaskGoal:
      case BuiltinId::kTaskName:
      case BuiltinId::kTaskPath:
      case BuiltinId::kTaskStart:
      case BuiltinId::kTaskEnd:
      case BuiltinId::kTaskOutcome:
      case BuiltinId::kTaskResult:
      case BuiltinId::kTopLevel: {
        if (known(0)) return Estimate{x.size() > 1 && known(1) ? kFilter : 1, 1};
        if (l.builtin->id == BuiltinId::kTopLevel) return scan(episodes());
        if (x.size() > 1 && x[1].kind == ExprKind::kCompound && !known(1)) {
          // A goal pattern drives: its terms, then their tasks by (goal, episode).
          const auto* s = shape(x[1]);
          double goals = s ? s->goal_tasks : tasks() / 2;
          double terms = s ? s->terms : goals;
          if (narrowed(x[1], bound)) narrow(terms, goals);
          double r = std::max(1.0, in_episode(goals, l, bound));
          return Estimate{r, r + terms};
        }
        if (x.size() > 1 && known(1)) {
          const char* index = l.builtin->id == BuiltinId::kTaskGoal      ? "tasks_by_goal"
                              : l.builtin->id == BuiltinId::kTaskName    ? "tasks_by_name"
                              : l.builtin->id == BuiltinId::kTaskPath    ? "tasks_by_path"
                              : l.builtin->id == BuiltinId::kTaskOutcome ? "tasks_by_outcome"
                                                                         : nullptr;
          if (index) {
            double r = std::max(1.0, in_episode(per_key(index, 1, tasks() / 10), l, bound));
            return Estimate{r, r};
          }
        }
        // TaskGoal(t, g) with g unknown lists the tasks that have a goal (the partial index's rows).
        if (l.builtin->id == BuiltinId::kTaskGoal) return scan(rows("tasks_by_goal", tasks()));
        return scan(tasks());
      }
      case BuiltinId::kSubtask:
        if (known(1)) return Estimate{known(0) ? kFilter : 1, 1};
        if (known(0)) {
          double r = per_key("tasks_by_parent", 1, 3);
          return Estimate{r, r};
        }
        return scan(tasks());
      case BuiltinId::kSubtaskPlus: {
        if (known(0) && known(1)) return Estimate{kFilter, 1};
        if (known(0)) {
          double r = closure_fanout(x[0], placed, true).value_or(per_key("task_closure", 1, 3));
          return Estimate{r, r};
        }
        if (known(1)) {
          double r =
              closure_fanout(x[1], placed, false).value_or(per_key("task_closure_by_descendant", 1, 3));
          return Estimate{r, r};
        }
        return scan(rows("task_closure", 3 * tasks()));
      }
      case BuiltinId::kHolds:
      case BuiltinId::kOccurs: {
        const Expr& occ = unwrap_achieve(x[0]);
        const bool holds = l.builtin->id == BuiltinId::kHolds;
        const char* table = holds ? "occasions" : "events";
        if (occ.kind == ExprKind::kCompound && occ.name == "TaskStatus" && occ.args.size() == 2) {
          if (known(0)) return Estimate{kFilter, 1};
          if (subset(expr_vars(occ.args[0]), bound)) return Estimate{1, 2};
          if (l.episode && subset(l.episode, bound)) {
            // The episode's tasks, each one's statuses by key (lowering: task_status has no episode).
            const double statuses = rows("task_status", 2 * tasks()) / episodes() * kHoldingShare;
            return Estimate{std::max(1.0, statuses), tasks() / episodes()};
          }
          return scan(rows("task_status", 2 * tasks()) * kHoldingShare);
        }
        if (known(0)) return Estimate{kFilter, 1};
        if (occ.kind == ExprKind::kCompound) {
          const auto* s = shape(occ);
          double intervals = s ? s->occasions : rows(table, kDefaultRows) / 10;
          double terms = s ? s->terms : intervals;
          if (narrowed(occ, bound)) narrow(terms, intervals);
          double r = std::max(1.0, in_episode(intervals, l, bound) * (holds && known(1) ? kHoldingShare : 1));
          return Estimate{r, r + std::max(1.0, terms)};
        }
        return scan(rows(table, kDefaultRows) * (holds && known(1) ? kHoldingShare : 1));
      }
      case BuiltinId::kTaskFailureDescription:
      case BuiltinId::kFailureClass:
      case BuiltinId::kFailureAttribute:
        if (known(0) || (l.builtin->id == BuiltinId::kTaskFailureDescription && known(1)))
          return Estimate{1, 1};
        return scan(rows("failures", kDefaultRows));
      case BuiltinId::kEpisode:
      case BuiltinId::kEpisodeName:
        if (known(0) || (x.size() > 1 && known(1)))
          return Estimate{known(0) && x.size() > 1 && known(1) ? kFilter : 1, 1};
        return Estimate{episodes(), episodes()};
      case BuiltinId::kEpisodeStart:
      case BuiltinId::kEpisodeEnd:
        // A known time is compared on every episode row: no index holds wall-clock times.
        if (known(0)) return Estimate{known(1) ? kFilter : 1, 1};
        if (known(1)) return Estimate{1, episodes()};
        return Estimate{episodes(), episodes()};
      case BuiltinId::kWallClock:
        // One row of `episodes` per episode: a key lookup when the episode is known.
        if (l.episode && subset(l.episode, bound)) return Estimate{known(0) && known(1) ? kFilter : 1, 1};
        return Estimate{episodes(), episodes()};
      case BuiltinId::kRunningAt:
        if (l.episode && subset(l.episode, bound)) return Estimate{kFilter, 1};
        return Estimate{std::max(1.0, episodes() * kHoldingShare), episodes()};
      case BuiltinId::kFluentValueAt:
      case BuiltinId::kDesignatorValueAt:
      case BuiltinId::kDesignatorPropertyAt: {
        // (entity, value, time): the entity's rows by key, or the value's rows by its index.
        const BuiltinId id = l.builtin->id;
        const char* table = id == BuiltinId::kFluentValueAt       ? "fluents"
                            : id == BuiltinId::kDesignatorValueAt ? "designator_values"
                                                                  : "designator_properties";
        const char* by_value = id == BuiltinId::kFluentValueAt       ? "fluents_by_value"
                               : id == BuiltinId::kDesignatorValueAt ? "designator_values_by_value"
                                                                     : "designator_properties_by_property";
        if (known(0)) return Estimate{known(1) ? kFilter : 1, 2};
        if (known(1) && id == BuiltinId::kDesignatorPropertyAt) {
          // A description's properties hold from when it is given to the episode's end, so most hold
          // at any time (no holding share); an unknown d ranges over the designators and the objects
          // they resolved to, two rows per designator (lowering's designator list).
          double r = 2 * std::max(1.0, in_episode(per_key(by_value, 1, 10), l, bound));
          return Estimate{r, 2 * r};
        }
        if (known(1)) {
          double r = std::max(1.0, in_episode(per_key(by_value, 1, 10), l, bound) * kHoldingShare);
          return Estimate{r, r};
        }
        return scan(rows(table, kDefaultRows) * (known(2) ? kHoldingShare : 1));
      }
      case BuiltinId::kDesignatorEqual:
        if (known(0) || known(1)) return Estimate{known(0) && known(1) ? kFilter : 1, 2};
        return scan(rows("designator_equates", kDefaultRows));
      case BuiltinId::kDistance:
      case BuiltinId::kPositionX:
      case BuiltinId::kPositionY:
      case BuiltinId::kPositionZ:
      case BuiltinId::kYaw:
      case BuiltinId::kWithin:
        return Estimate{1, 1};
    }
    return Estimate{1, 1};
  }

  Estimate user(const Lit& l, Mask bound) const {
    double total = kUserRows * episodes();
    if (l.def) {
      bool facts_only = !l.def->clauses.empty() && !l.def->csv_path;
      std::size_t facts = 0;
      for (const Clause* c : l.def->clauses) {
        if (c->kind == ClauseKind::kFact)
          ++facts;
        else
          facts_only = false;
      }
      if (facts_only) total = static_cast<double>(facts) * (l.def->episodic ? episodes() : 1.0);
    }
    double r = in_episode(total, l, bound);
    for (const Expr& a : l.literal->atom.args)
      if (a.kind != ExprKind::kAnon && subset(expr_vars(a), bound)) r *= kBoundArgument;
    r = std::max(r, 0.5);
    // The relation is computed once per statement (a CTE or temp table); a row probes it.
    return Estimate{r, std::max(1.0, r)};
  }

  Estimate estimate(const Lit& l, Mask bound, Mask placed) const {
    const Literal& lit = *l.literal;
    if (lit.kind == LiteralKind::kCompare) {
      if (lit.op == "=" && !(subset(l.lhs, bound) && subset(l.rhs, bound))) return Estimate{1, 0.1};
      if (lit.op == "=") return Estimate{kFilter * kFilter, 0.1};
      if (lit.op == "!=") return Estimate{1 - kFilter * kFilter, 0.1};
      return Estimate{kRangeFilter, 0.1};
    }
    Estimate e = l.builtin ? builtin(l, bound, placed) : user(l, bound);
    if (lit.kind == LiteralKind::kNegated) return Estimate{kFilter, std::min(e.cost, 2.0)};
    // A check: every variable already bound.
    if (subset(l.vars | l.episode, bound)) e = Estimate{std::min(e.fanout, 1.0), std::min(e.cost, 2.0)};
    return e;
  }

  std::vector<std::size_t> exhaustive(std::vector<double>& rows_out) const {
    const std::size_t n = lits_.size();
    const std::size_t states = std::size_t{1} << n;
    struct State {
      double cost = std::numeric_limits<double>::infinity();
      double rows = 1;
      Mask bound = 0;
      std::size_t last = 0;
    };
    std::vector<State> dp(states);
    dp[0].cost = 0;
    dp[0].bound = initial_;
    for (std::size_t s = 0; s < states; ++s) {
      if (dp[s].cost == std::numeric_limits<double>::infinity()) continue;
      for (std::size_t i = 0; i < n; ++i) {
        if (s & (std::size_t{1} << i)) continue;
        const Lit& l = lits_[i];
        if (!ready(l, dp[s].bound)) continue;
        Estimate e = estimate(l, dp[s].bound, static_cast<Mask>(s));
        double cost = dp[s].cost + dp[s].rows * e.cost;
        State& next = dp[s | (std::size_t{1} << i)];
        if (cost < next.cost) {
          next.cost = cost;
          next.rows = dp[s].rows * e.fanout;
          next.bound = dp[s].bound | l.binds;
          next.last = i;
        }
      }
    }
    std::vector<std::size_t> order;
    if (dp[states - 1].cost == std::numeric_limits<double>::infinity()) return order;
    for (std::size_t s = states - 1; s != 0;) {
      std::size_t i = dp[s].last;
      order.push_back(i);
      rows_out.push_back(dp[s].rows);
      s &= ~(std::size_t{1} << i);
    }
    std::reverse(order.begin(), order.end());
    std::reverse(rows_out.begin(), rows_out.end());
    return order;
  }

  std::vector<std::size_t> greedy(std::vector<double>& rows_out) const {
    std::vector<bool> placed(lits_.size(), false);
    std::vector<std::size_t> order;
    Mask bound = initial_;
    Mask placed_mask = 0;
    double rows = 1;
    for (std::size_t step = 0; step < lits_.size(); ++step) {
      std::size_t pick = lits_.size();
      Estimate best;
      for (std::size_t i = 0; i < lits_.size(); ++i) {
        if (placed[i] || !ready(lits_[i], bound)) continue;
        Estimate e = estimate(lits_[i], bound, placed_mask);
        if (pick == lits_.size() || e.fanout < best.fanout ||
            (e.fanout == best.fanout && e.cost < best.cost)) {
          pick = i;
          best = e;
        }
      }
      if (pick == lits_.size()) return {};
      placed[pick] = true;
      if (lits_.size() <= 64) placed_mask |= Mask{1} << pick;
      order.push_back(pick);
      bound |= lits_[pick].binds;
      rows *= best.fanout;
      rows_out.push_back(rows);
    }
    return order;
  }

  const ResolvedProgram& p_;
  const StatisticsCatalog* stats_;
  const Clause& c_;
  std::vector<Lit> lits_;
  std::map<std::string, std::size_t> index_;
  bool overflow_ = false;
  Mask initial_ = 0;
};

}  // namespace

std::vector<std::size_t> plan_body(const ResolvedProgram& program, const StatisticsCatalog* statistics,
                                   const Clause& clause, const std::set<std::string>& bound) {
  auto scheduled = program.schedule.find(&clause);
  std::vector<std::size_t> order =
      scheduled == program.schedule.end() ? std::vector<std::size_t>() : scheduled->second;
  if (clause.body.size() < 2) return order;
  BodyPlanner planner(program, statistics, clause);
  if (!planner.prepare()) return order;
  planner.bind_first(bound);
  std::vector<double> rows;
  std::vector<std::size_t> best = planner.best(rows);
  return best.size() == clause.body.size() ? best : order;
}

bool plan(ResolvedProgram& program, const StatisticsCatalog* statistics,
          const std::optional<std::chrono::steady_clock::time_point>& deadline) {
  for (auto& [clause, order] : program.schedule) {
    if (deadline && std::chrono::steady_clock::now() > *deadline) return false;
    if (clause->body.size() < 2) continue;
    BodyPlanner planner(program, statistics, *clause);
    if (!planner.prepare()) continue;
    std::vector<double> rows;
    std::vector<std::size_t> best = planner.best(rows);
    // Check scheduled every literal; a body the planner finds no order for keeps check's (unreachable:
    // the planner accepts every order check does).
    if (best.size() != order.size()) continue;
    order = std::move(best);
    program.estimated_rows[clause] = std::move(rows);
  }
  return true;
}

}  // namespace cramq::datalog
