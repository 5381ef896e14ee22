#include "repl_command.h"

#include <readline/history.h>
#include <readline/readline.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <istream>
#include <sstream>

#include "answer_format.h"
#include "commands.h"
#include "conventions.h"
#include "cramq/datalog/provenance.h"
#include "cramq/store/inputs.h"
#include "cramq/store/rows.h"
#include "exit_codes.h"

namespace cramq::cli {

namespace {

constexpr const char* kHelp =
    "Type a query ending in `.` (it may span lines), e.g.\n"
    "  TaskGoal(t, Achieve(ObjectInHand(obj))), TaskOutcome(t, Done).\n"
    "or a rule `Head(x) :- Body(x).` to add it to the session.\n"
    "Commands:\n"
    "  :sql [QUERY.]     the SQL of QUERY (default: the last query)\n"
    "  :plan [QUERY.]    SQLite's query plan of QUERY (default: the last query)\n"
    "  :load FILE        load the rules of a .dl file into the session\n"
    "  :predicates [P]   every predicate with its arity and one line of documentation (names containing P)\n"
    "  :time [on|off]    how long the last query took; `on` prints it after every query\n"
    "  :why [N]          why the N-th row of the last result holds (default: every row), with its evidence\n"
    "  :all              every row of the last result (results print their first 100 rows)\n"
    "  :help             this text\n"
    "  :quit             leave (also Ctrl-D)\n"
    "Keys: Tab completes predicates, built-ins, the database's atoms and :commands; Up/Down the\n"
    "history; Ctrl-C drops the input (also an unfinished multi-line statement); Ctrl-D leaves.\n";

constexpr const char* kCommands[] = {":all",  ":help", ":load", ":plan", ":predicates",
                                     ":quit", ":sql",  ":time", ":why"};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

// Scans Datalog text outside strings and comments: whether its last significant character is `.`
// (the statement is complete) and whether it contains `:-` or `⇔` (it defines rules).
struct Scan {
  bool complete = false;
  bool has_rule = false;
  bool empty = true;
};
Scan scan(const std::string& text) {
  Scan result;
  char last = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '%' || (c == '/' && i + 1 < text.size() && text[i + 1] == '/')) {
      while (i < text.size() && text[i] != '\n') ++i;
      continue;
    }
    if (c == '"') {
      for (++i; i < text.size() && text[i] != '"'; ++i) {
        if (text[i] == '\\') ++i;
      }
      last = '"';
      result.empty = false;
      continue;
    }
    if (c == ':' && i + 1 < text.size() && text[i + 1] == '-') result.has_rule = true;
    if (text.compare(i, 3, "\xE2\x87\x94") == 0) result.has_rule = true;  // ⇔
    if (c != ' ' && c != '\t' && c != '\r' && c != '\n') {
      last = c;
      result.empty = false;
    }
  }
  result.complete = last == '.';
  return result;
}

void print_diagnostics(const Status& status, const std::vector<datalog::Diagnostic>& diagnostics,
                       std::ostream& err) {
  if (!diagnostics.empty()) {
    err << datalog::render_diagnostics(diagnostics);
  } else {
    err << status.message() << "\n";
  }
}

double elapsed_ms(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}

std::string format_ms(double ms) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(ms < 10 ? 2 : 1) << ms << " ms";
  return s.str();
}

}  // namespace

Result<std::unique_ptr<ReplSession>> ReplSession::open(const ReplOptions& options) {
  if (options.inputs.empty()) return Status::invalid_argument("give a database or log files");
  std::unique_ptr<ReplSession> session(new ReplSession());
  auto opened = store::open_inputs(options.inputs);
  if (!opened) return opened.status();
  session->database_ = std::move(opened->db);
  session->precision_ = options.precision;
  session->columns_ = options.columns;
  datalog::EngineOptions engine_options;
  engine_options.library_dirs = options.library_dirs;
  engine_options.load_library = !options.no_library;
  engine_options.timeout_seconds = options.timeout_seconds;
  engine_options.task_ids = options.task_ids;
  for (const std::string& spec : options.facts) {
    const auto eq = spec.find('=');
    if (eq == std::string::npos || eq == 0) {
      return Status::invalid_argument("--facts " + spec + ": expected Name=file.csv");
    }
    engine_options.facts.push_back({spec.substr(0, eq), spec.substr(eq + 1)});
  }
  Result<std::unique_ptr<datalog::QueryEngine>> engine =
      datalog::QueryEngine::open(*session->database_, engine_options);
  if (!engine) return engine.status();
  session->engine_ = std::move(*engine);
  session->refresh_predicates();
  // The atoms for tab completion, read once: a database's atoms do not change under a session.
  // A database that cannot be read here fails every query too; completion then offers no atoms.
  (void)store::for_each_row(*session->database_,
                            "SELECT DISTINCT functor FROM terms WHERE kind = 1 AND functor IS NOT NULL", {},
                            [&](const store::Row& r) {
                              session->atom_words_.push_back(r.text(0));
                              return Status::ok();
                            });
  return session;
}

bool ReplSession::feed_line(const std::string& line, std::ostream& out, std::ostream& err) {
  if (pending_.empty()) {
    const std::string t = trim(line);
    if (t.empty()) return true;
    if (t[0] == ':') {
      last_statement_ = t;
      return run_command(t, out, err);
    }
  }
  pending_ += line;
  pending_ += '\n';
  const Scan s = scan(pending_);
  if (s.empty) {
    pending_.clear();
    return true;
  }
  if (!s.complete) return true;
  std::string text = std::move(pending_);
  pending_.clear();
  last_statement_ = trim(text);
  run_statement(text, out, err);
  return true;
}

void ReplSession::run_statement(const std::string& text, std::ostream& out, std::ostream& err) {
  std::vector<datalog::Diagnostic> diagnostics;
  if (scan(text).has_rule) {
    Status status = engine_->load_rules(text, "<repl>", &diagnostics);
    if (!status) {
      print_diagnostics(status, diagnostics, err);
      return;
    }
    refresh_predicates();
    out << "ok: rules added to the session\n";
    return;
  }
  const auto start = std::chrono::steady_clock::now();
  Result<datalog::QueryResult> result = engine_->run(text, "<repl>", {}, &diagnostics);
  const double ms = elapsed_ms(start);
  if (!result) {
    print_diagnostics(result.status(), diagnostics, err);
    return;
  }
  last_query_ = text;
  last_result_ = *result;
  last_ms_ = ms;
  last_rows_ = result->rows.size();
  if (!result->warnings.empty()) err << datalog::render_diagnostics(result->warnings);
  print_result(*result, kPageRows, out);
  out << "(" << result->rows.size() << (result->rows.size() == 1 ? " row" : " rows");
  if (timing_) out << ", " << format_ms(ms);
  out << ")\n";
}

// The layout of `cramq query --format table`, the first `max_rows` rows.
void ReplSession::print_result(const datalog::QueryResult& result, std::size_t max_rows, std::ostream& out) {
  TableLayout layout;
  layout.precision = precision_;
  layout.columns = columns_;
  layout.max_rows = max_rows;
  print_answer_table(result, layout, out);
}

void ReplSession::refresh_predicates() {
  Result<std::vector<datalog::PredicateInfo>> predicates = engine_->predicates();
  if (!predicates) return;  // completion then offers what it had
  predicate_words_.clear();
  for (const datalog::PredicateInfo& p : *predicates) predicate_words_.push_back(p.name + "(");
  std::sort(predicate_words_.begin(), predicate_words_.end());
  predicate_words_.erase(std::unique(predicate_words_.begin(), predicate_words_.end()),
                         predicate_words_.end());
}

std::vector<std::string> ReplSession::completions(const std::string& prefix, bool command) const {
  std::vector<std::string> out;
  auto add = [&](const std::string& word) {
    if (word.compare(0, prefix.size(), prefix) == 0) out.push_back(word);
  };
  if (command) {
    for (const char* c : kCommands) add(c + 1);  // the word after `:`
  } else {
    for (const std::string& w : predicate_words_) add(w);
    for (const std::string& w : atom_words_) add(w);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

bool ReplSession::run_command(const std::string& line, std::ostream& out, std::ostream& err) {
  std::string name = line.substr(
      1, line.find_first_of(" \t") == std::string::npos ? std::string::npos : line.find_first_of(" \t") - 1);
  const std::string arg = trim(line.substr(1 + name.size()));
  std::vector<datalog::Diagnostic> diagnostics;
  if (name == "quit" || name == "q" || name == "exit") return false;
  if (name == "help" || name == "h" || name == "?") {
    out << kHelp;
    return true;
  }
  if (name == "all") {
    if (!last_result_) {
      err << ":all: no query yet\n";
      return true;
    }
    print_result(*last_result_, last_result_->rows.size(), out);
    out << "(" << last_result_->rows.size() << (last_result_->rows.size() == 1 ? " row" : " rows") << ")\n";
    return true;
  }
  if (name == "sql" || name == "plan") {
    const std::string program = arg.empty() ? last_query_ : arg;
    if (program.empty()) {
      err << ":" << name << ": no query yet; give one: :" << name << " TaskGoal(t, g).\n";
      return true;
    }
    Result<std::string> text = name == "sql" ? engine_->compile_sql(program, "<repl>", {}, &diagnostics)
                                             : engine_->explain(program, "<repl>", {}, &diagnostics);
    if (!text) {
      print_diagnostics(text.status(), diagnostics, err);
      return true;
    }
    out << *text;
    if (!text->empty() && text->back() != '\n') out << "\n";
    return true;
  }
  if (name == "load") {
    if (arg.empty()) {
      err << ":load: give a rule file, e.g. :load rules.dl\n";
      return true;
    }
    Status status = engine_->load_file(arg, &diagnostics);
    if (!status) {
      print_diagnostics(status, diagnostics, err);
      return true;
    }
    refresh_predicates();
    out << "ok: loaded " << arg << "\n";
    return true;
  }
  if (name == "predicates" || name == "p") {
    Result<std::vector<datalog::PredicateInfo>> predicates = engine_->predicates();
    if (!predicates) {
      err << ":predicates: " << predicates.status().message() << "\n";
      return true;
    }
    for (const datalog::PredicateInfo& p : *predicates) {
      if (!arg.empty() && p.name.find(arg) == std::string::npos) continue;
      std::string signature = p.name + "/" + std::to_string(p.arity);
      out << std::left << std::setw(32) << signature << std::setw(0) << " "
          << (p.builtin ? "built-in"
                        : (p.file.empty() ? "session" : std::filesystem::path(p.file).filename().string()))
          << "  " << p.doc << "\n";
    }
    return true;
  }
  if (name == "time" || name == "t") {
    if (arg == "on" || arg == "off") {
      timing_ = arg == "on";
      out << "timing " << arg << "\n";
      return true;
    }
    if (last_ms_ < 0) {
      out << "no query yet\n";
    } else {
      out << "last query: " << format_ms(last_ms_) << ", " << last_rows_
          << (last_rows_ == 1 ? " row" : " rows") << " (compile and run)\n";
    }
    return true;
  }
  if (name == "why") {
    if (!last_result_) {
      err << ":why: no query yet\n";
      return true;
    }
    datalog::QueryResult asked = *last_result_;
    if (!arg.empty()) {
      char* end = nullptr;
      const unsigned long n = std::strtoul(arg.c_str(), &end, 10);
      if (end == arg.c_str() || *end != '\0' || n == 0 || n > asked.rows.size()) {
        err << ":why: give a row number from 1 to " << asked.rows.size() << ", got `" << arg << "`\n";
        return true;
      }
      asked.rows = {asked.rows[n - 1]};
    }
    auto explained = datalog::explain(*engine_, *database_, last_query_, "<repl>", {}, asked, {});
    if (!explained) {
      err << ":why: " << explained.status().message() << "\n";
      return true;
    }
    out << datalog::render_why_text(*explained);
    return true;
  }
  err << "unknown command :" << name << " (:help lists the commands)\n";
  return true;
}

namespace {

std::string history_path(const ReplOptions& options) {
  if (!options.history_file.empty()) return options.history_file;
  if (const char* env = std::getenv("CRAMQ_HISTORY"); env && *env) return env;
  if (const char* home = std::getenv("HOME"); home && *home) return std::string(home) + "/.cramq_history";
  return "";
}

volatile std::sig_atomic_t g_interrupted = 0;

// Ctrl-C at the prompt drops the line being typed (and a pending multi-line statement), as in a shell.
void on_sigint(int) {
  g_interrupted = 1;
  // Writing a newline and resetting readline's line buffer is what readline's own examples do.
  const char newline = '\n';
  (void)!write(STDOUT_FILENO, &newline, 1);
  rl_replace_line("", 0);
  // The pending statement is dropped when readline returns (run_repl); the prompt says so now.
  rl_set_prompt(ReplSession::kPrompt);
  rl_on_new_line();
  rl_redisplay();
}

// Tab completion: readline asks for one match at a time (state 0 first); the session is the one
// run_repl is serving.
const ReplSession* g_session = nullptr;
std::vector<std::string> g_matches;
bool g_command = false;  // the word being completed is the `:command` at the start of the line

char* next_match(const char* text, int state) {
  static std::size_t next = 0;
  if (state == 0) {
    g_matches = g_session ? g_session->completions(text, g_command) : std::vector<std::string>{};
    next = 0;
  }
  if (next >= g_matches.size()) return nullptr;
  return strdup(g_matches[next++].c_str());
}

char** complete(const char* text, int start, int) {
  rl_attempted_completion_over = 1;  // never fall back to file names
  g_command = start == 1 && rl_line_buffer[0] == ':';
  // A predicate's match ends in `(`: no space after it. Atoms and commands get one.
  char** matches = rl_completion_matches(text, next_match);
  rl_completion_append_character = ' ';
  if (matches && matches[1] == nullptr && matches[0][0] && matches[0][std::strlen(matches[0]) - 1] == '(')
    rl_completion_append_character = '\0';
  return matches;
}

constexpr int kHistoryLines = 1000;

}  // namespace

int run_repl(const ReplOptions& options, std::istream& in, std::ostream& out, std::ostream& err) {
  Result<std::unique_ptr<ReplSession>> session = ReplSession::open(options);
  if (!session) {
    err << "cramq repl: " << session.status().message() << "\n";
    return exit_code_for(session.status());
  }
  ReplSession& repl = **session;
  const bool interactive = &in == &std::cin && isatty(STDIN_FILENO);
  if (!interactive) {
    std::string line;
    while (std::getline(in, line)) {
      if (!repl.feed_line(line, out, err)) break;
    }
    if (repl.pending()) err << "cramq repl: input ended inside a statement (missing `.`)\n";
    return kExitOk;
  }

  const std::string history = history_path(options);
  using_history();
  stifle_history(kHistoryLines);
  if (!history.empty()) read_history(history.c_str());
  rl_catch_signals = 0;  // our SIGINT handler, not readline's (which would end the process)
  g_session = &repl;
  rl_attempted_completion_function = complete;
  // Words break at Datalog punctuation, so `TaskGoal(t, Cu<Tab>` completes `Cu`.
  rl_basic_word_break_characters = const_cast<char*>(" \t\n(),.:;=<>!+-*/\"'");
  struct sigaction action {};
  action.sa_handler = on_sigint;
  sigemptyset(&action.sa_mask);
  struct sigaction previous {};
  sigaction(SIGINT, &action, &previous);

  out << "cramq repl: type a query ending in `.`, :help for commands, :quit or Ctrl-D to leave\n"
      << std::flush;
  while (true) {
    g_interrupted = 0;
    char* raw = readline(repl.pending() ? ReplSession::kContinuation : ReplSession::kPrompt);
    if (g_interrupted) repl.discard_pending();
    if (!raw) {
      out << "\n";
      break;
    }
    std::string line(raw);
    std::free(raw);
    const bool was_pending = repl.pending();
    const bool go_on = repl.feed_line(line, out, err);
    out << std::flush;
    err << std::flush;
    if (!repl.pending() && (was_pending || !trim(line).empty())) {
      // One history entry per statement, on one line, so that Up recalls the whole multi-line query.
      std::string entry = repl.last_statement();
      std::replace(entry.begin(), entry.end(), '\n', ' ');
      if (!entry.empty()) add_history(entry.c_str());
    }
    if (!go_on) break;
  }
  sigaction(SIGINT, &previous, nullptr);
  g_session = nullptr;
  if (!history.empty()) {
    write_history(history.c_str());
    history_truncate_file(history.c_str(), kHistoryLines);
  }
  return kExitOk;
}

Command setup_repl(CLI::App& app) {
  auto options = std::make_shared<ReplOptions>();
  Command command;
  command.app = app.add_subcommand("repl", "Interactive Datalog queries over a database or logs");
  auto db = std::make_shared<std::string>();
  auto verbosity = std::make_shared<Verbosity>();
  command.app->add_option("inputs", options->inputs,
                          "An episode database, or log files / directories of logs");
  add_database_option(*command.app, *db, "The episode database (as the first input)");
  add_verbosity(*command.app, *verbosity);
  command.app->add_option("--facts", options->facts, "A user relation from CSV: Name=file.csv (repeatable)");
  command.app->add_option("-L,--lib,--library-dir", options->library_dirs,
                          "add a rule directory before the standard library (repeatable, in order)");
  command.app->add_flag("--no-lib,--no-library", options->no_library,
                        "Do not load the standard library (lib/*.dl)");
  command.app->add_flag("--ids", options->task_ids,
                        "Print tasks as row ids (Task#12) instead of their paths");
  command.app->add_option("--timeout", options->timeout_seconds, "Stop a query after this many seconds");
  command.app->add_option("--history", options->history_file,
                          "History file (default: $CRAMQ_HISTORY, else ~/.cramq_history)");
  command.app
      ->add_option("--precision", options->precision, "Decimals of pose positions in results (default: 3)")
      ->check(CLI::Range(0, 17));
  auto wide = std::make_shared<bool>(false);
  command.app->add_flag("--wide", *wide, "Do not cut result cells to the terminal's width");
  command.run = [options, db, wide](std::ostream& out, std::ostream& err) {
    const Terminal terminal = detect_terminal();
    options->columns = terminal.stdout_tty && !*wide ? terminal.columns : 0;
    if (!db->empty()) options->inputs.insert(options->inputs.begin(), *db);
    if (options->inputs.empty()) {
      err << "cramq repl: give a database (-d DB) or logs\n";
      return static_cast<int>(kExitBadInput);
    }
    return run_repl(*options, std::cin, out, err);
  };
  return command;
}

}  // namespace cramq::cli
