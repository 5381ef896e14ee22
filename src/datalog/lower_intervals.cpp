// The time conditions of the built-ins that hold over intervals (Holds, FluentValueAt,
// DesignatorValueAt, DesignatorPropertyAt): a time, During(t1, t2) and Throughout(t1, t2) against an
// interval [begin, end) (docs/query-language.md, "Occasions over a range").
#include "lower_internal.h"

namespace cramq::datalog {

bool reads_poses(const Expr& occ) {
  const Expr& o = unwrap_achieve(occ);
  return is_compound(o, "Loc", 2) && (o.args[1].kind == ExprKind::kVar || o.args[1].kind == ExprKind::kAnon);
}

std::string range_end(const TimeSpec& ts) {
  return "(CASE WHEN " + ts.t2 + " > " + ts.t1 + " THEN " + ts.t2 + " ELSE " + ts.t1 + " + 1 END)";
}

std::string Lowerer::time_of(Scope& s, const Expr& e) {
  Type t;
  std::string sql = expr_sql(s, e, Type::kTime, &t);
  return numeric(sql, t);
}

TimeSpec Lowerer::point(Scope& s, const Expr& e) {
  TimeSpec ts;
  ts.t = time_of(s, e);
  return ts;
}

TimeSpec Lowerer::time_spec(Scope& s, const Expr& when) {
  TimeSpec ts;
  if (is_compound(when, "During", 2) || is_compound(when, "Throughout", 2)) {
    ts.kind = when.name == "During" ? TimeSpec::kDuring : TimeSpec::kThroughout;
    ts.t1 = time_of(s, when.args[0]);
    ts.t2 = time_of(s, when.args[1]);
  } else {
    ts.t = time_of(s, when);
  }
  return ts;
}

void Lowerer::interval(Scope& s, const TimeSpec& ts, const std::string& begin, const std::string& end) {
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
}

}  // namespace cramq::datalog
