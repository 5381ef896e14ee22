// Internals of the lower pass shared by lower.cpp (rules, predicates, recursion) and
// lower_builtins.cpp (how each built-in reads the schema).
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include "lower.h"

namespace cramq::datalog {

struct Binding {
  std::string sql;
  Type type = Type::kUnknown;
};

// One SELECT being built: its FROM items, WHERE conditions and the variables bound so far. A
// negated atom gets a child scope that becomes a correlated NOT EXISTS.
struct Scope {
  Scope* outer = nullptr;
  std::vector<std::string> from;
  std::vector<std::string> where;
  std::map<std::string, Binding> vars;
  // (episode variable, entity variable) pairs where the entity was read from a row that also bound
  // the episode: a table keyed by that entity needs no episode join.
  std::set<std::pair<std::string, std::string>> anchors;
  // Variables read from a designator column: they hold a designator, never an object atom.
  std::set<std::string> designators;
  struct Deferred {
    std::string episode_var;
    std::string lookup;                // SQL giving the episode from the entity
    std::vector<std::string> anchors;  // entity variables; any of them anchored makes the lookup redundant
  };
  std::vector<Deferred> deferred;
  // Rows joined for a variable bound elsewhere ("tk:super" -> the alias of the tasks row joined for
  // Task(super) after Subtask+(super, task)): later literals on that variable reuse the row.
  std::map<std::string, std::string> rows;
  // The join order: the tables of the first literal come first, in the order the planner picks; every
  // table after them (from index `free_tables` on) keeps the order the body was scheduled in
  // (CROSS JOIN). Only the first literal ranges over all episodes; the later ones are seeks within
  // its rows' episodes, and SQLite's estimates cannot see that (the same goal term, object atom or
  // occasion recurs in every episode), so left free it picks orders that grow with the corpus squared.
  std::size_t free_tables = static_cast<std::size_t>(-1);
  // Aliases of pattern tables that keep their place anyway: a pattern matched from a value an earlier
  // literal bound (Lowerer::match_compound).
  std::set<std::string> pinned_patterns;

  const Binding* lookup(const std::string& name) const {
    for (const Scope* s = this; s; s = s->outer) {
      auto it = s->vars.find(name);
      if (it != s->vars.end()) return &it->second;
    }
    return nullptr;
  }
  bool is_designator(const std::string& name) const {
    for (const Scope* s = this; s; s = s->outer)
      if (s->designators.count(name)) return true;
    return false;
  }
  bool anchored(const std::string& episode_var, const std::string& entity) const {
    for (const Scope* s = this; s; s = s->outer)
      if (s->anchors.count({episode_var, entity})) return true;
    return false;
  }
};

// A time condition of a built-in that holds over intervals (lower_intervals.cpp): a time t, or the
// range of During(t1, t2) / Throughout(t1, t2), each as SQL.
struct TimeSpec {
  enum Kind { kPoint, kDuring, kThroughout } kind = kPoint;
  std::string t, t1, t2;
};

// Loc(f, p) with p to be read: both occasions and pose samples can answer it.
bool reads_poses(const Expr& occ);
// The end (exclusive) of the range of During(t1, t2) and Throughout(t1, t2) (docs/query-language.md,
// "Occasions over a range"): [t1, t2) when t1 < t2; the instant t1 when t1 = t2, so that a task that took
// no time asks about the moment it ran; a reversed range (t2 < t1) holds nothing, a condition of its own.
std::string range_end(const TimeSpec& ts);

class Lowerer {
 public:
  Lowerer(const ResolvedProgram& p, const SqlDialect& d, TermCatalog& cat, DiagnosticSink& sink,
          const StatisticsCatalog* statistics)
      : p_(p), d_(d), cat_(cat), statistics_(statistics), sink_(sink) {}
  LoweredProgram run();
  void count_prefixes(bool on) { count_prefixes_ = on; }

  // --- used by the built-ins ---
  std::string alias(const char* prefix) { return prefix + std::to_string(++alias_); }
  // An alias for one of the database's own tables: its term columns hold the database's terms only.
  std::string stored_alias(const char* prefix);
  std::string param(const SqlParam& value);
  std::string int_param(std::int64_t v);
  std::string text_param(const std::string& v);
  std::string term_param(const Expr& ground) { return int_param(cat_.id(ground)); }
  std::string fval(const std::string& term_sql) const;
  // The text of a string term (NULL for any other term), to compare it with a string value.
  std::string string_of(const std::string& term_sql) const;
  const std::string& terms_table() const { return terms_src_; }
  const std::string& term_args_table() const { return term_args_src_; }
  // Matches pattern `e` against the value `sql` of column type `column`: binds a new variable,
  // compares a bound one or a constant, or matches a term pattern structurally.
  void bind(Scope& s, const Expr& e, const std::string& sql, Type column);
  // Matches a term pattern against a term column. Like bind, but when no variable of the pattern is
  // bound yet and the join order is pinned here, the matching terms are listed once per statement:
  // either they drive the next table (Holds(Loc(Robot, p), t): the Loc(Robot, _) terms, then their
  // occasions) or each row looks its term up among them in memory (the goal of a task from Subtask+).
  void bind_pattern_once(Scope& s, const Expr& e, const std::string& sql);
  // Matches occasion pattern `pattern` (no variable of it bound yet) against the occasion term `sql`
  // of a row of the known `episode`: among the pattern's terms that occur in that episode.
  void episode_pattern_terms(Scope& s, const Expr& pattern, const std::string& episode,
                             const std::string& sql);
  // Adds the matches of a pattern matched in `inner` to `s` as the subquery `p` (DISTINCT keeps SQLite
  // from flattening it into the join): `columns`, then a column per variable of the pattern, which `s`
  // reads from `p` from then on. `stored`: as match_compound's.
  void add_pattern_list(Scope& s, const Scope& inner, const std::string& p, std::string columns, bool stored);
  // `sql` (column `column` of `table`) equals the ground term `e`, with the term's share of the
  // table's rows passed to the planner when the database knows it (TermCatalog::share).
  // Returns that share (-1: not recorded).
  double bind_constant(Scope& s, const std::string& table, const std::string& column, const std::string& sql,
                       const Expr& e);
  static bool is_ground_term(const Expr& e) {
    return e.kind == ExprKind::kSymbol || (e.kind == ExprKind::kCompound && e.is_ground());
  }
  void bind_episode(Scope& s, const Atom& a, const std::string& sql);
  void anchor(Scope& s, const Atom& a, const Expr& entity);
  void defer_episode(Scope& s, const Atom& a, const std::vector<const Expr*>& entities,
                     const std::string& lookup);
  void flush_deferred(Scope& s);
  // A value expression (comparison side, arithmetic, head argument, built-in input) and its type.
  std::string expr_sql(Scope& s, const Expr& e, Type hint, Type* type);
  std::string numeric(const std::string& sql, Type t) const { return t == Type::kTerm ? fval(sql) : sql; }
  const SqlDialect& dialect() const { return d_; }

  void lower_builtin(Scope& s, const BuiltinInfo& b, const Atom& a, int variant);
  static int builtin_variants(const BuiltinInfo& b, const Atom& a);

 private:
  // --- one function per built-in (lower_builtins.cpp, lower_holds.cpp) ---
  // A task (failure) variable already read from a row of `tasks` (`failures`) reuses that row: the
  // paper's rules name the same task in several atoms, and each must not cost another join. The
  // alias of that row (its `prefix` and a number), or "".
  std::string reuse_row(Scope& s, const Expr& e, const char* prefix, const char* column);
  // The `tasks` row of a task literal (reused when there is one), with argument 1 matched against
  // `column_for_arg1` (none for Task/TopLevel; `not_null`: the column may be NULL); its alias.
  std::string tasks_row(Scope& s, const Atom& a, const char* column_for_arg1, Type t1, bool not_null);
  void lower_task_literal(Scope& s, const Atom& a, BuiltinId id);  // Task, TaskGoal, ..., TopLevel
  void lower_subtask(Scope& s, const Atom& a);
  void lower_subtask_plus(Scope& s, const Atom& a);
  void lower_task_failure_description(Scope& s, const Atom& a);
  void lower_failure_class(Scope& s, const Atom& a);
  void lower_failure_attribute(Scope& s, const Atom& a);
  void lower_fluent_value_at(Scope& s, const Atom& a);
  void lower_designator_equal(Scope& s, const Atom& a);
  void lower_designator_value_at(Scope& s, const Atom& a);
  void lower_designator_property_at(Scope& s, const Atom& a);
  void lower_occurs(Scope& s, const Atom& a);
  void lower_episode(Scope& s, const Atom& a, BuiltinId id);            // Episode, EpisodeName
  void lower_episode_wall_time(Scope& s, const Atom& a, BuiltinId id);  // EpisodeStart, EpisodeEnd
  // The `episodes` row of the atom's episode (the rule's, or `@e`'s), joined once per scope chain.
  std::string episode_row(Scope& s, const Atom& a);
  void lower_wall_clock(Scope& s, const Atom& a);
  void lower_running_at(Scope& s, const Atom& a);
  void lower_distance(Scope& s, const Atom& a, BuiltinId id);        // Distance, Within
  void lower_pose_component(Scope& s, const Atom& a, BuiltinId id);  // PositionX/Y/Z, Yaw
  void lower_holds(Scope& s, const Atom& a, int variant);
  void lower_holds_task_status(Scope& s, const Atom& a, const Expr& occ, const TimeSpec& ts);
  // variant 1 of Holds(Loc(f, p), t): the pose samples of frame f.
  void lower_holds_pose_stream(Scope& s, const Atom& a, const Expr& occ, const TimeSpec& ts);
  void lower_holds_occasion(Scope& s, const Atom& a, const Expr& occ, const TimeSpec& ts);
  // --- time conditions (lower_intervals.cpp) ---
  std::string time_of(Scope& s, const Expr& e);  // a time value as SQL (a term's number when a term)
  TimeSpec point(Scope& s, const Expr& e);
  TimeSpec time_spec(Scope& s, const Expr& when);  // a time, During(t1, t2) or Throughout(t1, t2)
  // The conditions that interval [begin, end) holds at `ts`.
  void interval(Scope& s, const TimeSpec& ts, const std::string& begin, const std::string& end);

  void equate(Scope& s, const Binding& b, const std::string& sql, Type column);
  // The FROM items and conditions that make `t` (a terms alias) a term matching compound `e`.
  // `stored`: the term is read from the database's tables (stored_value), so the database's terms
  // tables hold it.
  void match_compound(Scope& s, const Expr& e, const std::string& t, bool stored);
  // Whether `e` is or holds a value known in `s`: a bound term variable, or (unless `variables_only`)
  // a ground term.
  bool holds_known_value(const Scope& s, const Expr& e, bool variables_only) const;
  // Whether `var` occurs once in the clause being lowered (head and body).
  bool singleton(const std::string& var);
  // Whether SQL value `sql` is a column of one of the database's tables (an alias from stored_alias).
  bool stored_value(const std::string& sql) const;
  std::string const_sql(const Expr& e, Type column);
  void intern_constants(const Clause& c);
  void intern_expr(const Expr& e, bool term_position, bool stored);
  void lower_literal(Scope& s, const Clause& c, const Literal& l, std::size_t index, int mask);
  void lower_atom(Scope& s, const Atom& a, int variant, std::size_t literal_index);
  std::vector<std::string> rule_selects(const PredicateDef& def, const Clause& c, bool distinct);
  std::string rule_select(const PredicateDef& def, const Clause& c, int mask, bool distinct);
  // A statement counting the distinct bindings after the first `n` scheduled literals of `c`.
  std::string prefix_count(const Clause& c, std::size_t n);
  // One mask per combination of the alternative readings of the multi-variant built-ins among
  // `literals` (body indexes; bit i: literal i's second reading), as rule_select takes it.
  std::vector<int> variant_masks(const Clause& c, const std::vector<std::size_t>& literals) const;
  std::string relation(const std::string& key, std::size_t literal_index) const;
  std::string columns_list(const PredicateDef& def) const;
  std::string empty_select(const PredicateDef& def) const;
  // SELECT of the rows of `source` (a VALUES list when `values`, else a relation; episode 0 first, then
  // the columns), in every episode when `def` is tied to episodes: the facts of a predicate whose rules
  // use the trace hold in each episode.
  std::string every_episode(const PredicateDef& def, const std::string& source, bool values) const;
  bool references(const Clause& c, const std::set<std::string>& keys, int* count) const;
  bool inline_negation(Scope& s, const Atom& a);
  bool renames_a_distinct_relation(const Clause& c) const;
  std::string relation_asked_for(const PredicateDef& query) const;
  // `vars`: the variables of each scheduled literal, in schedule order.
  std::size_t existential_tail(const PredicateDef& def, const Clause& c,
                               const std::vector<std::size_t>& order,
                               const std::vector<std::set<std::string>>& vars) const;

  const ResolvedProgram& p_;
  const SqlDialect& d_;
  TermCatalog& cat_;
  const StatisticsCatalog* statistics_;  // null: nothing known about the data
  DiagnosticSink& sink_;
  int alias_ = 0;
  std::vector<SqlParam> params_;
  std::map<std::string, int> param_index_;
  std::string terms_src_ = "terms";
  std::string term_args_src_ = "term_args";
  std::set<std::string> stored_aliases_;
  std::set<std::string> rare_rows_;
  std::map<const Clause*, std::map<std::string, int>>
      occurrences_;  // singleton()'s counts  // tasks aliases bound to a rare constant (tasks_row)
  bool count_prefixes_ = false;
  std::map<std::string, std::string> rel_;  // predicate key -> CTE or temp table
  std::set<std::string> recursive_keys_;    // predicates in a recursive component (run() finds them)
  // Semi-naive: in the rule being lowered, which literal reads the delta table of its predicate.
  std::size_t delta_literal_ = static_cast<std::size_t>(-1);
  std::map<std::string, std::string> delta_rel_;
  const Clause* current_ = nullptr;
  // A join wider than the dialect allows (SQLite: 64 tables) is E071 at its rule, once per rule.
  void check_join_width(std::size_t tables);
  std::set<const Clause*> too_wide_;
};

}  // namespace cramq::datalog
