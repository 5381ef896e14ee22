// The resolved program: every predicate a compilation can see (built-ins, library, loaded rules, the
// program), with its clauses, column types and whether it is tied to an episode. Produced by the
// resolve pass, annotated by check, read by lower.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ast.h"

namespace cramq::datalog {

// The static type of a value position. Every value is one SQL integer or real, except kString
// (docs/query-language.md, "Values in SQL").
enum class Type {
  kUnknown,
  kTerm,      // terms.term id; pose samples are -poses.pose
  kTime,      // ns since the episode's start
  kWallTime,  // ns since the Unix epoch, UTC (an episode's wall_start_ns plus a time of it)
  kNumber,    // arithmetic and aggregates
  kTask,      // tasks.task
  kFailure,   // failures.failure
  kEpisode,   // episodes.episode (0: not tied to an episode)
  kString,    // SQL text
};
const char* type_name(Type t);
// The type of `a op b`: time ± time and time × number are times (a number when neither is a time); a
// wall-clock time ± a time is a wall-clock time and two wall-clock times differ by a time. kUnknown for
// arithmetic that means nothing: the sum of two wall-clock times, a time minus a wall-clock time, a
// wall-clock time multiplied or divided.
Type arith_type(char op, Type a, Type b);

// The type of a fact column (inline facts and --facts CSV) from the constants in it: all quoted
// strings make a string column (so that they can meet EpisodeName), all time literals a time column,
// all numbers a number column (numbers and times together: time), all wall-clock times a wall-time
// column; anything else is a term column.
// A value that is not a constant (a variable in a fact is an error elsewhere) counts as a term.
Type fact_column_type(const std::vector<const Expr*>& values);

enum class BuiltinId {
  kTask,
  kTaskGoal,
  kTaskName,
  kTaskPath,
  kTaskStart,
  kTaskEnd,
  kTaskOutcome,
  kTaskResult,
  kSubtask,
  kSubtaskPlus,
  kTopLevel,
  kTaskFailureDescription,
  kFailureClass,
  kFailureAttribute,
  kFluentValueAt,
  kDesignatorEqual,
  kDesignatorValueAt,
  kDesignatorPropertyAt,
  kHolds,
  kOccurs,
  kEpisode,
  kEpisodeName,
  kEpisodeStart,
  kEpisodeEnd,
  kWallClock,
  kRunningAt,
  kDistance,
  kPositionX,
  kPositionY,
  kPositionZ,
  kYaw,
  kWithin,
};

struct BuiltinInfo {
  BuiltinId id;
  std::string name;  // `Subtask+` for the closure
  std::vector<Type> columns;
  std::vector<bool> inputs;  // argument must be bound by other literals (a time, a pose)
  bool episodic = true;      // reads a trace table, so it shares the rule's episode
  std::string signature;     // `Holds(occ, t)`
  std::string doc;
  // Positions of which at least one must be bound by other literals, the others then computed from it
  // (WallClock(t, w) maps either way); empty for the rest.
  std::vector<std::size_t> one_of = {};
};

const std::vector<BuiltinInfo>& builtins();
const BuiltinInfo* find_builtin(const std::string& name, bool closure, std::size_t arity);
// Every built-in name (for did-you-mean), with `+` for closures.
std::vector<std::string> builtin_names();
bool is_compound(const Expr& e, const char* functor, std::size_t arity);
// `e` without its Achieve(...) wrappers: the built-ins read Holds(Achieve(s), t) as Holds(s, t).
const Expr& unwrap_achieve(const Expr& e);

struct PredicateDef {
  std::string name;  // without `+`
  int arity = 0;
  bool closure = false;  // `P+` of the binary predicate `P` (a synthesized linear recursion)
  const BuiltinInfo* builtin = nullptr;
  std::vector<const Clause*> clauses;   // rules and facts whose head is this predicate
  std::optional<std::string> csv_path;  // --facts
  std::vector<Type> csv_types;          // --facts: each column's type (fact_column_type of its values)
  std::vector<Type> types;
  bool episodic = false;
  std::string doc;
  Span span;  // the first definition
  std::vector<std::string> column_names;

  std::string key() const { return key_of(name, closure, arity); }
  std::string display() const { return (closure ? name + "+" : name) + "/" + std::to_string(arity); }
  static std::string key_of(const std::string& name, bool closure, std::size_t arity) {
    return name + (closure ? "+" : "") + "/" + std::to_string(arity);
  }
};

struct ResolvedProgram {
  std::vector<const Clause*> clauses;         // every clause, library first
  std::map<std::string, PredicateDef> preds;  // user predicates (and closures) by key()
  const Clause* query = nullptr;              // the one query, if any
  std::string query_pred;                     // key of the predicate printed as the answer
  std::vector<std::string> query_columns;
  std::unique_ptr<Clause> synthesized_query;         // owns the query rule made from `?- body.`
  std::vector<std::unique_ptr<Clause>> synthesized;  // closure rules, owned here
  // Per clause (rules and the query): the order its literals are evaluated in; the check pass writes
  // the first order it finds, the plan pass replaces it with the cheapest (plan.cpp).
  std::map<const Clause*, std::vector<std::size_t>> schedule;
  // Per clause the plan pass ordered: the estimated rows after each literal of `schedule`.
  std::map<const Clause*, std::vector<double>> estimated_rows;
  // Per clause: each variable's inferred type.
  std::map<const Clause*, std::map<std::string, Type>> var_types;

  PredicateDef* find(const std::string& key) {
    auto it = preds.find(key);
    return it == preds.end() ? nullptr : &it->second;
  }
};

// The name of the implicit episode variable of a rule body (cannot clash: not lexable).
inline constexpr const char* kImplicitEpisode = "$episode";
inline std::string episode_var_of(const Atom& a) {
  return a.episode ? *a.episode : kImplicitEpisode;
}

}  // namespace cramq::datalog
