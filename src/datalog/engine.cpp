#include "cramq/datalog/engine.h"

#include <algorithm>
#include <cctype>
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
#include "diagnostics.h"
#include "parser.h"
#include "passes.h"
#include "sql_dialect.h"
#include "sql_session.h"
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

// RunOptions::per_episode on a backend that does not count its work: the most time an evaluation of a
// query narrowed to one episode may take to find that no episode matches.
constexpr double kMaxDryRunSeconds = 0.002;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

struct QueryEngine::Impl {
  std::unique_ptr<SqlSession> session;
  EngineOptions options;
  std::vector<std::string> library_dirs;
  std::vector<NamedText> rules;                     // library files, then load_rules() texts
  std::shared_ptr<const ParsedRules> parsed_rules;  // `rules` parsed; reset whenever they change
  std::vector<CsvData> csv;
  Deadline deadline;
  ColumnShares shares;
  std::unique_ptr<ValueRenderer> renderer;  // for the engine's lifetime: it caches texts by id
  StatisticsCatalog statistics;  // read once per engine, consulted by every compilation's plan pass

  std::unique_ptr<store::Database> owned;  // when the engine owns its database; else borrowed

  ~Impl() {
    renderer.reset();  // finalizes its statements before the session is released
    session.reset();   // before `owned` closes the connection
  }
  const SqlDialect& dialect() const { return session->dialect(); }

  // A statement failed: a timeout when the deadline interrupted it, the memory ceiling when SQLite's
  // heap reached it, else the error as it is.
  Status checked(Status status) const {
    if (!status && (deadline.fired || status.code() == StatusCode::kTimeout)) {
      return Status::timeout("query timed out after " + format_float(options.timeout_seconds) +
                             " s (raise it with --timeout)");
    }
    if (!status && options.memory_limit_bytes > 0 && session->out_of_memory()) return memory_exhausted();
    return status;
  }
  Status memory_exhausted() const {
    return Status::resource_exhausted(
        "query stopped at the memory ceiling of " + std::to_string(options.memory_limit_bytes >> 20) +
        " MiB (raise it with --memory-limit, or print fewer rows with --limit)");
  }
  Status exec(const std::string& sql) { return checked(session->exec(sql)); }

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
                                               DatabaseTermCatalog& catalog,
                                               std::vector<Diagnostic>* diagnostics, Status& status,
                                               bool count_prefixes = false) {
    // Only term columns hold term ids; a CSV term the database lacks becomes a program term.
    for (const CsvData& c : csv)
      for (const auto& row : c.rows)
        for (std::size_t i = 0; i < row.size(); ++i)
          if (c.types[i] == Type::kTerm) catalog.mark_stored(row[i]);
    CompileInput in = input(program, source_name, run_options, stop_after);
    in.count_prefixes = count_prefixes;
    // --timeout covers compiling a run's program (not the library checked when the engine opens).
    if (options.timeout_seconds > 0)
      in.deadline = std::chrono::steady_clock::now() +
                    std::chrono::microseconds(static_cast<long long>(options.timeout_seconds * 1e6));
    auto comp = compile(in, &catalog, &dialect());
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

  // --explain's table of each rule's chosen literal order: per literal the rows the plan pass estimated
  // after it and the rows there are (the distinct bindings of the variables bound so far, counted by
  // running the prefix). After the run's script, inside its reads.
  Result<std::string> rule_orders(const Compilation& comp) {
    const LoweredProgram& lowered = comp.lowered;
    std::string out =
        "-- rule orders: each rule's literals in the order chosen (body position as written), the rows "
        "estimated after each and the rows there are (distinct bindings so far)\n";
    for (const RulePrefixCounts& rule : lowered.prefix_counts) {
      const Clause& c = *rule.clause;
      out += clause_to_string(c) + "   % " + DiagnosticSink(comp.sources).location(c.span) + "\n";
      std::vector<std::string> literals, estimated, actual;
      for (std::size_t n = 0; n < rule.order.size(); ++n) {
        literals.push_back(std::to_string(rule.order[n] + 1) + "  " +
                           literal_to_string(c.body[rule.order[n]]));
        estimated.push_back(n < rule.estimated.size() ? format_estimate(rule.estimated[n]) : "-");
        auto st = session->prepare(rule.count_queries[n]);
        if (!st) return checked(st.status());
        Status status = (*st)->start(lowered.params);
        std::int64_t rows = 0;
        if (status && (*st)->step()) rows = (*st)->integer(0);
        if (status) status = (*st)->status();
        CRAMQ_RETURN_IF_ERROR(checked(status));
        actual.push_back(rows > kPrefixCountCap ? "> " + std::to_string(kPrefixCountCap)
                                                : std::to_string(rows));
      }
      std::size_t width = 7;
      for (const std::string& l : literals) width = std::max(width, l.size());
      auto pad = [](const std::string& text, std::size_t w, bool right) {
        const std::string fill(w > text.size() ? w - text.size() : 0, ' ');
        return right ? fill + text : text + fill;
      };
      out += "  " + pad("literal", width, false) + "  " + pad("estimated", 10, true) + "  " +
             pad("actual", 10, true) + "\n";
      for (std::size_t n = 0; n < literals.size(); ++n)
        out += "  " + pad(literals[n], width, false) + "  " + pad(estimated[n], 10, true) + "  " +
               pad(actual[n], 10, true) + "\n";
    }
    return out;
  }

  // Runs one statement of a run with the program's parameters; adds its rows written to `changes` and
  // its work to `work` when given.
  Status run_with_params(const std::string& sql, const std::vector<SqlParam>& params, std::int64_t* changes,
                         std::int64_t* work) {
    // Rounds of small statements may never reach SQLite's progress handler; check between them too.
    if (deadline.expired()) return checked(Status::internal("interrupted"));
    auto st = session->prepare(sql);
    if (!st) return checked(st.status());
    Status status = (*st)->start(params);
    while (status && (*st)->step()) {
    }
    if (status) status = (*st)->status();
    if (work) *work += (*st)->work();
    CRAMQ_RETURN_IF_ERROR(checked(status));
    if (changes) *changes = (*st)->changes();
    return Status::ok();
  }

  // A run's temp tables: the program's own terms, the CSV relations, the iteration driver's (every
  // CREATE TEMP of the lowered script). Before begin_reads() (sql_session.h); `cleanup` gets the
  // statements that drop them.
  Status setup_tables(const DatabaseTermCatalog& catalog, const LoweredProgram& lowered,
                      std::vector<std::string>& cleanup) {
    const SqlDialect& d = dialect();
    if (catalog.has_program_terms()) {
      cleanup.push_back("DROP VIEW IF EXISTS " + d.temp_table(kAllTermsView));
      cleanup.push_back("DROP VIEW IF EXISTS " + d.temp_table(kAllTermArgsView));
      cleanup.push_back(d.drop_temp_table(kProgramTermsTable));
      cleanup.push_back(d.drop_temp_table(kProgramTermArgsTable));
      CRAMQ_RETURN_IF_ERROR(exec(d.create_program_terms_table()));
      CRAMQ_RETURN_IF_ERROR(exec(d.create_program_term_args_table()));
      CRAMQ_RETURN_IF_ERROR(
          exec(std::string("CREATE TEMP VIEW ") + kAllTermsView +
               " AS SELECT term, kind, functor, arity, fval FROM terms UNION ALL SELECT term, "
               "kind, functor, arity, fval FROM " +
               d.temp_table(kProgramTermsTable)));
      CRAMQ_RETURN_IF_ERROR(
          exec(std::string("CREATE TEMP VIEW ") + kAllTermArgsView +
               " AS SELECT term, pos, arg FROM term_args UNION ALL SELECT term, pos, arg FROM " +
               d.temp_table(kProgramTermArgsTable)));
    }
    for (CsvData& c : csv) {
      // Without term columns a CSV's rows do not depend on the run's catalog: load them once, for the
      // engine's lifetime. Term columns may hold program-only ids, which are per run.
      if (!c.per_run() && c.loaded) continue;
      if (c.per_run()) cleanup.push_back(d.drop_temp_table(c.table()));
      CRAMQ_RETURN_IF_ERROR(exec(d.create_temp_table(c.table(), c.types)));
    }
    for (const std::string& t : lowered.cleanup)
      cleanup.push_back(d.drop_temp_table(t.substr(t.find('.') + 1)));
    for (const std::string& t : lowered.cleanup) (void)exec(d.drop_temp_table(t.substr(t.find('.') + 1)));
    for (const ScriptStep& step : lowered.script)
      for (const std::string& sql : step.statements)
        if (is_temp_ddl(sql)) CRAMQ_RETURN_IF_ERROR(exec(sql));
    return Status::ok();
  }

  // Fills a run's temp tables and runs its iteration driver (after setup_tables and begin_reads);
  // adds the work of the statements it runs to `work` when given.
  Status setup_rows(DatabaseTermCatalog& catalog, const LoweredProgram& lowered,
                    std::int64_t* work = nullptr) {
    const SqlDialect& d = dialect();
    if (catalog.has_program_terms()) {
      const std::string terms_insert = "INSERT INTO " + d.temp_table(kProgramTermsTable) + " VALUES (" +
                                       d.param(1) + ", " + d.param(2) + ", " + d.param(3) + ", " +
                                       d.param(4) + ", " + d.param(5) + ", ";
      const std::string args_insert = "INSERT INTO " + d.temp_table(kProgramTermArgsTable) + " VALUES (" +
                                      d.param(1) + ", " + d.param(2) + ", " + d.param(3) + ")";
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
        std::string fv = t.has_fval ? d.param(6) : "NULL";
        CRAMQ_RETURN_IF_ERROR(
            run_with_params(terms_insert + fv + ", " + d.param(7) + ")", ps, nullptr, nullptr));
        for (std::size_t i = 0; i < t.args.size(); ++i) {
          std::vector<SqlParam> ap(3);
          ap[0].i = t.id;
          ap[1].i = static_cast<std::int64_t>(i);
          ap[2].i = t.args[i];
          CRAMQ_RETURN_IF_ERROR(run_with_params(args_insert, ap, nullptr, nullptr));
        }
      }
    }
    for (CsvData& c : csv) {
      if (!c.per_run() && c.loaded) continue;
      CRAMQ_RETURN_IF_ERROR(checked(load_facts(*session, c, catalog)));
      c.loaded = !c.per_run();
    }
    for (const ScriptStep& step : lowered.script) {
      if (!step.loop) {
        for (const std::string& sql : step.statements)
          if (!is_temp_ddl(sql)) CRAMQ_RETURN_IF_ERROR(run_with_params(sql, lowered.params, nullptr, work));
        continue;
      }
      // Semi-naive rounds until no predicate of the component gained a row. Each round adds rows, and
      // there are finitely many, so this ends; the deadline bounds it in time.
      while (true) {
        std::int64_t added = 0;
        for (std::size_t i = 0; i < step.statements.size(); ++i) {
          std::int64_t changes = 0;
          CRAMQ_RETURN_IF_ERROR(run_with_params(step.statements[i], lowered.params, &changes, work));
          if (std::find(step.counted.begin(), step.counted.end(), i) != step.counted.end()) added += changes;
        }
        if (added == 0) break;
      }
    }
    return Status::ok();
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
  std::error_code ec;
  Result<std::unique_ptr<SqlSession>> session =
      database.backend() == store::Backend::kPostgres
          ? make_postgres_session(database.postgres_handle(), &impl->deadline)
          : make_sqlite_session(database.handle(), &impl->deadline);
  if (!session) return session.status().with_context(database.path());
  impl->session = std::move(*session);
  impl->shares.load(*impl->session);
  impl->statistics.load(*impl->session);
  impl->renderer = std::make_unique<ValueRenderer>(*impl->session, options.task_ids);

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

std::shared_ptr<const ParsedRules> QueryEngine::parsed_rules() const {
  if (!impl_->parsed_rules) impl_->parsed_rules = parse_rules(impl_->rules, impl_->library_dirs);
  return impl_->parsed_rules;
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
  DatabaseTermCatalog catalog(*impl_->session, impl_->shares);
  Status status;
  auto comp = impl_->compile_program(program, source_name, options, "", catalog, diagnostics, status);
  if (!status) return status;
  return dump_lowered(comp->lowered, impl_->dialect());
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
  DatabaseTermCatalog catalog(*impl_->session, impl_->shares);
  Status status;
  auto comp =
      impl_->compile_program(program, source_name, options, std::string(pass), catalog, diagnostics, status);
  if (!status) return status;
  return comp->dump;
}

Result<std::string> QueryEngine::explain(std::string_view program, std::string_view source_name,
                                         const RunOptions& options, std::vector<Diagnostic>* diagnostics) {
  DatabaseTermCatalog catalog(*impl_->session, impl_->shares);
  Status status;
  auto comp = impl_->compile_program(program, source_name, options, "", catalog, diagnostics, status, true);
  if (!status) return status;
  std::vector<std::string> cleanup;
  Impl& im = *impl_;
  im.deadline.stop();
  im.session->limit_memory(im.options.memory_limit_bytes);
  Status s = im.setup_tables(catalog, comp->lowered, cleanup);
  if (s) s = im.checked(im.session->begin_reads(im.options.timeout_seconds));
  if (s) s = im.setup_rows(catalog, comp->lowered);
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
      Result<std::string> plan = im.session->explain(sql, lowered.params);
      if (!plan)
        s = plan.status();
      else
        out += *plan;
    }
  }
  if (s) {
    if (!lowered.script.empty()) out += "-- query\n";
    Result<std::string> plan = im.session->explain(lowered.query, lowered.params);
    if (!plan)
      s = plan.status();
    else
      out += *plan;
  }
  if (s && !lowered.prefix_counts.empty()) {
    Result<std::string> orders = im.rule_orders(*comp);
    if (!orders)
      s = orders.status();
    else
      out += *orders;
  }
  im.session->end_reads();
  im.session->limit_memory(0);
  for (const std::string& c : cleanup) (void)im.exec(c);
  if (!s) return s;
  return out;
}

Result<QueryResult> QueryEngine::run(std::string_view program, std::string_view source_name,
                                     const RunOptions& options, std::vector<Diagnostic>* diagnostics) {
  Impl& im = *impl_;
  const auto run_start = std::chrono::steady_clock::now();
  // The run's transactions (sql_session.h): on SQLite one read transaction from the constants'
  // lookups to the answers' texts.
  (void)im.session->begin_run();
  struct EndRun {
    SqlSession& session;
    ~EndRun() { session.end_run(); }
  } end_run{*im.session};
  DatabaseTermCatalog catalog(*im.session, im.shares);
  Status status;
  auto comp = im.compile_program(program, source_name, options, "", catalog, diagnostics, status);
  if (!status) return status;
  im.deadline.start(im.options.timeout_seconds);
  im.session->limit_memory(im.options.memory_limit_bytes);
  std::vector<std::string> cleanup;
  QueryResult result;
  for (const Diagnostic& d : comp->diagnostics)
    if (d.severity != Diagnostic::Severity::kError) result.warnings.push_back(d);
  if (options.warn_unknown)
    for (Diagnostic& d : unknown_constant_warnings(*comp, *im.session))
      result.warnings.push_back(std::move(d));
  const LoweredProgram& lw = comp->lowered;
  Status s = im.setup_tables(catalog, lw, cleanup);
  if (s) s = im.checked(im.session->begin_reads(im.options.timeout_seconds));
  if (s) s = im.setup_rows(catalog, lw, &result.vm_steps);
  if (s) {
    result.columns.push_back("episode");
    for (const std::string& c : lw.columns) result.columns.push_back(c);
  }
  // Rows are taken as the database produces them; with a limit the statement stops after one more
  // row than is printed (which says that rows were cut off), so the work and the memory are those of
  // the printed rows, not of the whole answer.
  std::int64_t held = 0;  // bytes of the rows held, counted against the memory ceiling
  auto read_rows = [&](SqlStatement& st) -> Status {
    const std::int64_t max_bytes = im.options.memory_limit_bytes;
    while (st.step()) {
      if (options.limit > 0 && result.rows.size() == options.limit) {
        result.truncated = true;
        st.reset();
        return Status::ok();
      }
      std::vector<Value> row;
      row.reserve(1 + lw.column_types.size());
      for (std::size_t c = 0; c <= lw.column_types.size(); ++c) {
        Result<Value> value = im.renderer->render(st, static_cast<int>(c),
                                                  c == 0 ? Type::kEpisode : lw.column_types[c - 1], catalog);
        if (!value) return value.status().with_context("`" + result.columns[c] + "`");
        row.push_back(std::move(*value));
      }
      held += held_bytes(row);
      result.rows.push_back(std::move(row));
      if (max_bytes > 0 && result.rows.size() % 64 == 0 && held + im.session->memory_used() > max_bytes)
        return im.memory_exhausted();
    }
    return im.checked(st.status());
  };
  auto run_whole = [&]() -> Status {
    auto prepared = im.session->prepare(lw.query);
    if (!prepared) return im.checked(prepared.status());
    Status ran = im.checked((*prepared)->start(lw.params));
    if (ran) ran = read_rows(**prepared);
    result.vm_steps += (*prepared)->work();
    return ran;
  };
  if (s && !options.per_episode) {
    s = run_whole();
  } else if (s) {
    // Every relation of the lowered query names its episode column `ep` (lower.cpp), so the filter
    // needs no knowledge of the query's shape; the planners push it into the rules' subqueries.
    std::string query = lw.query;
    while (!query.empty() && (query.back() == ';' || std::isspace(static_cast<unsigned char>(query.back()))))
      query.pop_back();
    const std::string filtered = "SELECT * FROM (" + query +
                                 ") AS cramq_episode_run WHERE cramq_episode_run.ep = " +
                                 im.dialect().param(static_cast<int>(lw.params.size()) + 1);
    std::vector<std::int64_t> episodes;
    auto listed = im.session->prepare("SELECT episode FROM episodes ORDER BY episode");
    if (!listed) {
      s = im.checked(listed.status());
    } else {
      s = im.checked((*listed)->start({}));
      while (s && (*listed)->step()) episodes.push_back((*listed)->integer(0));
      if (s) s = im.checked((*listed)->status());
    }
    std::unique_ptr<SqlStatement> statement;
    if (s) {
      auto prepared = im.session->prepare(filtered);
      if (prepared)
        statement = std::move(*prepared);
      else
        s = im.checked(prepared.status());
    }
    std::vector<SqlParam> params = lw.params;
    params.emplace_back();
    // A statement's first evaluation reads the pages every evaluation needs (the schema, the indexes'
    // upper levels) into the cache: a dry run on no episode (ids are positive) puts that into the
    // shared part, instead of into the first episode's time. It also shows whether the planner
    // narrowed the query to the episode: then finding that no episode matches takes a few index
    // seeks; else (SQLite does not push the filter into a UNION of rules, for one) each evaluation
    // computes every episode's answers and keeps one's, and the query is evaluated once instead.
    if (s) {
      const auto dry_start = std::chrono::steady_clock::now();
      params.back().i = -1;
      s = im.checked(statement->start(params));
      while (s && statement->step()) {
      }
      if (s) s = im.checked(statement->status());
      const std::int64_t dry_work = statement->work();
      result.vm_steps += dry_work;
      const bool narrowed =
          dry_work > 0 ? dry_work <= options.max_dry_run_work : seconds_since(dry_start) <= kMaxDryRunSeconds;
      if (s && !narrowed) {
        statement.reset();
        result.evaluated_whole = true;
        s = run_whole();
        episodes.clear();
      }
    }
    result.shared_seconds = seconds_since(run_start);
    for (std::size_t e = 0; s && e < episodes.size() && !result.truncated; ++e) {
      SqlStatement& st = *statement;
      const auto episode_start = std::chrono::steady_clock::now();
      const std::size_t rows_before = result.rows.size();
      const std::int64_t work_before = st.work();
      params.back().i = episodes[e];
      s = im.checked(st.start(params));
      if (s) s = read_rows(st);
      // SQLite counts a statement's steps from its preparation on, in 32 bits.
      std::int64_t work = st.work() - work_before;
      if (work < 0) work += std::int64_t{1} << 32;
      result.vm_steps += work;
      result.episode_runs.push_back(
          EpisodeRun{episodes[e], seconds_since(episode_start), work, result.rows.size() - rows_before});
    }
  }
  im.session->end_reads();
  im.deadline.stop();
  im.session->limit_memory(0);
  for (const std::string& c : cleanup) (void)im.exec(c);
  if (!s) return s;
  std::sort(result.rows.begin(), result.rows.end(), row_less);
  return result;
}

}  // namespace cramq::datalog
