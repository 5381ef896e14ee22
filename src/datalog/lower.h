// Pass 5, lower: the checked program -> SQL. One statement with a CTE per predicate (WITH RECURSIVE
// for linear recursion of one predicate), or, when some recursion is mutual or non-linear, a script
// that materializes every predicate into temp tables in dependency order, with a semi-naive fixpoint
// loop for those components, and a final SELECT. Constants are bound parameters.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "diagnostics.h"
#include "program.h"
#include "sql_dialect.h"
#include "statistics_catalog.h"

namespace cramq::datalog {

struct SqlParam {
  enum class Kind { kInt, kReal, kText, kBlob };  // kBlob: `s` holds the bytes
  Kind kind = Kind::kInt;
  std::int64_t i = 0;
  double d = 0.0;
  std::string s;
  std::string to_string() const;
};

// Ground terms of the program -> ids. Implemented by the engine over the database's terms table;
// terms the database does not hold get program-only ids (>= kProgramTermBase).
class TermCatalog {
 public:
  virtual ~TermCatalog() = default;
  virtual std::int64_t id(const Expr& ground) = 0;
  // The term (its id, as id()) is stored in a relation: a fact or head argument, a CSV cell, the
  // operand of `=`. Only stored program-only terms can reach a pattern that takes them apart, so
  // only they need the program's terms visible in SQL; a program-only term used just to select
  // rows of the trace simply matches nothing there.
  virtual void mark_stored(const Expr& ground) = 0;
  // Some stored term is program-only: the SQL must see program terms beside the database's.
  virtual bool has_program_terms() const = 0;
  // The share (0..1) of `table`'s rows whose `column` holds term `id`, for columns of few values
  // (tasks.outcome), or a negative number when unknown. SQLite's planner knows only each column's mean.
  virtual double share(const std::string& /*table*/, const std::string& /*column*/, std::int64_t /*id*/) {
    return -1.0;
  }
};

inline constexpr std::int64_t kProgramTermBase = std::int64_t{1} << 60;
inline constexpr const char* kProgramTermsTable = "cramq_program_terms";
inline constexpr const char* kProgramTermArgsTable = "cramq_program_term_args";
inline constexpr const char* kAllTermsView = "cramq_all_terms";
inline constexpr const char* kAllTermArgsView = "cramq_all_term_args";

struct ScriptStep {
  bool loop = false;
  std::vector<std::string> statements;  // run once, or each round of a loop
  std::vector<std::size_t> counted;     // loop: statements whose changes decide another round
};

// For --explain: a rule's chosen literal order and, for each prefix of it, a statement counting the
// distinct bindings of the variables the prefix binds (at most kPrefixCountCap + 1 of them).
struct RulePrefixCounts {
  const Clause* clause = nullptr;
  std::vector<std::size_t> order;          // body indexes, in the order lowered
  std::vector<double> estimated;           // the plan pass's rows after each literal (may be empty)
  std::vector<std::string> count_queries;  // one per prefix; run after the script, with `params`
};
inline constexpr std::int64_t kPrefixCountCap = 1000000;

struct LoweredProgram {
  std::vector<ScriptStep> script;    // before the query (empty in single-statement mode)
  std::string query;                 // the final SELECT: ep, then the answer columns
  std::vector<std::string> cleanup;  // temp tables to drop afterwards
  std::vector<SqlParam> params;
  std::vector<Type> column_types;  // of the answer columns (after ep)
  std::vector<std::string> columns;
  bool episodic = false;
  std::vector<RulePrefixCounts> prefix_counts;  // filled when lower() is asked to count prefixes
};

// `statistics` (may be null: nothing known) chooses between access paths whose cost depends on the
// data (an occasion's intervals per episode).
// `count_prefixes`: also fill LoweredProgram::prefix_counts for every rule the query needs.
LoweredProgram lower(const ResolvedProgram& program, const SqlDialect& dialect, TermCatalog& catalog,
                     DiagnosticSink& sink, const StatisticsCatalog* statistics = nullptr,
                     bool count_prefixes = false);
// The script and the query, one statement a line group, then the parameters as an SQL comment, each
// named as the dialect writes it (`?1=...` / `$1=...`).
std::string dump_lowered(const LoweredProgram& lowered, const SqlDialect& dialect);

}  // namespace cramq::datalog
