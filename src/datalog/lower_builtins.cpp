// How each built-in predicate reads the schema (src/store/schema.sql). The access paths are chosen
// so that the paper's formulas become index seeks: Subtask+ is the closure table, Holds at a time is
// a seek on (term, episode, t_begin) or on poses (episode, frame, t) for the latest sample, and
// entity-keyed tables take their episode from a row already joined when they can.
#include <cstdint>

#include "lower_internal.h"

namespace cramq::datalog {

namespace {

bool is_compound(const Expr& e, const char* functor, std::size_t arity) {
  return e.kind == ExprKind::kCompound && e.name == functor && e.args.size() == arity;
}

const Expr& unwrap_achieve(const Expr& e) {
  const Expr* o = &e;
  while (is_compound(*o, "Achieve", 1)) o = &o->args[0];
  return *o;
}

// Loc(f, p) with p to be read: both occasions and pose samples can answer it.
bool reads_poses(const Expr& occ) {
  const Expr& o = unwrap_achieve(occ);
  return is_compound(o, "Loc", 2) && (o.args[1].kind == ExprKind::kVar || o.args[1].kind == ExprKind::kAnon);
}

// From this many intervals per occasion and episode on, Holds with the term known seeks the one
// interval that can hold; below it, reading the few intervals that began before t costs fewer VM
// steps than the seek's subquery (docs/performance.md, "Bounded output and interval lookups").
constexpr double kManyIntervals = 8;

struct TimeSpec {
  enum Kind { kPoint, kDuring, kThroughout } kind = kPoint;
  std::string t, t1, t2;
};

// The end (exclusive) of the range of During(t1, t2) and Throughout(t1, t2) (docs/query-language.md,
// "Occasions over a range"): [t1, t2) when t1 < t2; the instant t1 when t1 = t2, so that a task that took
// no time asks about the moment it ran; a reversed range (t2 < t1) holds nothing, a condition of its own.
std::string range_end(const TimeSpec& ts) {
  return "(CASE WHEN " + ts.t2 + " > " + ts.t1 + " THEN " + ts.t2 + " ELSE " + ts.t1 + " + 1 END)";
}

}  // namespace

int Lowerer::builtin_variants(const BuiltinInfo& b, const Atom& a) {
  if (b.id == BuiltinId::kHolds && reads_poses(a.args[0])) return 2;
  return 1;
}

void Lowerer::lower_builtin(Scope& s, const BuiltinInfo& b, const Atom& a, int variant) {
  const std::vector<Expr>& x = a.args;
  // A task (failure) variable already read from a row of `tasks` (`failures`) reuses that row: the
  // paper's rules name the same task in several atoms, and each must not cost another join.
  auto reuse = [&](const Expr& e, const char* prefix, const char* column) -> std::string {
    if (e.kind != ExprKind::kVar) return "";
    const Binding* bound = s.lookup(e.name);
    if (!bound) return "";
    const std::string& sql = bound->sql;
    std::string p = prefix;
    std::string suffix = std::string(".") + column;
    if (sql.size() <= p.size() + suffix.size() || sql.compare(0, p.size(), p) != 0 ||
        sql.compare(sql.size() - suffix.size(), suffix.size(), suffix) != 0)
      return "";
    std::string alias_name = sql.substr(0, sql.size() - suffix.size());
    for (std::size_t i = p.size(); i < alias_name.size(); ++i)
      if (alias_name[i] < '0' || alias_name[i] > '9') return "";
    return alias_name;
  };
  auto tasks_row = [&](const char* column_for_arg1, Type t1, bool not_null) {
    std::string tk = reuse(x[0], "tk", "task");
    const bool task_known = x[0].kind != ExprKind::kVar || s.lookup(x[0].name) != nullptr;
    std::size_t task_table = s.from.size();
    if (tk.empty()) {
      tk = stored_alias("tk");
      s.from.push_back("tasks AS " + tk);
      bind(s, x[0], tk + ".task", Type::kTask);
    }
    if (column_for_arg1) {
      // Only a new variable (or `_`) needs the NULL test: equality with a value or a pattern excludes
      // NULL already, and a redundant `IS NOT NULL` makes SQLite seek a range instead of the value.
      const bool fresh =
          x[1].kind == ExprKind::kAnon || (x[1].kind == ExprKind::kVar && !s.lookup(x[1].name));
      if (not_null && fresh) s.where.push_back(tk + "." + column_for_arg1 + " IS NOT NULL");
      if (t1 == Type::kTerm && is_ground_term(x[1]))
        bind_constant(s, "tasks", column_for_arg1, tk + "." + column_for_arg1, x[1]);
      else if (t1 == Type::kTerm && task_known)
        // The task's row is a key lookup, so its goal term is known: take it apart by seeks on its
        // arguments (TaskGoal(super, Achieve(ObjectInHand(obj))) after Subtask+(super, task)); a list
        // of every matching term, probed per row, scanned that list once per task.
        bind(s, x[1], tk + "." + column_for_arg1, Type::kTerm);
      else if (t1 == Type::kTerm)
        bind_pattern_once(s, x[1], tk + "." + column_for_arg1);
      else
        bind(s, x[1], tk + "." + column_for_arg1, t1);
    }
    if (!task_known && task_table + 1 < s.from.size() && s.from[task_table] == "tasks AS " + tk) {
      // A task not yet known, matched against a pattern (TaskGoal(second, Achieve(ObjectInHand(obj)))
      // with obj known): the pattern's few terms first, then the task by (goal, episode); the other way
      // round reads every task of the episode. A known task (from Subtask+) is one key lookup first.
      std::string row = s.from[task_table];
      s.from.erase(s.from.begin() + static_cast<std::ptrdiff_t>(task_table));
      s.from.push_back(row);
    }
    // A task already known to be of this episode needs no comparison: a task's row names one episode,
    // and Subtask+ over 287,000 tasks compared it on every closure row (race Q1: a third more steps).
    const bool anchored =
        task_known && x[0].kind == ExprKind::kVar && s.anchored(episode_var_of(a), x[0].name);
    if (!anchored) bind_episode(s, a, tk + ".episode");
    anchor(s, a, x[0]);
    return tk;
  };
  auto time_of = [&](const Expr& e) {
    Type t;
    std::string sql = expr_sql(s, e, Type::kTime, &t);
    return numeric(sql, t);
  };
  auto interval = [&](const TimeSpec& ts, const std::string& begin, const std::string& end) {
    switch (ts.kind) {
      case TimeSpec::kPoint:
        s.where.push_back(begin + " <= " + ts.t);
        s.where.push_back(ts.t + " < " + end);
        break;
      case TimeSpec::kDuring:
        s.where.push_back(ts.t1 + " <= " + ts.t2);
        s.where.push_back(begin + " < " + range_end(ts));
        s.where.push_back(ts.t1 + " < " + end);
        break;
      case TimeSpec::kThroughout:
        s.where.push_back(ts.t1 + " <= " + ts.t2);
        s.where.push_back(begin + " <= " + ts.t1);
        s.where.push_back(range_end(ts) + " <= " + end);
        break;
    }
  };
  auto point = [&](const Expr& e) {
    TimeSpec ts;
    ts.t = time_of(e);
    return ts;
  };
  switch (b.id) {
    case BuiltinId::kTask:
      tasks_row(nullptr, Type::kUnknown, false);
      return;
    case BuiltinId::kTaskGoal:
      tasks_row("goal", Type::kTerm, true);
      return;
    case BuiltinId::kTaskName:
      tasks_row("name", Type::kTerm, false);
      return;
    case BuiltinId::kTaskPath:
      tasks_row("path", Type::kString, false);
      return;
    case BuiltinId::kTaskStart:
      tasks_row("t_start", Type::kTime, false);
      return;
    case BuiltinId::kTaskEnd:
      tasks_row("t_end", Type::kTime, true);
      return;
    case BuiltinId::kTaskOutcome:
      tasks_row("outcome", Type::kTerm, true);
      return;
    case BuiltinId::kTaskResult:
      tasks_row("result", Type::kTerm, true);
      return;
    case BuiltinId::kTopLevel: {
      std::string tk = tasks_row(nullptr, Type::kUnknown, false);
      s.where.push_back(tk + ".parent IS NULL");
      return;
    }
    case BuiltinId::kSubtask: {
      std::string tk = reuse(x[1], "tk", "task");
      if (tk.empty()) {
        tk = stored_alias("tk");
        s.from.push_back("tasks AS " + tk);
        bind(s, x[1], tk + ".task", Type::kTask);
      }
      s.where.push_back(tk + ".parent IS NOT NULL");
      bind(s, x[0], tk + ".parent", Type::kTask);
      bind_episode(s, a, tk + ".episode");
      anchor(s, a, x[0]);
      anchor(s, a, x[1]);
      return;
    }
    case BuiltinId::kSubtaskPlus: {
      std::string tc = stored_alias("tc");
      s.from.push_back("task_closure AS " + tc);
      bind(s, x[0], tc + ".ancestor", Type::kTask);
      bind(s, x[1], tc + ".descendant", Type::kTask);
      // Both ends are in one episode; take it from an end already read from `tasks` if there is one.
      defer_episode(s, a, {&x[0], &x[1]}, "(SELECT episode FROM tasks WHERE task = " + tc + ".ancestor)");
      if ((x[0].kind == ExprKind::kVar && s.anchored(episode_var_of(a), x[0].name)) ||
          (x[1].kind == ExprKind::kVar && s.anchored(episode_var_of(a), x[1].name))) {
        anchor(s, a, x[0]);
        anchor(s, a, x[1]);
      }
      return;
    }
    case BuiltinId::kTaskFailureDescription: {
      std::string f = stored_alias("f");
      s.from.push_back("failures AS " + f);
      bind(s, x[0], f + ".task", Type::kTask);
      bind(s, x[1], f + ".failure", Type::kFailure);
      bind_episode(s, a, f + ".episode");
      anchor(s, a, x[0]);
      anchor(s, a, x[1]);
      return;
    }
    case BuiltinId::kFailureClass: {
      std::string f = reuse(x[0], "f", "failure");
      if (f.empty()) {
        f = stored_alias("f");
        s.from.push_back("failures AS " + f);
        bind(s, x[0], f + ".failure", Type::kFailure);
      }
      if (is_ground_term(x[1]))
        bind_constant(s, "failures", "class", f + ".class", x[1]);
      else
        bind(s, x[1], f + ".class", Type::kTerm);
      bind_episode(s, a, f + ".episode");
      anchor(s, a, x[0]);
      return;
    }
    case BuiltinId::kFailureAttribute: {
      std::string fa = stored_alias("fa");
      s.from.push_back("failure_attributes AS " + fa);
      bind(s, x[0], fa + ".failure", Type::kFailure);
      bind(s, x[1], fa + ".name", Type::kTerm);
      bind(s, x[2], fa + ".value", Type::kTerm);
      defer_episode(s, a, {&x[0]}, "(SELECT episode FROM failures WHERE failure = " + fa + ".failure)");
      return;
    }
    case BuiltinId::kFluentValueAt: {
      std::string fl = stored_alias("fl");
      s.from.push_back("fluents AS " + fl);
      TimeSpec ts = point(x[2]);
      bind_episode(s, a, fl + ".episode");
      bind(s, x[0], fl + ".fluent", Type::kTerm);
      bind(s, x[1], fl + ".value", Type::kTerm);
      interval(ts, fl + ".t_begin", fl + ".t_end");
      return;
    }
    case BuiltinId::kDesignatorEqual: {
      std::string dc = stored_alias("dc");
      std::string dg = stored_alias("dg");
      s.from.push_back("designator_chain AS " + dc);
      s.from.push_back("designators AS " + dg);
      bind(s, x[0], dc + ".designator", Type::kTerm);
      bind(s, x[1], dc + ".member", Type::kTerm);
      s.where.push_back(dg + ".designator = " + dc + ".designator");
      bind_episode(s, a, dg + ".episode");
      return;
    }
    case BuiltinId::kDesignatorValueAt: {
      std::string dv = stored_alias("dv");
      TimeSpec ts = point(x[2]);
      const bool value_known = x[1].kind != ExprKind::kVar || s.lookup(x[1].name) != nullptr;
      const bool designator_known = x[0].kind != ExprKind::kVar || s.lookup(x[0].name) != nullptr;
      if (value_known || designator_known) {
        // By (value, episode) or by the designator: one seek either way.
        s.from.push_back("designator_values AS " + dv);
      } else {
        // Neither known: the episode's designators first, then their values.
        std::string dg = stored_alias("dg");
        s.from.push_back("designators AS " + dg);
        s.from.push_back("designator_values AS " + dv);
        s.where.push_back(dg + ".designator = " + dv + ".designator");
        s.where.push_back(dg + ".episode = " + dv + ".episode");
      }
      bind(s, x[0], dv + ".designator", Type::kTerm);
      bind(s, x[1], dv + ".value", Type::kTerm);
      interval(ts, dv + ".t_begin", dv + ".t_end");
      bind_episode(s, a, dv + ".episode");
      anchor(s, a, x[0]);
      if (x[0].kind == ExprKind::kVar) s.designators.insert(x[0].name);
      return;
    }
    case BuiltinId::kDesignatorPropertyAt: {
      // The newest description in d's equate chain as of t, then its properties at t. When d is not a
      // designator but an object atom, any designator that resolved to it at t (documented extension).
      std::string dn = stored_alias("dn");
      std::string dp = stored_alias("dp");
      std::string dg = stored_alias("dg");
      s.from.push_back("designator_newest AS " + dn);
      s.from.push_back("designator_properties AS " + dp);
      TimeSpec ts = point(x[2]);
      bool d_bound = x[0].kind != ExprKind::kVar || s.lookup(x[0].name);
      // A designator read from a designator column of a row that bound this episode (say by
      // DesignatorValueAt) is known to be one, and to be of the episode: one seek, no episode join.
      const bool d_designator = d_bound && x[0].kind == ExprKind::kVar && s.is_designator(x[0].name);
      const bool d_anchored = d_designator && s.anchored(episode_var_of(a), x[0].name);
      if (!d_anchored) s.from.push_back("designators AS " + dg);
      if (d_designator) {
        s.where.push_back(dn + ".designator = " + expr_sql(s, x[0], Type::kTerm, nullptr));
      } else if (d_bound && x[0].kind != ExprKind::kAnon) {
        Type t;
        std::string d = expr_sql(s, x[0], Type::kTerm, &t);
        std::string dv = stored_alias("dv");
        const Binding* episode = s.lookup(episode_var_of(a));
        s.where.push_back(dn + ".designator IN (SELECT " + d + " UNION ALL SELECT " + dv +
                          ".designator FROM designator_values AS " + dv + " WHERE " + dv + ".value = " + d +
                          (episode ? " AND " + dv + ".episode = " + episode->sql : std::string()) + " AND " +
                          dv + ".t_begin <= " + ts.t + " AND " + ts.t + " < " + dv + ".t_end)");
      } else if (x[0].kind == ExprKind::kAnon) {
        bind(s, x[0], dn + ".designator", Type::kTerm);
      } else {
        // An unbound d ranges over what a bound d matches: the designators themselves and the objects
        // they resolved to at t, so that the literal means the same wherever the plan puts it.
        std::string dc = stored_alias("dc");
        s.from.push_back("(SELECT designator AS via, designator AS d, " + std::to_string(-INT64_MAX) +
                         " AS t_begin, " + std::to_string(INT64_MAX) +
                         " AS t_end FROM designators UNION ALL SELECT designator, value, t_begin, t_end FROM "
                         "designator_values) AS " +
                         dc);
        s.where.push_back(dc + ".via = " + dn + ".designator");
        interval(ts, dc + ".t_begin", dc + ".t_end");
        bind(s, x[0], dc + ".d", Type::kTerm);
      }
      interval(ts, dn + ".t_begin", dn + ".t_end");
      s.where.push_back(dp + ".designator = " + dn + ".newest");
      bind(s, x[1], dp + ".property", Type::kTerm);
      interval(ts, dp + ".t_begin", dp + ".t_end");
      if (!d_anchored) {
        s.where.push_back(dg + ".designator = " + dn + ".designator");
        bind_episode(s, a, dg + ".episode");
        anchor(s, a, x[0]);
      }
      return;
    }
    case BuiltinId::kOccurs: {
      std::string ev = stored_alias("ev");
      // A pattern holding a value an earlier literal bound (PickUp(obj) with obj known): its few terms
      // before the events that hold them, found by the key (term, episode, t). Otherwise the events
      // first, and the pattern's tables stay free: with only the episode known, the episode's events
      // are fewer than the pattern's terms in every episode.
      const bool pattern = x[0].kind == ExprKind::kCompound && holds_known_value(s, x[0], true);
      if (pattern) bind(s, x[0], ev + ".term", Type::kTerm);
      s.from.push_back("events AS " + ev);
      if (!pattern) bind(s, x[0], ev + ".term", Type::kTerm);
      bind_episode(s, a, ev + ".episode");
      bind(s, x[1], ev + ".t", Type::kTime);
      return;
    }
    case BuiltinId::kEpisode: {
      std::string e = stored_alias("e");
      s.from.push_back("episodes AS " + e);
      bind(s, x[0], e + ".episode", Type::kEpisode);
      return;
    }
    case BuiltinId::kEpisodeName: {
      std::string e = stored_alias("e");
      s.from.push_back("episodes AS " + e);
      bind(s, x[0], e + ".episode", Type::kEpisode);
      bind(s, x[1], e + ".name", Type::kString);
      return;
    }
    case BuiltinId::kDistance:
    case BuiltinId::kWithin: {
      Type tp, tq;
      std::string p = expr_sql(s, x[0], Type::kTerm, &tp);
      std::string q = expr_sql(s, x[1], Type::kTerm, &tq);
      std::string d = d_.pose_function(PoseFunction::kDistance, p, q);
      if (b.id == BuiltinId::kWithin) {
        Type tr;
        std::string r = numeric(expr_sql(s, x[2], Type::kNumber, &tr), tr);
        s.where.push_back(d + " <= " + r);
      } else {
        s.where.push_back(d + " IS NOT NULL");
        bind(s, x[2], d, Type::kNumber);
      }
      return;
    }
    case BuiltinId::kPositionX:
    case BuiltinId::kPositionY:
    case BuiltinId::kPositionZ:
    case BuiltinId::kYaw: {
      PoseFunction f = b.id == BuiltinId::kPositionX   ? PoseFunction::kPositionX
                       : b.id == BuiltinId::kPositionY ? PoseFunction::kPositionY
                       : b.id == BuiltinId::kPositionZ ? PoseFunction::kPositionZ
                                                       : PoseFunction::kYaw;
      Type tp;
      std::string p = expr_sql(s, x[0], Type::kTerm, &tp);
      std::string v = d_.pose_function(f, p, "");
      s.where.push_back(v + " IS NOT NULL");
      bind(s, x[1], v, Type::kNumber);
      return;
    }
    case BuiltinId::kHolds:
      break;
  }

  // Holds(occ, time).
  TimeSpec ts;
  const Expr& when = x[1];
  if (is_compound(when, "During", 2) || is_compound(when, "Throughout", 2)) {
    ts.kind = when.name == "During" ? TimeSpec::kDuring : TimeSpec::kThroughout;
    ts.t1 = time_of(when.args[0]);
    ts.t2 = time_of(when.args[1]);
  } else {
    ts.t = time_of(when);
  }
  const Expr& occ = unwrap_achieve(x[0]);
  if (is_compound(occ, "TaskStatus", 2)) {
    const Expr& task = occ.args[0];
    const Binding* episode = s.lookup(episode_var_of(a));
    if (episode && task.kind == ExprKind::kVar && !s.lookup(task.name)) {
      // The episode is known and the task is not: the episode's tasks, then each one's statuses by the
      // key (task, t_begin). task_status has no episode column, so its status index would list the
      // status's rows of every episode for each row before it.
      std::string tk = stored_alias("tk");
      s.from.push_back("tasks AS " + tk);
      s.where.push_back(tk + ".episode = " + episode->sql);
      bind(s, task, tk + ".task", Type::kTask);
      anchor(s, a, task);
    }
    std::string st = stored_alias("st");
    s.from.push_back("task_status AS " + st);
    bind(s, task, st + ".task", Type::kTask);
    bind(s, occ.args[1], st + ".status", Type::kTerm);
    interval(ts, st + ".t_begin", st + ".t_end");
    defer_episode(s, a, {&task}, "(SELECT episode FROM tasks WHERE task = " + st + ".task)");
    return;
  }
  const Binding* ep = s.lookup(episode_var_of(a));
  if (variant == 1) {
    // The pose stream of frame f: sample i holds during [t_i, t_{i+1}). With the episode and frame
    // known, the sample at t is one seek: the latest sample starting at or before t.
    const Expr& frame = occ.args[0];
    bool frame_known =
        frame.kind != ExprKind::kAnon && (frame.kind != ExprKind::kVar || s.lookup(frame.name));
    std::string ps = stored_alias("ps");
    s.from.push_back("poses AS " + ps);
    if (ep && frame_known) {
      Type tf;
      std::string f = expr_sql(s, frame, Type::kTerm, &tf);
      auto latest = [&](const std::string& t) {
        return "(SELECT pose FROM poses WHERE episode = " + ep->sql + " AND frame = " + f + " AND t <= " + t +
               " ORDER BY t DESC LIMIT 1)";
      };
      switch (ts.kind) {
        case TimeSpec::kPoint:
          s.where.push_back(ps + ".pose = " + latest(ts.t));
          s.where.push_back(ts.t + " < " + ps + ".t_end");
          break;
        case TimeSpec::kThroughout:
          s.where.push_back(ts.t1 + " <= " + ts.t2);
          s.where.push_back(ps + ".pose = " + latest(ts.t1));
          s.where.push_back(range_end(ts) + " <= " + ps + ".t_end");
          break;
        case TimeSpec::kDuring:
          s.where.push_back(ts.t1 + " <= " + ts.t2);
          s.where.push_back(ps + ".episode = " + ep->sql);
          s.where.push_back(ps + ".frame = " + f);
          s.where.push_back(ps + ".t >= COALESCE((SELECT t FROM poses WHERE episode = " + ep->sql +
                            " AND frame = " + f + " AND t <= " + ts.t1 + " ORDER BY t DESC LIMIT 1), " +
                            ts.t1 + ")");
          s.where.push_back(ps + ".t < " + range_end(ts));
          s.where.push_back(ts.t1 + " < " + ps + ".t_end");
          break;
      }
    } else {
      bind(s, frame, ps + ".frame", Type::kTerm);
      bind_episode(s, a, ps + ".episode");
      interval(ts, ps + ".t", ps + ".t_end");
    }
    bind(s, occ.args[1], "(-" + ps + ".pose)", Type::kTerm);
    return;
  }
  std::string oc = stored_alias("oc");
  const std::size_t conditions_before = s.where.size();
  if (occ.kind == ExprKind::kCompound && !occ.is_ground()) {
    // A pattern (Loc(Robot, p)): its few matching terms first, then one seek per term on the key
    // (term, episode, t_begin); the other way round reads every earlier occasion of the episode.
    if (ep && !holds_known_value(s, occ, true)) {
      episode_pattern_terms(s, occ, ep->sql, oc + ".term");
    } else {
      bind_pattern_once(s, occ, oc + ".term");
    }
    s.from.push_back("occasions AS " + oc);
  } else if (occ.kind == ExprKind::kVar && s.lookup(occ.name)) {
    s.from.push_back("occasions AS " + oc);
    // A goal read from the trace: Holds(Achieve(s), t) means Holds(s, t).
    const Binding* v = s.lookup(occ.name);
    // The Achieve(s) terms (a few dozen goals) are listed once per statement, then looked up per row in
    // memory: two B-tree seeks per row cost more.
    std::string tg = alias("tg");
    std::string ta = alias("ta");
    std::string ach = alias("ach");
    s.where.push_back(oc + ".term = COALESCE((SELECT " + ach + ".arg FROM (SELECT DISTINCT " + tg +
                      ".term AS term, " + ta + ".arg AS arg FROM " + terms_src_ + " AS " + tg + ", " +
                      term_args_src_ + " AS " + ta + " WHERE " + tg + ".functor = " + text_param("Achieve") +
                      " AND " + tg + ".arity = 1 AND " + ta + ".term = " + tg + ".term AND " + ta +
                      ".pos = 0) AS " + ach + " WHERE " + ach + ".term = " + v->sql + "), " + v->sql + ")");
  } else {
    s.from.push_back("occasions AS " + oc);
    bind(s, occ, oc + ".term", Type::kTerm);
  }
  // The occasion's term as an expression of what precedes it in the join (the pattern's term, the
  // bound variable, the constant): the condition that binding it just added, `X = oc.term`.
  std::string term;
  std::size_t term_condition = 0;
  bool other_reads_oc = false;
  for (std::size_t i = conditions_before; i < s.where.size(); ++i) {
    const std::string& w = s.where[i];
    const std::string lhs = oc + ".term = ";
    const std::string rhs = " = " + oc + ".term";
    std::string other;
    if (w.compare(0, lhs.size(), lhs) == 0)
      other = w.substr(lhs.size());
    else if (w.size() > rhs.size() && w.compare(w.size() - rhs.size(), rhs.size(), rhs) == 0)
      other = w.substr(0, w.size() - rhs.size());
    if (term.empty() && !other.empty() && other.find(oc + ".") == std::string::npos) {
      term = other;
      term_condition = i;
    } else if (w.find(oc + ".") != std::string::npos) {
      other_reads_oc = true;
    }
  }
  // Mean intervals of one occasion in one episode (sqlite_stat1 on the key (term, episode, t_begin)).
  const double per_key = statistics_ ? statistics_->rows_per_key("occasions", 2, 0) : 0;
  if (per_key < kManyIntervals || !ep || term.empty() || other_reads_oc || s.from.empty() ||
      s.from.back() != "occasions AS " + oc) {
    bind_episode(s, a, oc + ".episode");
    interval(ts, oc + ".t_begin", oc + ".t_end");
    return;
  }
  // The term and the episode known, an occasion of many intervals per episode: Holds binds nothing,
  // it is a test, not a join. The intervals of one occasion in one episode never overlap (the importer
  // ignores a begin while it holds), so the one that can hold at t is the latest to begin at or before
  // t: one seek for its end, where joining the table read every earlier interval of the term.
  s.from.pop_back();
  s.where.erase(s.where.begin() + static_cast<std::ptrdiff_t>(term_condition));
  // The subqueries' own alias (oc2 becomes oc2l), so that no name of the outer query is shadowed.
  const std::string l = oc + "l";
  const std::string from =
      " FROM occasions AS " + l + " WHERE " + l + ".term = " + term + " AND " + l + ".episode = " + ep->sql;
  auto latest = [&](const char* column, const std::string& t) {
    return "(SELECT " + l + "." + column + from + " AND " + l + ".t_begin <= " + t + " ORDER BY " + l +
           ".t_begin DESC LIMIT 1)";
  };
  switch (ts.kind) {
    case TimeSpec::kPoint:
      s.where.push_back(ts.t + " < " + latest("t_end", ts.t));
      break;
    case TimeSpec::kThroughout:
      // The interval holding at t1 lasts to the range's end.
      s.where.push_back(ts.t1 + " <= " + ts.t2);
      s.where.push_back(range_end(ts) + " <= " + latest("t_end", ts.t1));
      break;
    case TimeSpec::kDuring:
      // The interval holding at t1, or one that began within (t1, end of the range).
      s.where.push_back(ts.t1 + " <= " + ts.t2);
      s.where.push_back("(" + ts.t1 + " < " + latest("t_end", ts.t1) + " OR EXISTS (SELECT 1" + from +
                        " AND " + l + ".t_begin > " + ts.t1 + " AND " + l + ".t_begin < " + range_end(ts) +
                        "))");
      break;
  }
}

}  // namespace cramq::datalog
