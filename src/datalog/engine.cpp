#include "cramq/datalog/engine.h"

#include <sqlite3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "compiler.h"
#include "connection.h"
#include "cramq/core/term.h"
#include "cramq/core/text_file.h"
#include "cramq/core/time.h"
#include "cramq/store/database.h"
#include "csv_facts.h"
#include "sql_dialect.h"
#include "term_catalog.h"
#include "unknown_constants.h"
#include "value_renderer.h"

namespace cramq::datalog {

namespace fs = std::filesystem;

std::string render_diagnostics(const std::vector<Diagnostic>& diagnostics) {
  std::string s;
  for (const Diagnostic& d : diagnostics) s += d.rendered;
  return s;
}

namespace {

// The first three words of a statement (`INSERT INTO temp.cramq_n_Even_1`), to name it in --explain.
std::string statement_head(const std::string& sql) {
  std::size_t end = 0;
  for (int words = 0; words < 3 && end != std::string::npos; ++words) end = sql.find(' ', end + 1);
  return sql.substr(0, end);
}

// The standard library: beside an installed binary (`PREFIX/bin/cramq` reads `PREFIX/share/cramq/lib`)
// first, so that an installed cramq never reads the source tree it was built from; then lib/ of that
// source tree; then the configured install prefix. The first that exists, or "".
std::string standard_library_dir() {
  std::error_code ec;
  std::vector<fs::path> candidates;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path().parent_path() / "share" / "cramq" / "lib");
#ifdef CRAMQ_DATALOG_SOURCE_LIB
  candidates.emplace_back(CRAMQ_DATALOG_SOURCE_LIB);
#endif
#ifdef CRAMQ_DATALOG_INSTALL_LIB
  candidates.emplace_back(CRAMQ_DATALOG_INSTALL_LIB);
#endif
  for (const fs::path& dir : candidates)
    if (fs::is_directory(dir, ec)) return dir.string();
  return {};
}

// What a held answer row costs in memory: its cells and the texts that do not fit in a string's
// own buffer.
std::int64_t held_bytes(const std::vector<Value>& row) {
  std::size_t bytes = sizeof row + row.capacity() * sizeof(Value);
  for (const Value& v : row)
    if (v.text.capacity() > std::string().capacity()) bytes += v.text.capacity() + 1;
  return static_cast<std::int64_t>(bytes);
}

// SQLite's heap limits (process-wide) set to a run's ceiling for the run's lifetime, and restored
// after, so that one engine's ceiling does not outlive its run.
class HeapCeiling {
 public:
  explicit HeapCeiling(std::int64_t bytes)
      : hard_(sqlite3_hard_heap_limit64(-1)), soft_(sqlite3_soft_heap_limit64(-1)), set_(bytes > 0) {
    if (set_) sqlite3_hard_heap_limit64(bytes);
  }
  ~HeapCeiling() {
    if (!set_) return;
    sqlite3_hard_heap_limit64(hard_);
    sqlite3_soft_heap_limit64(soft_);
  }
  HeapCeiling(const HeapCeiling&) = delete;
  HeapCeiling& operator=(const HeapCeiling&) = delete;

 private:
  sqlite3_int64 hard_;
  sqlite3_int64 soft_;
  bool set_;
};

}  // namespace

struct QueryEngine::Impl {
  sqlite3* db = nullptr;
  EngineOptions options;
  std::vector<std::string> library_dirs;
  std::vector<NamedText> rules;                     // library files, then load_rules() texts
  std::shared_ptr<const ParsedRules> parsed_rules;  // `rules` parsed; reset whenever they change
  std::vector<CsvData> csv;
  std::unique_ptr<SqlDialect> dialect = make_sqlite_dialect();
  Deadline deadline;
  ColumnShares shares;
  std::unique_ptr<ValueRenderer> renderer;  // for the engine's lifetime: it caches texts by id
  StatisticsCatalog statistics;  // read once per engine, consulted by every compilation's plan pass

  std::unique_ptr<store::Database> owned;  // when the engine owns its database; else borrowed
  bool prepared = false;                   // prepare_connection ran on db

  ~Impl() {
    renderer.reset();  // finalizes its statements before the connection is released
    if (prepared) release_connection(db);
  }

  // A statement failed: a timeout when the deadline interrupted it, the memory ceiling when SQLite's
  // heap reached it, else the error as it is.
  Status checked(Status status) const {
    if (!status && deadline.fired) {
      return Status::timeout("query timed out after " + format_float(options.timeout_seconds) +
                             " s (raise it with --timeout)");
    }
    if (!status && options.memory_limit_bytes > 0 && sqlite3_errcode(db) == SQLITE_NOMEM)
      return memory_exhausted();
    return status;
  }
  Status memory_exhausted() const {
    return Status::resource_exhausted(
        "query stopped at the memory ceiling of " + std::to_string(options.memory_limit_bytes >> 20) +
        " MiB (raise it with --memory-limit, or print fewer rows with --limit)");
  }
  Status exec(const std::string& sql) { return checked(run_statement(db, sql)); }
  Status sql_error(const std::string& context = {}) const {
    Status s = sqlite_error(db);
    return checked(context.empty() ? s : Status(s.code(), s.message() + " in: " + context.substr(0, 200)));
  }

  CompileInput input(std::string_view program, std::string_view source_name, const RunOptions& options_in,
                     const std::string& stop_after) {
    CompileInput in;
    if (!parsed_rules) parsed_rules = parse_rules(rules, library_dirs);
    if (parsed_rules->clean)
      in.parsed_rules = parsed_rules;
    else
      in.rules = rules;
    in.main = NamedText{std::string(source_name.empty() ? "<query>" : source_name), std::string(program)};
    for (const CsvData& c : csv) in.csv.push_back(CsvRelation{c.name, c.arity, c.path, c.types});
    in.print_predicate = options_in.predicate.value_or("");
    in.include_dirs = library_dirs;
    in.stop_after = stop_after;
    in.statistics = &statistics;
    return in;
  }

  // Compiles with a catalog over this database; the catalog outlives the compilation's use.
  std::unique_ptr<Compilation> compile_program(std::string_view program, std::string_view source_name,
                                               const RunOptions& run_options, const std::string& stop_after,
                                               SqliteTermCatalog& catalog,
                                               std::vector<Diagnostic>* diagnostics, Status& status) {
    // Only term columns hold term ids; a CSV term the database lacks becomes a program term.
    for (const CsvData& c : csv)
      for (const auto& row : c.rows)
        for (std::size_t i = 0; i < row.size(); ++i)
          if (c.types[i] == Type::kTerm) catalog.mark_stored(row[i]);
    CompileInput in = input(program, source_name, run_options, stop_after);
    // --timeout covers compiling a run's program (not the library checked when the engine opens).
    if (options.timeout_seconds > 0)
      in.deadline = std::chrono::steady_clock::now() +
                    std::chrono::microseconds(static_cast<long long>(options.timeout_seconds * 1e6));
    auto comp = compile(in, &catalog, dialect.get());
    if (diagnostics) *diagnostics = comp->diagnostics;
    if (comp->timed_out) {
      status = Status::timeout("query timed out after " + format_float(options.timeout_seconds) +
                               " s while compiling (raise it with --timeout)");
      return comp;
    }
    if (!comp->ok) {
      std::vector<Diagnostic> errors;
      for (const Diagnostic& d : comp->diagnostics)
        if (d.severity == Diagnostic::Severity::kError) errors.push_back(d);
      std::string text = render_diagnostics(errors);
      if (!text.empty() && text.back() == '\n') text.pop_back();
      status = Status::invalid_argument(text);
    }
    return comp;
  }

  // Creates a run's temp tables and runs its iteration driver; adds the VM steps of the statements it
  // runs to `vm_steps` when given.
  Status setup(const SqliteTermCatalog& catalog, const LoweredProgram& lowered,
               std::vector<std::string>& cleanup, std::int64_t* vm_steps = nullptr) {
    auto run_with_params = [&](const std::string& sql, const std::vector<SqlParam>& params,
                               int* changes) -> Status {
      sqlite3_stmt* st = nullptr;
      int rc = sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr);
      if (rc != SQLITE_OK) {
        sqlite3_finalize(st);
        return sql_error(sql);
      }
      bind_params(st, params);
      rc = sqlite3_step(st);
      while (rc == SQLITE_ROW) rc = sqlite3_step(st);
      if (vm_steps) *vm_steps += sqlite3_stmt_status(st, SQLITE_STMTSTATUS_VM_STEP, 0);
      Status status = rc == SQLITE_DONE ? Status::ok() : sql_error();
      sqlite3_finalize(st);
      CRAMQ_RETURN_IF_ERROR(status);
      if (changes) *changes = sqlite3_changes(db);
      return Status::ok();
    };
    if (catalog.has_program_terms()) {
      cleanup.push_back(std::string("DROP VIEW IF EXISTS temp.") + kAllTermsView);
      cleanup.push_back(std::string("DROP VIEW IF EXISTS temp.") + kAllTermArgsView);
      cleanup.push_back(std::string("DROP TABLE IF EXISTS temp.") + kProgramTermsTable);
      cleanup.push_back(std::string("DROP TABLE IF EXISTS temp.") + kProgramTermArgsTable);
      CRAMQ_RETURN_IF_ERROR(exec(std::string("CREATE TEMP TABLE ") + kProgramTermsTable +
                                 " (term INTEGER PRIMARY KEY, kind, functor, arity, ival, fval, text)"));
      CRAMQ_RETURN_IF_ERROR(exec(std::string("CREATE TEMP TABLE ") + kProgramTermArgsTable +
                                 " (term, pos, arg, PRIMARY KEY (term, pos))"));
      CRAMQ_RETURN_IF_ERROR(
          exec(std::string("CREATE TEMP VIEW ") + kAllTermsView +
               " AS SELECT term, kind, functor, arity, fval FROM main.terms UNION ALL SELECT term, "
               "kind, functor, arity, fval FROM temp." +
               kProgramTermsTable));
      CRAMQ_RETURN_IF_ERROR(
          exec(std::string("CREATE TEMP VIEW ") + kAllTermArgsView +
               " AS SELECT term, pos, arg FROM main.term_args UNION ALL SELECT term, pos, arg FROM "
               "temp." +
               kProgramTermArgsTable));
      for (const auto& t : catalog.program_terms()) {
        std::vector<SqlParam> ps(7);
        ps[0].i = t.id;
        ps[1].i = t.kind;
        ps[2].kind = SqlParam::Kind::kText;
        ps[2].s = t.functor;
        ps[3].i = t.arity;
        ps[4].i = t.ival;
        ps[5].kind = SqlParam::Kind::kReal;
        ps[5].d = t.fval;
        ps[6].kind = SqlParam::Kind::kText;
        ps[6].s = t.text;
        std::string fv = t.has_fval ? "?6" : "NULL";
        CRAMQ_RETURN_IF_ERROR(run_with_params(std::string("INSERT INTO temp.") + kProgramTermsTable +
                                                  " VALUES (?1, ?2, ?3, ?4, ?5, " + fv + ", ?7)",
                                              ps, nullptr));
        for (std::size_t i = 0; i < t.args.size(); ++i) {
          std::vector<SqlParam> ap(3);
          ap[0].i = t.id;
          ap[1].i = static_cast<std::int64_t>(i);
          ap[2].i = t.args[i];
          CRAMQ_RETURN_IF_ERROR(run_with_params(
              std::string("INSERT INTO temp.") + kProgramTermArgsTable + " VALUES (?1, ?2, ?3)", ap,
              nullptr));
        }
      }
    }
    for (CsvData& c : csv) {
      // Without term columns a CSV's rows do not depend on the run's catalog: load them once, for the
      // engine's lifetime. Term columns may hold program-only ids, which are per run.
      if (!c.per_run() && c.loaded) continue;
      if (c.per_run()) cleanup.push_back(dialect->drop_temp_table(c.table()));
      CRAMQ_RETURN_IF_ERROR(checked(load_facts(db, c, dialect->create_temp_table(c.table(), c.arity),
                                               const_cast<SqliteTermCatalog&>(catalog))));
      c.loaded = !c.per_run();
    }
    for (const std::string& t : lowered.cleanup)
      cleanup.push_back(dialect->drop_temp_table(t.substr(t.find('.') + 1)));
    for (const std::string& t : lowered.cleanup)
      (void)exec(dialect->drop_temp_table(t.substr(t.find('.') + 1)));
    for (const ScriptStep& step : lowered.script) {
      if (!step.loop) {
        for (const std::string& sql : step.statements)
          CRAMQ_RETURN_IF_ERROR(run_with_params(sql, lowered.params, nullptr));
        continue;
      }
      // Semi-naive rounds until no predicate of the component gained a row. Each round adds rows, and
      // there are finitely many, so this ends; the deadline bounds it in time.
      while (true) {
        // Rounds of small statements may never reach the progress handler; check between rounds too.
        if (deadline.expired()) return checked(Status::internal("interrupted"));
        long long added = 0;
        for (std::size_t i = 0; i < step.statements.size(); ++i) {
          int changes = 0;
          CRAMQ_RETURN_IF_ERROR(run_with_params(step.statements[i], lowered.params, &changes));
          if (std::find(step.counted.begin(), step.counted.end(), i) != step.counted.end()) added += changes;
        }
        if (added == 0) break;
      }
    }
    return Status::ok();
  }

  // SQLite's EXPLAIN QUERY PLAN of one statement, one line per plan node, indented by depth.
  Result<std::string> plan_of(const std::string& statement, const std::vector<SqlParam>& params) {
    sqlite3_stmt* st = nullptr;
    std::string sql = "EXPLAIN QUERY PLAN " + statement;
    int rc = sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr);
    if (rc != SQLITE_OK) {
      sqlite3_finalize(st);
      return sql_error();
    }
    bind_params(st, params);
    std::string out;
    std::map<int, int> depth;
    while (sqlite3_step(st) == SQLITE_ROW) {
      int id = sqlite3_column_int(st, 0);
      int parent = sqlite3_column_int(st, 1);
      int d = depth.count(parent) ? depth[parent] + 1 : 0;
      depth[id] = d;
      out += std::string(static_cast<std::size_t>(2 * d), ' ') +
             reinterpret_cast<const char*>(sqlite3_column_text(st, 3)) + "\n";
    }
    sqlite3_finalize(st);
    return out;
  }
};

QueryEngine::QueryEngine(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
QueryEngine::~QueryEngine() = default;

std::vector<std::string> QueryEngine::pass_names() {
  return pass_names_in_order();
}

Result<std::unique_ptr<QueryEngine>> QueryEngine::open(std::unique_ptr<store::Database> db,
                                                       const EngineOptions& options) {
  if (!db) return Status::invalid_argument("no database");
  store::Database& borrowed = *db;
  auto engine = open(borrowed, options);
  if (engine) (*engine)->impl_->owned = std::move(db);
  return engine;
}

Result<std::unique_ptr<QueryEngine>> QueryEngine::open(store::Database& database,
                                                       const EngineOptions& options) {
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->db = database.handle();
  std::error_code ec;
  // Pages read, not mapped, and temp tables and sorts in files whatever the connection was opened
  // for, so that a large sort spills to disk instead of counting against the run's heap limit.
  for (const char* pragma : {"PRAGMA mmap_size = 0", "PRAGMA temp_store = FILE"}) {
    Status s = run_statement(impl->db, pragma);
    if (!s) return s.with_context(database.path());
  }
  impl->shares.load(impl->db);
  impl->statistics.load(impl->db);
  CRAMQ_RETURN_IF_ERROR(prepare_connection(impl->db, &impl->deadline));
  impl->prepared = true;
  impl->renderer = std::make_unique<ValueRenderer>(impl->db, options.task_ids);

  // The library path: the caller's directories in order, then the standard library (#15: `-L DIR`
  // adds to it). Every *.dl of the caller's directories is loaded, and, if load_library, those of the
  // standard library.
  std::vector<std::string> load_dirs;
  for (const std::string& dir : options.library_dirs) {
    impl->library_dirs.push_back(dir);
    load_dirs.push_back(dir);
  }
  if (std::string standard = standard_library_dir(); !standard.empty()) {
    impl->library_dirs.push_back(standard);
    if (options.load_library) load_dirs.push_back(standard);
  }
  std::set<std::string> loaded;
  for (const std::string& dir : load_dirs) {
    if (!fs::is_directory(dir, ec)) continue;
    // The same directory twice (`-L lib` of the source tree) is loaded once.
    if (!loaded.insert(fs::weakly_canonical(dir, ec).string()).second) continue;
    std::vector<std::string> files;
    for (const auto& entry : fs::directory_iterator(dir, ec))
      if (entry.path().extension() == ".dl") files.push_back(entry.path().string());
    std::sort(files.begin(), files.end());
    for (const std::string& f : files) {
      NamedText t;
      t.name = f;
      t.library = true;
      auto text = read_text_file(f, "rule file");
      if (!text) return text.status();
      t.text = std::move(*text);
      impl->rules.push_back(std::move(t));
    }
  }
  for (const FactsFile& facts : options.facts) {
    Result<CsvData> data = read_facts(facts);
    if (!data) return data.status();
    impl->csv.push_back(std::move(*data));
  }
  std::unique_ptr<QueryEngine> engine(new QueryEngine(std::move(impl)));
  // Library rules must compile on their own.
  std::vector<Diagnostic> diags = engine->check("", "<library>");
  std::vector<Diagnostic> errors;
  for (const Diagnostic& d : diags)
    if (d.severity == Diagnostic::Severity::kError) errors.push_back(d);
  if (!errors.empty()) return Status::invalid_argument("library rules: " + render_diagnostics(errors));
  return engine;
}

std::vector<Diagnostic> QueryEngine::check(std::string_view program, std::string_view source_name) {
  auto comp = compile(impl_->input(program, source_name, RunOptions{}, ""), nullptr, nullptr);
  return comp->diagnostics;
}

std::vector<QueryEngine::RuleText> QueryEngine::rule_texts() const {
  std::vector<RuleText> out;
  for (const NamedText& t : impl_->rules) out.push_back(RuleText{t.name, t.text, t.library});
  return out;
}

std::vector<std::string> QueryEngine::include_dirs() const {
  return impl_->library_dirs;
}

Status QueryEngine::load_rules(std::string_view text, std::string_view source_name,
                               std::vector<Diagnostic>* diagnostics) {
  NamedText t{std::string(source_name), std::string(text)};
  impl_->rules.push_back(t);
  impl_->parsed_rules.reset();
  auto comp = compile(impl_->input("", "<none>", RunOptions{}, ""), nullptr, nullptr);
  if (diagnostics) *diagnostics = comp->diagnostics;
  if (!comp->ok) {
    impl_->rules.pop_back();
    impl_->parsed_rules.reset();
    std::string m = render_diagnostics(comp->diagnostics);
    if (!m.empty() && m.back() == '\n') m.pop_back();
    return Status::invalid_argument(m);
  }
  return Status::ok();
}

Status QueryEngine::load_file(const std::string& path, std::vector<Diagnostic>* diagnostics) {
  auto text = read_text_file(path, "rule file");  // a FIFO or /dev/zero is refused, not read (#14 item 14)
  if (!text) return text.status();
  return load_rules(*text, path, diagnostics);
}

Result<std::vector<PredicateInfo>> QueryEngine::predicates(std::string_view program,
                                                           std::string_view source_name) {
  auto comp =
      compile(impl_->input(program, source_name.empty() ? "<program>" : source_name, RunOptions{}, ""),
              nullptr, nullptr);
  if (!comp->ok) {
    std::string m = render_diagnostics(comp->diagnostics);
    if (!m.empty() && m.back() == '\n') m.pop_back();
    return Status::invalid_argument(m);
  }
  std::vector<PredicateInfo> out;
  for (const BuiltinInfo& b : builtins()) {
    PredicateInfo p;
    p.name = b.name;
    p.arity = static_cast<int>(b.columns.size());
    p.builtin = true;
    p.doc = b.doc;
    out.push_back(p);
  }
  for (const auto& [key, def] : comp->resolved.preds) {
    if (def.name.empty() || def.name[0] == '$' || def.closure) continue;
    PredicateInfo p;
    p.name = def.name;
    p.arity = def.arity;
    p.doc = def.doc;
    if (def.span.source >= 0) {
      p.file = comp->sources.get(def.span.source).name;
      const std::string& text = comp->sources.get(def.span.source).text;
      p.line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + def.span.begin, '\n'));
    } else if (def.csv_path) {
      p.file = *def.csv_path;
    }
    out.push_back(p);
  }
  std::sort(out.begin(), out.end(), [](const PredicateInfo& a, const PredicateInfo& b) {
    return a.name != b.name ? a.name < b.name : a.arity < b.arity;
  });
  return out;
}

Result<std::string> QueryEngine::compile_sql(std::string_view program, std::string_view source_name,
                                             const RunOptions& options,
                                             std::vector<Diagnostic>* diagnostics) {
  SqliteTermCatalog catalog(impl_->db, impl_->shares);
  Status status;
  auto comp = impl_->compile_program(program, source_name, options, "", catalog, diagnostics, status);
  if (!status) return status;
  return dump_lowered(comp->lowered);
}

Result<std::string> QueryEngine::dump_after(std::string_view pass, std::string_view program,
                                            std::string_view source_name, const RunOptions& options,
                                            std::vector<Diagnostic>* diagnostics) {
  const auto& names = pass_names_in_order();
  if (std::find(names.begin(), names.end(), std::string(pass)) == names.end()) {
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    return Status::invalid_argument("unknown pass `" + std::string(pass) + "` (passes: " + list + ")");
  }
  SqliteTermCatalog catalog(impl_->db, impl_->shares);
  Status status;
  auto comp =
      impl_->compile_program(program, source_name, options, std::string(pass), catalog, diagnostics, status);
  if (!status) return status;
  return comp->dump;
}

Result<std::string> QueryEngine::explain(std::string_view program, std::string_view source_name,
                                         const RunOptions& options, std::vector<Diagnostic>* diagnostics) {
  SqliteTermCatalog catalog(impl_->db, impl_->shares);
  Status status;
  auto comp = impl_->compile_program(program, source_name, options, "", catalog, diagnostics, status);
  if (!status) return status;
  std::vector<std::string> cleanup;
  impl_->deadline.stop();
  std::optional<HeapCeiling> ceiling(std::in_place, impl_->options.memory_limit_bytes);
  Status s = impl_->setup(catalog, comp->lowered, cleanup);
  std::string out;
  // The iteration driver's statements first (they ran in setup, so their temp tables exist to plan
  // against), each under a header; then the query. Without a driver, just the query's plan.
  const LoweredProgram& lowered = comp->lowered;
  for (std::size_t n = 0; s && n < lowered.script.size(); ++n) {
    const ScriptStep& step = lowered.script[n];
    for (std::size_t i = 0; s && i < step.statements.size(); ++i) {
      const std::string& sql = step.statements[i];
      if (sql.rfind("INSERT", 0) != 0 && sql.rfind("SELECT", 0) != 0 && sql.rfind("WITH", 0) != 0) continue;
      out += "-- step " + std::to_string(n + 1) + (step.loop ? " (each round)" : "") + ", statement " +
             std::to_string(i + 1) + ": " + statement_head(sql) + " ...\n";
      Result<std::string> plan = impl_->plan_of(sql, lowered.params);
      if (!plan)
        s = plan.status();
      else
        out += *plan;
    }
  }
  if (s) {
    if (!lowered.script.empty()) out += "-- query\n";
    Result<std::string> plan = impl_->plan_of(lowered.query, lowered.params);
    if (!plan)
      s = plan.status();
    else
      out += *plan;
  }
  ceiling.reset();
  for (const std::string& c : cleanup) (void)impl_->exec(c);
  if (!s) return s;
  return out;
}

Result<QueryResult> QueryEngine::run(std::string_view program, std::string_view source_name,
                                     const RunOptions& options, std::vector<Diagnostic>* diagnostics) {
  // One read transaction for the whole run: every statement of it (the constants' lookups, the
  // query, the answers' texts) sees one snapshot while an import may be writing, and SQLite locks
  // the file once instead of once per statement. Committed, not rolled back, on every path: the temp
  // tables a run creates for CSV facts stay for the engine's lifetime.
  const bool own_transaction = sqlite3_get_autocommit(impl_->db) != 0;
  if (own_transaction) (void)impl_->exec("BEGIN");
  struct EndTransaction {
    Impl* im;
    bool own;
    ~EndTransaction() {
      if (own && !im->exec("COMMIT")) (void)im->exec("ROLLBACK");
    }
  } end_transaction{impl_.get(), own_transaction};
  SqliteTermCatalog catalog(impl_->db, impl_->shares);
  Status status;
  auto comp = impl_->compile_program(program, source_name, options, "", catalog, diagnostics, status);
  if (!status) return status;
  Impl& im = *impl_;
  im.deadline.start(im.options.timeout_seconds);
  std::optional<HeapCeiling> ceiling(std::in_place, im.options.memory_limit_bytes);
  std::vector<std::string> cleanup;
  QueryResult result;
  for (const Diagnostic& d : comp->diagnostics)
    if (d.severity != Diagnostic::Severity::kError) result.warnings.push_back(d);
  if (options.warn_unknown)
    for (Diagnostic& d : unknown_constant_warnings(*comp, im.db)) result.warnings.push_back(std::move(d));
  Status s = im.setup(catalog, comp->lowered, cleanup, &result.vm_steps);
  const LoweredProgram& lw = comp->lowered;
  if (s) {
    sqlite3_stmt* st = nullptr;
    int rc = sqlite3_prepare_v2(im.db, lw.query.c_str(), -1, &st, nullptr);
    if (rc != SQLITE_OK) {
      s = im.sql_error();
    } else {
      bind_params(st, lw.params);
      result.columns.push_back("episode");
      for (const std::string& c : lw.columns) result.columns.push_back(c);
      // Rows are taken as SQLite produces them; with a limit the statement stops after one more row
      // than is printed (which says that rows were cut off), so the work and the memory are those of
      // the printed rows, not of the whole answer.
      std::int64_t held = 0;  // bytes of the rows held, counted against the memory ceiling
      const std::int64_t max_bytes = im.options.memory_limit_bytes;
      while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
        if (options.limit > 0 && result.rows.size() == options.limit) {
          result.truncated = true;
          rc = SQLITE_DONE;
          break;
        }
        std::vector<Value> row;
        row.reserve(1 + lw.column_types.size());
        row.push_back(im.renderer->render(st, 0, Type::kEpisode, catalog));
        for (std::size_t c = 0; c < lw.column_types.size(); ++c)
          row.push_back(im.renderer->render(st, static_cast<int>(c + 1), lw.column_types[c], catalog));
        held += held_bytes(row);
        result.rows.push_back(std::move(row));
        if (max_bytes > 0 && result.rows.size() % 64 == 0 && held + sqlite3_memory_used() > max_bytes) {
          s = im.memory_exhausted();
          break;
        }
      }
      if (s && rc != SQLITE_DONE) s = im.sql_error();
      result.vm_steps += sqlite3_stmt_status(st, SQLITE_STMTSTATUS_VM_STEP, 0);
      sqlite3_finalize(st);
    }
  }
  im.deadline.stop();
  ceiling.reset();
  for (const std::string& c : cleanup) (void)im.exec(c);
  if (!s) return s;
  std::sort(result.rows.begin(), result.rows.end(), row_less);
  return result;
}

}  // namespace cramq::datalog
