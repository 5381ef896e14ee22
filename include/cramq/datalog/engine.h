// QueryEngine: Datalog over an episodes database (docs/query-language.md).
//
// The engine compiles a Datalog program (rules, inline facts, at most one query) to one SQL statement
// (plus, for recursion SQLite's recursive CTE cannot express, an iteration over temp tables) and runs
// it on a database opened by store::Database (the one door to a database file: it checked that the file
// is a cramq database of this schema version). Used by `cramq query`, `cramq check` and `cramq repl`.
//
// Contracts:
// - Nothing here throws, prints or exits. Errors come back as a non-ok Status; compile errors also
//   come back as a structured list of Diagnostic (every error found in one run, not just the first),
//   and the Status message is the concatenation of their `rendered` text.
// - A QueryEngine uses one store::Database's connection, borrowed or owned (see open()); it is not
//   thread-safe (use one engine per thread). Open the database read-only: the engine adds
//   SQLITE_DBCONFIG_DEFENSIVE and an authorizer that allows reads and writes only to the `temp` schema,
//   and removes the authorizer when it is destroyed.
// - On a PostgreSQL database (store::Backend::kPostgres) the same programs give the same answers:
//   the SQL is PostgreSQL's dialect, a run reads in one REPEATABLE READ READ ONLY transaction with
//   --timeout as statement_timeout (docs/postgresql.md, "Queries"); explanations (provenance.h) are
//   NotSupported there.
// - Rules loaded with load_rules()/load_file() and the library rules stay for the engine's lifetime;
//   each run() sees them plus the program it is given.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cramq/core/status.h"
#include "cramq/store/database.h"

namespace cramq::datalog {

struct ParsedRules;  // src/datalog/compiler.h: opaque outside the library

// One compiler message. line and col are 1-based; col counts bytes. `length` is the span's width
// in bytes (>= 1), used for the caret line.
struct Diagnostic {
  enum class Severity { kError, kWarning, kNote };
  Severity severity = Severity::kError;
  std::string file;  // the source name given to run(), or the rule file's path
  int line = 0;
  int col = 0;
  int length = 1;
  std::string code;                // stable code, e.g. "E003" (docs/query-language.md lists them)
  std::string message;             // one line, no location prefix
  std::vector<std::string> notes;  // "did you mean `TaskGoal`?", the cycle of a stratification error
  // `file:line:col: error[E003]: message`, the source line, a caret under the span, then the notes.
  std::string rendered;
};

// What an answer value is; decides how it is rendered.
enum class ValueKind {
  kNull,      // no value (e.g. a task that never ended has no TaskEnd)
  kEpisode,   // an episode id; text = the episode's name
  kTerm,      // a terms.term id (or a term only in the program); text = the paper's notation
  kTime,      // int64 ns since the episode start; text = format_time (`12.345s`)
  kNumber,    // the result of arithmetic or an aggregate; text = the number
  kTask,      // tasks.task; text = `Task#<id>`
  kFailure,   // failures.failure; text = `Failure#<id>`
  kPose,      // a pose sample (poses.pose) or a pose term; text = `Pose(x, y, z, qw, qx, qy, qz)`
  kString,    // a text value that is not a term (EpisodeName); text = the text itself
  kWallTime,  // int64 ns since the Unix epoch (WallClock, EpisodeStart, ...); text = ISO 8601 in UTC
              // (format_wall_time: `2026-12-17T14:03:07.25Z`)
};

struct Value {
  ValueKind kind = ValueKind::kNull;
  std::string text;     // rendered in the paper's notation
  std::int64_t id = 0;  // the raw integer: term id, task id, time in ns, episode id, ...
  double number = 0.0;  // kNumber (also set for kTime and kWallTime, in ns)
};

// One episode's evaluation of a query (RunOptions::per_episode).
struct EpisodeRun {
  std::int64_t episode = 0;   // episodes.episode
  double seconds = 0.0;       // running the query with this episode bound and reading its rows
  std::int64_t vm_steps = 0;  // SQLite's VM steps of that evaluation (0 on PostgreSQL)
  std::size_t rows = 0;       // answers of this episode
};

struct QueryResult {
  // The first column is always "episode" (every answer row names its episode); then the query's
  // variables in order of first appearance, or the printed predicate's columns.
  std::vector<std::string> columns;
  // Sorted by the rendered text, column by column (numbers and times by value). With
  // RunOptions::limit, the first `limit` answers SQLite produced, sorted: the run stops there, so they
  // are not necessarily the first rows of the unlimited answer's order, but the same database and
  // program give the same rows.
  std::vector<std::vector<Value>> rows;
  bool truncated = false;  // true when RunOptions::limit cut rows off
  std::vector<Diagnostic> warnings;
  // SQLite virtual-machine steps of the run's statements (the query and any iteration driver): a
  // measure of the work done that, unlike time, the machine's load does not change.
  std::int64_t vm_steps = 0;
  // RunOptions::per_episode: one entry per episode of the database, by episodes.episode; empty when
  // evaluated_whole.
  std::vector<EpisodeRun> episode_runs;
  // RunOptions::per_episode, but the database's planner could not narrow the query to one episode
  // (an evaluation on no episode did the work of all of them), so it was evaluated once over all
  // episodes, as without per_episode, instead of once per episode at the cost of all of them each.
  bool evaluated_whole = false;
  // RunOptions::per_episode: the seconds of what the episodes' evaluations share and run once, before
  // them: compiling, the temp tables and the iteration driver of the recursion that SQL's recursive
  // CTE cannot express. With the episodes' seconds this is the whole run.
  double shared_seconds = 0.0;
};

// A predicate visible to a program: built-in, from the library, from load_rules(), or from the
// program itself.
struct PredicateInfo {
  std::string name;
  int arity = 0;
  bool builtin = false;
  std::string doc;   // one line: the built-in's description, or the `%` comment above the first rule
  std::string file;  // where it is defined (empty for built-ins)
  int line = 0;
};

struct FactsFile {
  std::string predicate;  // the relation name, Capitalized
  std::string
      path;  // CSV, one row per fact; fields parse as Datalog constants (atoms, numbers, strings, terms)
};

// The settings of the engine's SQLite connection (bench/race gives its hand-written SQL the same).
// A 64 MB page cache, so that the queries of one engine (`cramq repl`, `cramq check`) re-read
// nothing from the file (SQLite's default, 2 MB, holds a fraction of what the race's questions
// touch). The file is read, not mapped: on the virtual machines cramq runs on, a fault on a mapped
// page costs several times a read of a page the kernel has cached, and lookups scattered over the
// file (a pose per sample) fault on a page each.
inline constexpr const char* kReadConnectionSettings = "PRAGMA mmap_size = 0; PRAGMA cache_size = -65536";

// A run's default memory ceiling (EngineOptions::memory_limit_bytes): far above what the paper's
// queries need on thousands of episodes (tens of MB), low enough that a program that never ends
// (`N(0). N(x) :- N(y), x = y + 1.`) stops within seconds instead of filling the machine.
inline constexpr std::int64_t kDefaultMemoryLimit = std::int64_t{1} << 30;

struct EngineOptions {
  // Directories added to the library path, in order, before the standard library: `include "name"`
  // searches them, then the standard library, and every *.dl in them is loaded at open. The standard
  // library is `PREFIX/share/cramq/lib` beside an installed binary, else `lib/` of the source tree this
  // cramq was built from, else the configured `${prefix}/share/cramq/lib`.
  std::vector<std::string> library_dirs;
  // false: the standard library's rules are not loaded (an include can still name its files).
  bool load_library = true;
  std::vector<FactsFile> facts;  // user relations loaded from CSV
  double timeout_seconds = 0.0;  // per run(); 0 = no limit. Exceeding it is StatusCode::kTimeout.
  // The memory ceiling of a run (run(), explain()), in bytes; 0 = none. It bounds SQLite's heap
  // (sqlite3_hard_heap_limit64, a process-wide setting: the engine sets it for the run and restores
  // the one before) and, together with it, the answers the engine holds. Reaching it stops the run
  // with StatusCode::kResourceExhausted.
  std::int64_t memory_limit_bytes = kDefaultMemoryLimit;
  // Answers name a task by its path (tasks.path: `set-table/transport#2/fetch`), the same on every
  // import; true: by its row id (`Task#N`, `cramq query --ids`), which a re-import changes.
  bool task_ids = false;
};

struct RunOptions {
  // Print this predicate (all its rows) instead of the program's query. The program may then
  // contain no query.
  std::optional<std::string> predicate;
  std::size_t limit = 0;  // 0 = all rows
  // Warn (W002, in QueryResult::warnings) about each constant of the program that no episode holds.
  bool warn_unknown = true;
  // Evaluate the query once per episode of the database and time each evaluation
  // (QueryResult::episode_runs): one statement, prepared once, filters the answers on their episode
  // column with the episode as a parameter, which SQLite and PostgreSQL push down into the rules'
  // SQL, so that each evaluation reads that episode's rows. The answers are the same as without it;
  // `limit` counts the answers of all episodes together. A query the planner cannot narrow so is
  // evaluated once (QueryResult::evaluated_whole).
  bool per_episode = false;
  // per_episode: the most SQLite VM steps an evaluation on no episode may take for the query to count
  // as narrowed to one episode. Narrowed queries take a few hundred (index seeks); one that is not
  // computes every episode's answers first.
  std::int64_t max_dry_run_work = 10000;
};

class QueryEngine {
 public:
  // An engine over `db`, which must outlive it (`cramq check` reads the same connection beside it).
  // Library rule files or --facts files with errors fail the open (InvalidArgument, NotFound).
  static Result<std::unique_ptr<QueryEngine>> open(store::Database& db, const EngineOptions& options);
  // The same, owning `db` (closed with the engine).
  static Result<std::unique_ptr<QueryEngine>> open(std::unique_ptr<store::Database> db,
                                                   const EngineOptions& options);
  ~QueryEngine();
  QueryEngine(const QueryEngine&) = delete;
  QueryEngine& operator=(const QueryEngine&) = delete;

  // Compiles and runs `program`; `source_name` names it in diagnostics (e.g. "<query>" or a path).
  // Compile errors: InvalidArgument, with every diagnostic in `diagnostics` if given.
  Result<QueryResult> run(std::string_view program, std::string_view source_name, const RunOptions& options,
                          std::vector<Diagnostic>* diagnostics = nullptr);

  // The SQL that run() would execute (the iteration driver's statements first, one per line group),
  // with `?N` placeholders and, after it, the bound parameter values as an SQL comment.
  Result<std::string> compile_sql(std::string_view program, std::string_view source_name,
                                  const RunOptions& options, std::vector<Diagnostic>* diagnostics = nullptr);
  // SQLite's EXPLAIN QUERY PLAN, one line per plan node, indented by depth: of the final statement,
  // and, when the program needs the iteration driver, first of each of its statements (under a
  // `-- step N, statement M: ...` header; the query then under `-- query`).
  Result<std::string> explain(std::string_view program, std::string_view source_name,
                              const RunOptions& options, std::vector<Diagnostic>* diagnostics = nullptr);
  // The text output of one compiler pass (see pass_names()).
  Result<std::string> dump_after(std::string_view pass, std::string_view program,
                                 std::string_view source_name, const RunOptions& options,
                                 std::vector<Diagnostic>* diagnostics = nullptr);
  // The pipeline's passes in order: "lex", "parse", "resolve", "check", "lower".
  static std::vector<std::string> pass_names();

  // Only checks `program` (with the loaded rules); returns every diagnostic (empty = fine).
  std::vector<Diagnostic> check(std::string_view program, std::string_view source_name);

  // Adds rules and facts for the engine's lifetime (the repl's `load`, `cramq check -f rules.dl`).
  // The text must not contain a query. Nothing is added if it has errors.
  Status load_rules(std::string_view text, std::string_view source_name,
                    std::vector<Diagnostic>* diagnostics = nullptr);
  Status load_file(const std::string& path, std::vector<Diagnostic>* diagnostics = nullptr);

  // The rule texts every run() sees besides its program, in load order (the library's files, then
  // load_rules() and load_file()), and the directories `include` searches. explain() (provenance.h)
  // compiles them again to read the rules it explains.
  struct RuleText {
    std::string name;
    std::string text;
    bool library = false;
  };
  std::vector<RuleText> rule_texts() const;
  std::vector<std::string> include_dirs() const;
  // The same rules as run() uses them, parsed once (shared; valid until rules are loaded), so that
  // explain() need not parse them again.
  std::shared_ptr<const ParsedRules> parsed_rules() const;

  // Every predicate visible to `program` (built-ins, library, loaded rules, the program's own),
  // sorted by name. `cramq check` runs those whose name ends in "Error".
  Result<std::vector<PredicateInfo>> predicates(std::string_view program = {},
                                                std::string_view source_name = {});

 private:
  struct Impl;
  explicit QueryEngine(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Renders diagnostics (their `rendered` text) one after the other.
std::string render_diagnostics(const std::vector<Diagnostic>& diagnostics);

}  // namespace cramq::datalog
