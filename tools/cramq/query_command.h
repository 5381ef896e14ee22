// `cramq query DB|LOG... (-e QUERY | -f FILE.dl) [--format table|csv|json|jsonl] [--limit N]
// [--timeout S] [--memory-limit MIB] [--sql] [--explain] [--dump-after PASS] [--facts Name=file.csv]
// [-L libdir] [--why [PATTERN]] [--why-depth N]`:
// runs a Datalog program (docs/query-language.md) on a database, or on logs imported into a
// temporary database first.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "command.h"
#include "conventions.h"

namespace cramq::cli {

struct QueryOptions {
  std::vector<std::string> inputs;  // one database, or log files / directories; empty: episodes.db
  std::string expression;           // -e
  std::string file;                 // -f
  std::string db;                   // -d: the database (with logs as inputs: an error, as two databases)
  RecordOutput records;             // --format table|csv|json|jsonl (default: -o's extension, else table)
  std::size_t limit = 0;            // 0 = every row
  double timeout_seconds = 0.0;
  std::int64_t memory_limit_mib = -1;  // -1: the engine's default ceiling; 0: none
  bool sql = false;
  bool explain = false;
  std::string dump_after;
  std::vector<std::string> facts;  // Name=file.csv
  std::vector<std::string> library_dirs;
  bool no_library = false;
  bool task_ids = false;         // --ids: tasks as Task#N row ids instead of their paths
  bool no_warn_unknown = false;  // --no-warn-unknown: no W002 for constants no episode holds
  std::string predicate;         // --print NAME: print a predicate's rows
  bool why = false;              // --why [PATTERN]: explain the answers (docs/query-language.md, "Why")
  std::string why_pattern;       // only the answers matching this atom; empty: all
  int why_depth = 4;             // --why-depth N: rules deep below each answer
  std::string map;               // --map: behaviour-tree goals and effects for .btlog/.btdb inputs
  Verbosity verbosity;           // -q: no warnings; -v: rows, time and SQLite VM steps on `err`
  bool colour_err = false;       // colour the diagnostics on `err`
  int precision = 3;             // --precision: decimals of pose positions in tables
  bool wide = false;             // --wide: tables not cut to the terminal's width
  bool time_text = false;        // --time-text: csv/json/jsonl add `<column>_text` (`12.345s`) after times
  std::size_t columns = 0;       // the terminal's width for tables; 0: unlimited (not a terminal)
};

// Answers on `out` in the chosen format; diagnostics and errors on `err`. Exit: 0 answered (also with
// no rows); 2 bad input (a query that does not compile, a missing file, an unknown option value);
// 3 the query timed out, reached the memory ceiling, or SQLite failed.
int run_query(const QueryOptions& options, std::ostream& out, std::ostream& err);

}  // namespace cramq::cli
