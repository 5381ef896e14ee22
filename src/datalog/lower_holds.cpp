// How Holds(occ, time) reads the schema: task statuses, the pose stream, occasions. At a time, Holds is
// a seek on occasions (term, episode, t_begin) or on poses (episode, frame, t) for the latest sample.
#include <cstdint>

#include "lower_internal.h"

namespace cramq::datalog {

namespace {

// From this many intervals per occasion and episode on, Holds with the term known seeks the one
// interval that can hold; below it, reading the few intervals that began before t costs fewer VM
// steps than the seek's subquery (docs/performance.md, "Bounded output and interval lookups").
constexpr double kManyIntervals = 8;

}  // namespace

void Lowerer::lower_holds(Scope& s, const Atom& a, int variant) {
  const std::vector<Expr>& x = a.args;
  const TimeSpec ts = time_spec(s, x[1]);
  const Expr& occ = unwrap_achieve(x[0]);
  if (is_compound(occ, "TaskStatus", 2))
    lower_holds_task_status(s, a, occ, ts);
  else if (variant == 1)
    lower_holds_pose_stream(s, a, occ, ts);
  else
    lower_holds_occasion(s, a, occ, ts);
}

void Lowerer::lower_holds_task_status(Scope& s, const Atom& a, const Expr& occ, const TimeSpec& ts) {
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
  interval(s, ts, st + ".t_begin", st + ".t_end");
  defer_episode(s, a, {&task}, "(SELECT episode FROM tasks WHERE task = " + st + ".task)");
}

void Lowerer::lower_holds_pose_stream(Scope& s, const Atom& a, const Expr& occ, const TimeSpec& ts) {
  const Binding* ep = s.lookup(episode_var_of(a));
  // The pose stream of frame f: sample i holds during [t_i, t_{i+1}). With the episode and frame
  // known, the sample at t is one seek: the one holding t, or the latest starting at or before t.
  const Expr& frame = occ.args[0];
  bool frame_known = frame.kind != ExprKind::kAnon && (frame.kind != ExprKind::kVar || s.lookup(frame.name));
  std::string ps = stored_alias("ps");
  s.from.push_back("poses AS " + ps);
  std::string f;
  if (ep && frame_known) {
    Type tf;
    f = expr_sql(s, frame, Type::kTerm, &tf);
  }
  if (ep && frame_known && dialect().poses_seek_by_interval()) {
    s.where.push_back(ps + ".episode = " + ep->sql);
    s.where.push_back(ps + ".frame = " + f);
    switch (ts.kind) {
      case TimeSpec::kPoint:
        s.where.push_back(ps + ".t <= " + ts.t);
        s.where.push_back(ts.t + " < " + ps + ".t_end");
        break;
      case TimeSpec::kThroughout:
        s.where.push_back(ts.t1 + " <= " + ts.t2);
        s.where.push_back(ps + ".t <= " + ts.t1);
        s.where.push_back(ts.t1 + " < " + ps + ".t_end");
        s.where.push_back(range_end(ts) + " <= " + ps + ".t_end");
        break;
      case TimeSpec::kDuring:
        s.where.push_back(ts.t1 + " <= " + ts.t2);
        s.where.push_back(ps + ".t < " + range_end(ts));
        s.where.push_back(ts.t1 + " < " + ps + ".t_end");
        break;
    }
  } else if (ep && frame_known) {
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
                          " AND frame = " + f + " AND t <= " + ts.t1 + " ORDER BY t DESC LIMIT 1), " + ts.t1 +
                          ")");
        s.where.push_back(ps + ".t < " + range_end(ts));
        s.where.push_back(ts.t1 + " < " + ps + ".t_end");
        break;
    }
  } else {
    bind(s, frame, ps + ".frame", Type::kTerm);
    bind_episode(s, a, ps + ".episode");
    interval(s, ts, ps + ".t", ps + ".t_end");
  }
  bind(s, occ.args[1], "(-" + ps + ".pose)", Type::kTerm);
}

void Lowerer::lower_holds_occasion(Scope& s, const Atom& a, const Expr& occ, const TimeSpec& ts) {
  const Binding* ep = s.lookup(episode_var_of(a));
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
    // Unwrapped by two key seeks per row (the term's row, then its argument): a list of every
    // Achieve(s) term, probed per row, was made again for each row inside the correlated subquery and
    // grew with the corpus's goals (per-episode objects: thousands).
    const std::string terms = stored_value(v->sql) ? "terms" : terms_src_;
    const std::string term_args = stored_value(v->sql) ? "term_args" : term_args_src_;
    std::string tg = alias("tg");
    std::string ta = alias("ta");
    s.where.push_back(oc + ".term = COALESCE((SELECT " + ta + ".arg FROM " + terms + " AS " + tg + ", " +
                      term_args + " AS " + ta + " WHERE " + tg + ".term = " + v->sql + " AND " + tg +
                      ".functor = " + text_param("Achieve") + " AND " + tg + ".arity = 1 AND " + ta +
                      ".term = " + tg + ".term AND " + ta + ".pos = 0), " + v->sql + ")");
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
    interval(s, ts, oc + ".t_begin", oc + ".t_end");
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
