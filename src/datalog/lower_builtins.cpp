// How each built-in predicate reads the schema (src/store/schema.sql), one function per built-in; Holds
// and the time conditions live in lower_holds.cpp and lower_intervals.cpp. The access paths are chosen
// so that the paper's formulas become index seeks: Subtask+ is the closure table, and entity-keyed
// tables take their episode from a row already joined when they can.
#include <cstdint>

#include "lower_internal.h"

namespace cramq::datalog {

int Lowerer::builtin_variants(const BuiltinInfo& b, const Atom& a) {
  if (b.id == BuiltinId::kHolds && reads_poses(a.args[0])) return 2;
  return 1;
}

void Lowerer::lower_builtin(Scope& s, const BuiltinInfo& b, const Atom& a, int variant) {
  switch (b.id) {
    case BuiltinId::kTask:
    case BuiltinId::kTaskGoal:
    case BuiltinId::kTaskName:
    case BuiltinId::kTaskPath:
    case BuiltinId::kTaskStart:
    case BuiltinId::kTaskEnd:
    case BuiltinId::kTaskOutcome:
    case BuiltinId::kTaskResult:
    case BuiltinId::kTopLevel:
      return lower_task_literal(s, a, b.id);
    case BuiltinId::kSubtask:
      return lower_subtask(s, a);
    case BuiltinId::kSubtaskPlus:
      return lower_subtask_plus(s, a);
    case BuiltinId::kTaskFailureDescription:
      return lower_task_failure_description(s, a);
    case BuiltinId::kFailureClass:
      return lower_failure_class(s, a);
    case BuiltinId::kFailureAttribute:
      return lower_failure_attribute(s, a);
    case BuiltinId::kFluentValueAt:
      return lower_fluent_value_at(s, a);
    case BuiltinId::kDesignatorEqual:
      return lower_designator_equal(s, a);
    case BuiltinId::kDesignatorValueAt:
      return lower_designator_value_at(s, a);
    case BuiltinId::kDesignatorPropertyAt:
      return lower_designator_property_at(s, a);
    case BuiltinId::kOccurs:
      return lower_occurs(s, a);
    case BuiltinId::kEpisode:
    case BuiltinId::kEpisodeName:
      return lower_episode(s, a, b.id);
    case BuiltinId::kEpisodeStart:
    case BuiltinId::kEpisodeEnd:
      return lower_episode_wall_time(s, a, b.id);
    case BuiltinId::kWallClock:
      return lower_wall_clock(s, a);
    case BuiltinId::kRunningAt:
      return lower_running_at(s, a);
    case BuiltinId::kDistance:
    case BuiltinId::kWithin:
      return lower_distance(s, a, b.id);
    case BuiltinId::kPositionX:
    case BuiltinId::kPositionY:
    case BuiltinId::kPositionZ:
    case BuiltinId::kYaw:
      return lower_pose_component(s, a, b.id);
    case BuiltinId::kHolds:
      return lower_holds(s, a, variant);
  }
}

std::string Lowerer::reuse_row(Scope& s, const Expr& e, const char* prefix, const char* column) {
  if (e.kind != ExprKind::kVar) return "";
  const Binding* bound = s.lookup(e.name);
  if (!bound) return "";
  const std::string& sql = bound->sql;
  std::string p = prefix;
  std::string suffix = std::string(".") + column;
  if (sql.size() <= p.size() + suffix.size() || sql.compare(0, p.size(), p) != 0 ||
      sql.compare(sql.size() - suffix.size(), suffix.size(), suffix) != 0) {
    for (const Scope* scope = &s; scope; scope = scope->outer) {
      auto row = scope->rows.find(p + ":" + e.name);
      if (row != scope->rows.end()) return row->second;
    }
    return "";
  }
  std::string alias_name = sql.substr(0, sql.size() - suffix.size());
  for (std::size_t i = p.size(); i < alias_name.size(); ++i)
    if (alias_name[i] < '0' || alias_name[i] > '9') return "";
  return alias_name;
}

std::string Lowerer::tasks_row(Scope& s, const Atom& a, const char* column_for_arg1, Type t1, bool not_null) {
  const std::vector<Expr>& x = a.args;
  std::string tk = reuse_row(s, x[0], "tk", "task");
  const bool task_known = x[0].kind != ExprKind::kVar || s.lookup(x[0].name) != nullptr;
  std::size_t task_table = s.from.size();
  if (tk.empty()) {
    tk = stored_alias("tk");
    s.from.push_back("tasks AS " + tk);
    bind(s, x[0], tk + ".task", Type::kTask);
    if (task_known && x[0].kind == ExprKind::kVar) s.rows["tk:" + x[0].name] = tk;
  }
  if (column_for_arg1) {
    // Only a new variable (or `_`) needs the NULL test: equality with a value or a pattern excludes
    // NULL already, and a redundant `IS NOT NULL` makes SQLite seek a range instead of the value.
    const bool fresh = x[1].kind == ExprKind::kAnon || (x[1].kind == ExprKind::kVar && !s.lookup(x[1].name));
    // On a row with a rare constant, `+` keeps the NULL test from being an index range (see below).
    if (not_null && fresh)
      s.where.push_back((rare_rows_.count(tk) ? "+" : "") + tk + "." + column_for_arg1 + " IS NOT NULL");
    if (t1 == Type::kTerm && is_ground_term(x[1])) {
      const double share = bind_constant(s, "tasks", column_for_arg1, tk + "." + column_for_arg1, x[1]);
      // A rare value (TaskOutcome(t, Failed): 1% of the tasks) should find its tasks through its own
      // index. Without sqlite_stat4 SQLite prices tasks_by_outcome at its mean rows per value (half
      // the tasks) and reads every task with a goal (the partial index tasks_by_goal, for the
      // `goal IS NOT NULL` of a TaskGoal on the same row) instead: twice the work on the race's Q5.
      if (statistics_ && share >= 0 &&
          share * statistics_->rows("tasks", 0) < statistics_->rows("tasks_by_goal", 0)) {
        rare_rows_.insert(tk);
        for (std::string& w : s.where)
          if (w.rfind(tk + ".", 0) == 0 && w.size() > 12 && w.compare(w.size() - 12, 12, " IS NOT NULL") == 0)
            w = "+" + w;
      }
    } else if (t1 == Type::kTerm && task_known)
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
  const bool anchored = task_known && x[0].kind == ExprKind::kVar && s.anchored(episode_var_of(a), x[0].name);
  if (!anchored) bind_episode(s, a, tk + ".episode");
  anchor(s, a, x[0]);
  return tk;
}

void Lowerer::lower_task_literal(Scope& s, const Atom& a, BuiltinId id) {
  switch (id) {
    case BuiltinId::kTaskGoal:
      tasks_row(s, a, "goal", Type::kTerm, true);
      return;
    case BuiltinId::kTaskName:
      tasks_row(s, a, "name", Type::kTerm, false);
      return;
    case BuiltinId::kTaskPath:
      tasks_row(s, a, "path", Type::kString, false);
      return;
    case BuiltinId::kTaskStart:
      tasks_row(s, a, "t_start", Type::kTime, false);
      return;
    case BuiltinId::kTaskEnd:
      tasks_row(s, a, "t_end", Type::kTime, true);
      return;
    case BuiltinId::kTaskOutcome:
      tasks_row(s, a, "outcome", Type::kTerm, true);
      return;
    case BuiltinId::kTaskResult:
      tasks_row(s, a, "result", Type::kTerm, true);
      return;
    case BuiltinId::kTopLevel: {
      std::string tk = tasks_row(s, a, nullptr, Type::kUnknown, false);
      s.where.push_back(tk + ".parent IS NULL");
      return;
    }
    default: {  // Task(t)
      // A task id read from the database's own tables (a closure's ancestor, a failure's task) of a
      // row of this episode is a task of it: Task(t) holds, and needs no row.
      const Expr& t = a.args[0];
      const Binding* b = t.kind == ExprKind::kVar ? s.lookup(t.name) : nullptr;
      if (b && b->type == Type::kTask && stored_value(b->sql) && s.anchored(episode_var_of(a), t.name))
        return;
      tasks_row(s, a, nullptr, Type::kUnknown, false);
      return;
    }
  }
}

void Lowerer::lower_subtask(Scope& s, const Atom& a) {
  const std::vector<Expr>& x = a.args;
  std::string tk = reuse_row(s, x[1], "tk", "task");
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
}

void Lowerer::lower_subtask_plus(Scope& s, const Atom& a) {
  const std::vector<Expr>& x = a.args;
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
}

void Lowerer::lower_task_failure_description(Scope& s, const Atom& a) {
  const std::vector<Expr>& x = a.args;
  std::string f = stored_alias("f");
  s.from.push_back("failures AS " + f);
  bind(s, x[0], f + ".task", Type::kTask);
  bind(s, x[1], f + ".failure", Type::kFailure);
  bind_episode(s, a, f + ".episode");
  anchor(s, a, x[0]);
  anchor(s, a, x[1]);
}

void Lowerer::lower_failure_class(Scope& s, const Atom& a) {
  const std::vector<Expr>& x = a.args;
  std::string f = reuse_row(s, x[0], "f", "failure");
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
}

void Lowerer::lower_failure_attribute(Scope& s, const Atom& a) {
  const std::vector<Expr>& x = a.args;
  std::string fa = stored_alias("fa");
  s.from.push_back("failure_attributes AS " + fa);
  bind(s, x[0], fa + ".failure", Type::kFailure);
  bind(s, x[1], fa + ".name", Type::kTerm);
  bind(s, x[2], fa + ".value", Type::kTerm);
  defer_episode(s, a, {&x[0]}, "(SELECT episode FROM failures WHERE failure = " + fa + ".failure)");
}

void Lowerer::lower_fluent_value_at(Scope& s, const Atom& a) {
  const std::vector<Expr>& x = a.args;
  std::string fl = stored_alias("fl");
  s.from.push_back("fluents AS " + fl);
  TimeSpec ts = point(s, x[2]);
  bind_episode(s, a, fl + ".episode");
  bind(s, x[0], fl + ".fluent", Type::kTerm);
  bind(s, x[1], fl + ".value", Type::kTerm);
  interval(s, ts, fl + ".t_begin", fl + ".t_end");
}

void Lowerer::lower_designator_equal(Scope& s, const Atom& a) {
  const std::vector<Expr>& x = a.args;
  std::string dc = stored_alias("dc");
  std::string dg = stored_alias("dg");
  s.from.push_back("designator_chain AS " + dc);
  s.from.push_back("designators AS " + dg);
  bind(s, x[0], dc + ".designator", Type::kTerm);
  bind(s, x[1], dc + ".member", Type::kTerm);
  s.where.push_back(dg + ".designator = " + dc + ".designator");
  bind_episode(s, a, dg + ".episode");
}

void Lowerer::lower_designator_value_at(Scope& s, const Atom& a) {
  const std::vector<Expr>& x = a.args;
  std::string dv = stored_alias("dv");
  TimeSpec ts = point(s, x[2]);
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
  interval(s, ts, dv + ".t_begin", dv + ".t_end");
  bind_episode(s, a, dv + ".episode");
  anchor(s, a, x[0]);
  if (x[0].kind == ExprKind::kVar) s.designators.insert(x[0].name);
}

void Lowerer::lower_designator_property_at(Scope& s, const Atom& a) {
  const std::vector<Expr>& x = a.args;
  // The newest description in d's equate chain as of t, then its properties at t. When d is not a
  // designator but an object atom, any designator that resolved to it at t (documented extension).
  std::string dn = stored_alias("dn");
  std::string dp = stored_alias("dp");
  std::string dg = stored_alias("dg");
  s.from.push_back("designator_newest AS " + dn);
  s.from.push_back("designator_properties AS " + dp);
  TimeSpec ts = point(s, x[2]);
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
                      (episode ? " AND " + dv + ".episode = " + episode->sql : std::string()) + " AND " + dv +
                      ".t_begin <= " + ts.t + " AND " + ts.t + " < " + dv + ".t_end)");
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
    interval(s, ts, dc + ".t_begin", dc + ".t_end");
    bind(s, x[0], dc + ".d", Type::kTerm);
  }
  interval(s, ts, dn + ".t_begin", dn + ".t_end");
  s.where.push_back(dp + ".designator = " + dn + ".newest");
  bind(s, x[1], dp + ".property", Type::kTerm);
  interval(s, ts, dp + ".t_begin", dp + ".t_end");
  if (!d_anchored) {
    s.where.push_back(dg + ".designator = " + dn + ".designator");
    bind_episode(s, a, dg + ".episode");
    anchor(s, a, x[0]);
  }
}

void Lowerer::lower_occurs(Scope& s, const Atom& a) {
  const std::vector<Expr>& x = a.args;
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
}

void Lowerer::lower_episode(Scope& s, const Atom& a, BuiltinId id) {
  const std::vector<Expr>& x = a.args;
  std::string e = stored_alias("e");
  s.from.push_back("episodes AS " + e);
  bind(s, x[0], e + ".episode", Type::kEpisode);
  if (id == BuiltinId::kEpisodeName) bind(s, x[1], e + ".name", Type::kString);
}

// An episode runs from its log header's wall-clock start to its last event (schema.md: duration_ns is
// the largest event time), both ends included, so its first and last events are "running".
namespace {
std::string wall_end(const std::string& episodes_row) {
  return "(" + episodes_row + ".wall_start_ns + " + episodes_row + ".duration_ns)";
}
}  // namespace

std::string Lowerer::episode_row(Scope& s, const Atom& a) {
  // RunningAt(w), WallClock(t, w) name one episode: its row is read once.
  const std::string key = "episodes:" + episode_var_of(a);
  for (const Scope* scope = &s; scope; scope = scope->outer) {
    auto row = scope->rows.find(key);
    if (row != scope->rows.end()) return row->second;
  }
  std::string e = stored_alias("e");
  s.from.push_back("episodes AS " + e);
  bind_episode(s, a, e + ".episode");
  s.rows[key] = e;
  return e;
}

void Lowerer::lower_episode_wall_time(Scope& s, const Atom& a, BuiltinId id) {
  const std::vector<Expr>& x = a.args;
  std::string e = stored_alias("e");
  s.from.push_back("episodes AS " + e);
  bind(s, x[0], e + ".episode", Type::kEpisode);
  bind(s, x[1], id == BuiltinId::kEpisodeStart ? e + ".wall_start_ns" : wall_end(e), Type::kWallTime);
}

void Lowerer::lower_wall_clock(Scope& s, const Atom& a) {
  const std::vector<Expr>& x = a.args;
  // The episode's row: one key lookup when the episode is known, else every episode (w given: the time
  // w is in each of them, before its start a negative one).
  const std::string e = episode_row(s, a);
  const bool t_known = x[0].kind != ExprKind::kAnon && (x[0].kind != ExprKind::kVar || s.lookup(x[0].name));
  if (t_known) {
    bind(s, x[1], "(" + e + ".wall_start_ns + " + time_of(s, x[0]) + ")", Type::kWallTime);
  } else {
    Type tw = Type::kUnknown;
    std::string w = expr_sql(s, x[1], Type::kWallTime, &tw);
    w = numeric(w, tw);
    bind(s, x[0], "(" + w + " - " + e + ".wall_start_ns)", Type::kTime);
  }
}

void Lowerer::lower_running_at(Scope& s, const Atom& a) {
  Type tw = Type::kUnknown;
  std::string w = expr_sql(s, a.args[0], Type::kWallTime, &tw);
  w = numeric(w, tw);
  const std::string e = episode_row(s, a);
  s.where.push_back(e + ".wall_start_ns <= " + w);
  s.where.push_back(w + " <= " + wall_end(e));
}

void Lowerer::lower_distance(Scope& s, const Atom& a, BuiltinId id) {
  const std::vector<Expr>& x = a.args;
  Type tp, tq;
  std::string p = expr_sql(s, x[0], Type::kTerm, &tp);
  std::string q = expr_sql(s, x[1], Type::kTerm, &tq);
  std::string d = d_.pose_function(PoseFunction::kDistance, p, q);
  if (id == BuiltinId::kWithin) {
    Type tr;
    std::string r = numeric(expr_sql(s, x[2], Type::kNumber, &tr), tr);
    s.where.push_back(d + " <= " + r);
  } else {
    s.where.push_back(d + " IS NOT NULL");
    bind(s, x[2], d, Type::kNumber);
  }
}

void Lowerer::lower_pose_component(Scope& s, const Atom& a, BuiltinId id) {
  const std::vector<Expr>& x = a.args;
  PoseFunction f = id == BuiltinId::kPositionX   ? PoseFunction::kPositionX
                   : id == BuiltinId::kPositionY ? PoseFunction::kPositionY
                   : id == BuiltinId::kPositionZ ? PoseFunction::kPositionZ
                                                 : PoseFunction::kYaw;
  Type tp;
  std::string p = expr_sql(s, x[0], Type::kTerm, &tp);
  std::string v = d_.pose_function(f, p, "");
  s.where.push_back(v + " IS NOT NULL");
  bind(s, x[1], v, Type::kNumber);
}

}  // namespace cramq::datalog
