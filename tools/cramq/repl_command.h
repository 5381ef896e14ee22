// `cramq repl DB|LOG...`: an interactive Datalog session over one database (or logs imported into a
// temporary one), with readline line editing and history.
//
// The session logic (ReplSession) is separate from the terminal: it takes complete lines and writes to
// the streams it is given, so tests drive it in-process; run_repl adds readline (when standard input is
// a terminal) or plain line reading (when it is not).
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "cramq/datalog/engine.h"
#include "cramq/store/database.h"

namespace cramq::cli {

struct ReplOptions {
  std::vector<std::string> inputs;  // one database, or log files / directories of logs
  std::vector<std::string> facts;   // Name=file.csv, as for `cramq query --facts`
  std::vector<std::string> library_dirs;
  bool no_library = false;
  bool task_ids = false;  // --ids: tasks as Task#N row ids instead of their paths
  double timeout_seconds = 0.0;
  std::string history_file;  // empty: $CRAMQ_HISTORY, else ~/.cramq_history
  int precision = 3;         // --precision: decimals of pose positions in results
  std::size_t columns = 0;   // results cut to this width (the terminal's); 0: never cut
};

// One session: the engine, the rules loaded so far, the last query. Not thread-safe.
class ReplSession {
 public:
  static Result<std::unique_ptr<ReplSession>> open(const ReplOptions& options);

  // Feeds one line of input. Returns false when the session should end (`:quit`).
  // Lines accumulate until a statement ends with `.` (outside strings and comments); commands (`:name`)
  // are one line each and only accepted when no statement is pending.
  bool feed_line(const std::string& line, std::ostream& out, std::ostream& err);
  // True while a multi-line statement is incomplete (the prompt shows the continuation marker).
  bool pending() const { return !pending_.empty(); }
  // Discards an incomplete statement (Ctrl-C).
  void discard_pending() { pending_.clear(); }
  // The last complete statement, for the history.
  const std::string& last_statement() const { return last_statement_; }

  // Words that complete `prefix` (tab completion): predicates (with their `(`), built-ins, the
  // database's atoms, and `:commands` when `command` (the word starts the line after `:`). Sorted.
  std::vector<std::string> completions(const std::string& prefix, bool command) const;

  static constexpr const char* kPrompt = "cramq> ";
  static constexpr const char* kContinuation = "   ...> ";
  // A result prints at most this many rows, then `... N more (:all)`; `:all` prints the last one whole.
  static constexpr std::size_t kPageRows = 100;

 private:
  ReplSession() = default;
  void run_statement(const std::string& text, std::ostream& out, std::ostream& err);
  bool run_command(const std::string& line, std::ostream& out, std::ostream& err);
  void print_result(const datalog::QueryResult& result, std::size_t max_rows, std::ostream& out);
  void refresh_predicates();

  std::unique_ptr<store::Database> database_;  // before engine_: the engine borrows it
  std::unique_ptr<datalog::QueryEngine> engine_;
  std::string pending_;
  std::string last_statement_;
  std::string last_query_;
  std::optional<datalog::QueryResult> last_result_;  // for :why
  double last_ms_ = -1.0;
  std::size_t last_rows_ = 0;
  int precision_ = 3;
  std::size_t columns_ = 0;
  bool timing_ = false;                       // `:time on`: print the time after every query
  std::vector<std::string> predicate_words_;  // `Name(` of every predicate visible at open (and added since)
  std::vector<std::string> atom_words_;       // the database's atoms (terms of kind 1)
};

int run_repl(const ReplOptions& options, std::istream& in, std::ostream& out, std::ostream& err);

}  // namespace cramq::cli
