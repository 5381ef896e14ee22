// The built-in predicates: design.md's table with the paper's names and arities, plus the documented
// extras (names, episodes, poses). How each is computed lives in lower_builtins.cpp.
#include <memory>

#include "program.h"

namespace cramq::datalog {

const char* type_name(Type t) {
  switch (t) {
    case Type::kUnknown:
      return "unknown";
    case Type::kTerm:
      return "term";
    case Type::kTime:
      return "time";
    case Type::kWallTime:
      return "wall-clock time";
    case Type::kNumber:
      return "number";
    case Type::kTask:
      return "task";
    case Type::kFailure:
      return "failure";
    case Type::kEpisode:
      return "episode";
    case Type::kString:
      return "string";
  }
  return "unknown";
}

Type arith_type(char op, Type a, Type b) {
  const bool wall_a = a == Type::kWallTime, wall_b = b == Type::kWallTime;
  if (wall_a || wall_b) {
    if (op == '+' && wall_a != wall_b) return Type::kWallTime;
    if (op == '-' && wall_a) return wall_b ? Type::kTime : Type::kWallTime;
    return Type::kUnknown;
  }
  if (op == '+' || op == '-') return (a == Type::kTime || b == Type::kTime) ? Type::kTime : Type::kNumber;
  return ((a == Type::kTime) != (b == Type::kTime)) ? Type::kTime : Type::kNumber;
}

Type fact_column_type(const std::vector<const Expr*>& values) {
  if (values.empty()) return Type::kTerm;
  bool strings = true, numbers = true, times = false, wall_times = true;
  for (const Expr* e : values) {
    strings = strings && e->kind == ExprKind::kString;
    wall_times = wall_times && e->kind == ExprKind::kWallTime;
    numbers =
        numbers && (e->kind == ExprKind::kInt || e->kind == ExprKind::kFloat || e->kind == ExprKind::kTime);
    times = times || e->kind == ExprKind::kTime;
  }
  if (strings) return Type::kString;
  if (wall_times) return Type::kWallTime;
  if (numbers) return times ? Type::kTime : Type::kNumber;
  return Type::kTerm;
}

const std::vector<BuiltinInfo>& builtins() {
  using T = Type;
  static const std::vector<BuiltinInfo> kBuiltins = {
      {BuiltinId::kTask, "Task", {T::kTask}, {false}, true, "Task(task)", "task is a node of the task tree"},
      {BuiltinId::kTaskGoal,
       "TaskGoal",
       {T::kTask, T::kTerm},
       {false, false},
       true,
       "TaskGoal(task, goal)",
       "the task's goal term, e.g. Achieve(ObjectInHand(obj))"},
      {BuiltinId::kTaskName,
       "TaskName",
       {T::kTask, T::kTerm},
       {false, false},
       true,
       "TaskName(task, name)",
       "the name of the task's routine (an atom)"},
      {BuiltinId::kTaskPath,
       "TaskPath",
       {T::kTask, T::kString},
       {false, false},
       true,
       "TaskPath(task, path)",
       "the task's names from its top-level task, e.g. \"set-table/transport#2/fetch\" (a string)"},
      {BuiltinId::kTaskStart,
       "TaskStart",
       {T::kTask, T::kTime},
       {false, false},
       true,
       "TaskStart(task, t)",
       "when the task started"},
      {BuiltinId::kTaskEnd,
       "TaskEnd",
       {T::kTask, T::kTime},
       {false, false},
       true,
       "TaskEnd(task, t)",
       "when the task ended (no row for a task that never ended)"},
      {BuiltinId::kTaskOutcome,
       "TaskOutcome",
       {T::kTask, T::kTerm},
       {false, false},
       true,
       "TaskOutcome(task, status)",
       "the final status: Done, Failed or Evaporated"},
      {BuiltinId::kTaskResult,
       "TaskResult",
       {T::kTask, T::kTerm},
       {false, false},
       true,
       "TaskResult(task, result)",
       "the value the task returned"},
      {BuiltinId::kSubtask,
       "Subtask",
       {T::kTask, T::kTask},
       {false, false},
       true,
       "Subtask(task, subtask)",
       "subtask is a direct subtask of task"},
      {BuiltinId::kSubtaskPlus,
       "Subtask+",
       {T::kTask, T::kTask},
       {false, false},
       true,
       "Subtask+(task, subtask)",
       "subtask is a transitive subtask of task (the closure table)"},
      {BuiltinId::kTopLevel,
       "TopLevel",
       {T::kTask},
       {false},
       true,
       "TopLevel(task)",
       "a task that is no other task's subtask"},
      {BuiltinId::kTaskFailureDescription,
       "TaskFailureDescription",
       {T::kTask, T::kFailure},
       {false, false},
       true,
       "TaskFailureDescription(task, error)",
       "a failure the task raised"},
      {BuiltinId::kFailureClass,
       "FailureClass",
       {T::kFailure, T::kTerm},
       {false, false},
       true,
       "FailureClass(error, class)",
       "the failure's class, e.g. ObjectNotFound"},
      {BuiltinId::kFailureAttribute,
       "FailureAttribute",
       {T::kFailure, T::kTerm, T::kTerm},
       {false, false, false},
       true,
       "FailureAttribute(error, name, value)",
       "a slot of the failure object"},
      {BuiltinId::kFluentValueAt,
       "FluentValueAt",
       {T::kTerm, T::kTerm, T::kTime},
       {false, false, true},
       true,
       "FluentValueAt(fluent, value, t)",
       "the value of the named fluent at time t"},
      {BuiltinId::kDesignatorEqual,
       "DesignatorEqual",
       {T::kTerm, T::kTerm},
       {false, false},
       true,
       "DesignatorEqual(d1, d2)",
       "d1 and d2 were equated (same chain)"},
      {BuiltinId::kDesignatorValueAt,
       "DesignatorValueAt",
       {T::kTerm, T::kTerm, T::kTime},
       {false, false, true},
       true,
       "DesignatorValueAt(desig, value, t)",
       "what the designator resolved to at t"},
      {BuiltinId::kDesignatorPropertyAt,
       "DesignatorPropertyAt",
       {T::kTerm, T::kTerm, T::kTime},
       {false, false, true},
       true,
       "DesignatorPropertyAt(desig, prop, t)",
       "prop is part of the newest description in desig's equate chain at t (desig may also be an object "
       "atom: some designator that resolved to it at t)"},
      {BuiltinId::kHolds,
       "Holds",
       {T::kTerm, T::kTime},
       {false, true},
       true,
       "Holds(occ, t)",
       "occasion occ held at t; also Holds(occ, During(t1, t2)) and Holds(occ, Throughout(t1, t2))"},
      {BuiltinId::kOccurs,
       "Occurs",
       {T::kTerm, T::kTime},
       {false, false},
       true,
       "Occurs(event, t)",
       "an event happened at t"},
      {BuiltinId::kEpisode,
       "Episode",
       {T::kEpisode},
       {false},
       false,
       "Episode(e)",
       "e is an episode of the database"},
      {BuiltinId::kEpisodeName,
       "EpisodeName",
       {T::kEpisode, T::kString},
       {false, false},
       false,
       "EpisodeName(e, name)",
       "the episode's name (a string)"},
      {BuiltinId::kEpisodeStart,
       "EpisodeStart",
       {T::kEpisode, T::kWallTime},
       {false, false},
       false,
       "EpisodeStart(e, w)",
       "the wall-clock time the episode started (its log header's)"},
      {BuiltinId::kEpisodeEnd,
       "EpisodeEnd",
       {T::kEpisode, T::kWallTime},
       {false, false},
       false,
       "EpisodeEnd(e, w)",
       "the wall-clock time of the episode's last event"},
      {BuiltinId::kWallClock,
       "WallClock",
       {T::kTime, T::kWallTime},
       {false, false},
       true,
       "WallClock(t, w)",
       "w is the wall-clock time of the episode's time t (either one bound gives the other)",
       {0, 1}},
      {BuiltinId::kRunningAt,
       "RunningAt",
       {T::kWallTime},
       {true},
       true,
       "RunningAt(w)",
       "the episode was running at wall-clock time w (from its start to its last event)"},
      {BuiltinId::kDistance,
       "Distance",
       {T::kTerm, T::kTerm, T::kNumber},
       {true, true, false},
       false,
       "Distance(p, q, d)",
       "d is the distance in metres between the positions of poses p and q"},
      {BuiltinId::kPositionX,
       "PositionX",
       {T::kTerm, T::kNumber},
       {true, false},
       false,
       "PositionX(p, x)",
       "x coordinate of pose p"},
      {BuiltinId::kPositionY,
       "PositionY",
       {T::kTerm, T::kNumber},
       {true, false},
       false,
       "PositionY(p, y)",
       "y coordinate of pose p"},
      {BuiltinId::kPositionZ,
       "PositionZ",
       {T::kTerm, T::kNumber},
       {true, false},
       false,
       "PositionZ(p, z)",
       "z coordinate of pose p"},
      {BuiltinId::kYaw,
       "Yaw",
       {T::kTerm, T::kNumber},
       {true, false},
       false,
       "Yaw(p, a)",
       "rotation of pose p about z, in radians (-pi, pi]"},
      {BuiltinId::kWithin,
       "Within",
       {T::kTerm, T::kTerm, T::kNumber},
       {true, true, true},
       false,
       "Within(p, q, r)",
       "pose p is within r metres of pose q"},
  };
  return kBuiltins;
}

const BuiltinInfo* find_builtin(const std::string& name, bool closure, std::size_t arity) {
  std::string full = closure ? name + "+" : name;
  for (const BuiltinInfo& b : builtins())
    if (b.name == full && b.columns.size() == arity) return &b;
  return nullptr;
}

std::vector<std::string> builtin_names() {
  std::vector<std::string> names;
  for (const BuiltinInfo& b : builtins()) names.push_back(b.name);
  return names;
}

bool is_compound(const Expr& e, const char* functor, std::size_t arity) {
  return e.kind == ExprKind::kCompound && e.name == functor && e.args.size() == arity;
}

const Expr& unwrap_achieve(const Expr& e) {
  const Expr* o = &e;
  while (is_compound(*o, "Achieve", 1)) o = &o->args[0];
  return *o;
}

}  // namespace cramq::datalog
