#include "cramq/datalog/engine.h"

#include <sqlite3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "compiler.h"
#include "cramq/core/term.h"
#include "cramq/core/time.h"
#include "cramq/store/database.h"
#include "lexer.h"
#include "median_aggregate.h"
#include "parser.h"
#include "pose_functions.h"
#include "sql_dialect.h"
#include "term_catalog.h"

namespace cramq::datalog {

namespace fs = std::filesystem;

std::string render_diagnostics(const std::vector<Diagnostic>& diagnostics) {
  std::string s;
  for (const Diagnostic& d : diagnostics) s += d.rendered;
  return s;
}

namespace {

bool read_file(const std::string& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  out = ss.str();
  return true;
}

// The first three words of a statement (`INSERT INTO temp.cramq_n_Even_1`), to name it in --explain.
std::string statement_head(const std::string& sql) {
  std::size_t end = 0;
  for (int words = 0; words < 3 && end != std::string::npos; ++words) end = sql.find(' ', end + 1);
  return sql.substr(0, end);
}

// Binds one compiled parameter to position `idx` (1-based).
void bind_param(sqlite3_stmt* st, int idx, const SqlParam& p) {
  if (p.kind == SqlParam::Kind::kInt)
    sqlite3_bind_int64(st, idx, p.i);
  else if (p.kind == SqlParam::Kind::kReal)
    sqlite3_bind_double(st, idx, p.d);
  else
    sqlite3_bind_text(st, idx, p.s.c_str(), static_cast<int>(p.s.size()), SQLITE_TRANSIENT);
}

// Binds a program's parameters to a statement of it: ?1..?N, as many as the statement uses (the
// statements of one program share one parameter list, and each uses a prefix of it).
void bind_params(sqlite3_stmt* st, const std::vector<SqlParam>& params) {
  const int count = sqlite3_bind_parameter_count(st);
  for (int idx = 1; idx <= count && idx <= static_cast<int>(params.size()); ++idx)
    bind_param(st, idx, params[static_cast<std::size_t>(idx - 1)]);
}

// Reads allowed everywhere; writes only to the temp schema, where the iteration driver works.
int authorize(void*, int action, const char* a1, const char*, const char* db, const char*) {
  switch (action) {
    case SQLITE_SELECT:
    case SQLITE_READ:
    case SQLITE_FUNCTION:
    case SQLITE_RECURSIVE:
    case SQLITE_CREATE_TEMP_TABLE:
    case SQLITE_CREATE_TEMP_VIEW:
    case SQLITE_CREATE_TEMP_INDEX:
    case SQLITE_DROP_TEMP_TABLE:
    case SQLITE_DROP_TEMP_VIEW:
    case SQLITE_DROP_TEMP_INDEX:
    case SQLITE_TRANSACTION:  // a run's read transaction; the main schema stays read-only
    case SQLITE_SAVEPOINT:    // batches the CSV rows into temp tables within it
      return SQLITE_OK;
    case SQLITE_INSERT:
    case SQLITE_DELETE:
    case SQLITE_UPDATE:
      if (db && std::string(db) == "temp") return SQLITE_OK;
      return SQLITE_DENY;
    case SQLITE_PRAGMA:
      // Only the schema-free read the engine itself uses for its sanity check.
      if (a1 && std::string(a1) == "user_version") return SQLITE_OK;
      return SQLITE_DENY;
    default:
      return SQLITE_DENY;
  }
}

struct Deadline {
  std::chrono::steady_clock::time_point end;
  bool active = false;
  bool fired = false;
};

int progress(void* p) {
  auto* d = static_cast<Deadline*>(p);
  if (d->active && std::chrono::steady_clock::now() > d->end) {
    d->fired = true;
    return 1;
  }
  return 0;
}

// One CSV line -> fields, splitting at commas outside quotes and parentheses (terms contain commas).
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    char c = line[i];
    if (quoted) {
      cur += c;
      if (c == '\\' && i + 1 < line.size())
        cur += line[++i];
      else if (c == '"')
        quoted = false;
      continue;
    }
    if (c == '"') quoted = true;
    if (c == '(') ++depth;
    if (c == ')') --depth;
    if (c == ',' && depth == 0) {
      out.push_back(cur);
      cur.clear();
      continue;
    }
    cur += c;
  }
  out.push_back(cur);
  for (std::string& f : out) {
    while (!f.empty() && (f.back() == ' ' || f.back() == '\r' || f.back() == '\t')) f.pop_back();
    while (!f.empty() && (f.front() == ' ' || f.front() == '\t')) f.erase(f.begin());
  }
  return out;
}

// The first column of the first row of `sql`; nothing when it cannot be run (not a database).
std::optional<int> query_int(sqlite3* db, const char* sql) {
  sqlite3_stmt* st = nullptr;
  std::optional<int> value;
  if (sqlite3_prepare_v2(db, sql, -1, &st, nullptr) == SQLITE_OK) {
    value = 0;
    if (sqlite3_step(st) == SQLITE_ROW) value = sqlite3_column_int(st, 0);
  }
  sqlite3_finalize(st);
  return value;
}

}  // namespace

struct CsvData {
  std::string name;
  std::string path;
  int arity = 0;
  std::vector<std::vector<Expr>> rows;
  std::vector<Type> types;  // per column (fact_column_type)
  bool loaded = false;      // its temp table holds the rows for the engine's lifetime
};

struct QueryEngine::Impl {
  sqlite3* db = nullptr;
  EngineOptions options;
  std::vector<std::string> library_dirs;
  std::vector<NamedText> rules;                     // library files, then load_rules() texts
  std::shared_ptr<const ParsedRules> parsed_rules;  // `rules` parsed; reset whenever they change
  std::vector<CsvData> csv;
  std::unique_ptr<SqlDialect> dialect = make_sqlite_dialect();
  Deadline deadline;
  // Rendered values by id, for the engine's lifetime (an id's text never changes). Node-based, so the
  // references render() copies from stay valid.
  std::unordered_map<std::int64_t, std::string> episode_names;
  std::unordered_map<std::int64_t, std::string> term_texts;
  ColumnShares shares;

  // Rendering answers looks up one term, pose or episode name per distinct value: thousands per run,
  // so the statements are prepared once.
  sqlite3_stmt* term_lookup = nullptr;
  sqlite3_stmt* pose_lookup = nullptr;
  sqlite3_stmt* episode_lookup = nullptr;

  sqlite3_stmt* cached(sqlite3_stmt*& st, const char* sql) {
    if (!st) sqlite3_prepare_v2(db, sql, -1, &st, nullptr);
    return st;
  }

  ~Impl() {
    sqlite3_finalize(term_lookup);
    sqlite3_finalize(pose_lookup);
    sqlite3_finalize(episode_lookup);
    if (db) {
      unregister_pose_functions(db);
      sqlite3_close_v2(db);
    }
  }

  Status exec(const std::string& sql) {
    char* msg = nullptr;
    int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &msg);
    std::string m = msg ? msg : "";
    sqlite3_free(msg);
    if (rc != SQLITE_OK) return sql_error(rc, m);
    return Status::ok();
  }

  Status sql_error(int rc, const std::string& message) {
    if (rc == SQLITE_INTERRUPT && deadline.fired) {
      return Status::timeout("query timed out after " + format_float(options.timeout_seconds) +
                             " s (raise it with --timeout)");
    }
    return Status::internal("SQLite: " + message);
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
    auto comp = compile(input(program, source_name, run_options, stop_after), &catalog, dialect.get());
    if (diagnostics) *diagnostics = comp->diagnostics;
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
        std::string m = sqlite3_errmsg(db);
        sqlite3_finalize(st);
        return sql_error(rc, m + " in: " + sql.substr(0, 200));
      }
      bind_params(st, params);
      rc = sqlite3_step(st);
      while (rc == SQLITE_ROW) rc = sqlite3_step(st);
      if (vm_steps) *vm_steps += sqlite3_stmt_status(st, SQLITE_STMTSTATUS_VM_STEP, 0);
      sqlite3_finalize(st);
      if (rc != SQLITE_DONE) return sql_error(rc, sqlite3_errmsg(db));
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
      const bool per_run = std::find(c.types.begin(), c.types.end(), Type::kTerm) != c.types.end();
      if (!per_run && c.loaded) continue;
      std::string key = PredicateDef::key_of(c.name, false, static_cast<std::size_t>(c.arity));
      std::string table;
      for (char ch : key) table += (ch == '/') ? '_' : ch;
      table = "cramq_csv_" + table;
      if (per_run) cleanup.push_back("DROP TABLE IF EXISTS temp." + table);
      CRAMQ_RETURN_IF_ERROR(exec(dialect->create_temp_table(table, c.arity)));
      CRAMQ_RETURN_IF_ERROR(load_csv(c, table, const_cast<SqliteTermCatalog&>(catalog)));
      c.loaded = !per_run;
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
        if (deadline.active && std::chrono::steady_clock::now() > deadline.end) {
          deadline.fired = true;
          return sql_error(SQLITE_INTERRUPT, "interrupted");
        }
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

  // The rows of `c` into temp.`table`, in one transaction, through one prepared INSERT.
  Status load_csv(const CsvData& c, const std::string& table, SqliteTermCatalog& catalog) {
    std::string ins = "INSERT INTO temp." + table + " VALUES (0";
    for (int i = 0; i < c.arity; ++i) ins += ", ?" + std::to_string(i + 1);
    ins += ")";
    sqlite3_stmt* st = nullptr;
    int rc = sqlite3_prepare_v2(db, ins.c_str(), -1, &st, nullptr);
    if (rc != SQLITE_OK) {
      std::string m = sqlite3_errmsg(db);
      sqlite3_finalize(st);
      return sql_error(rc, m);
    }
    // A savepoint, not BEGIN: a run holds its read transaction open (QueryEngine::run).
    CRAMQ_RETURN_IF_ERROR(exec("SAVEPOINT cramq_csv"));
    for (const auto& row : c.rows) {
      for (std::size_t i = 0; i < row.size(); ++i) {
        bind_param(st, static_cast<int>(i + 1), csv_value(row[i], c.types[i], catalog));
      }
      rc = sqlite3_step(st);
      sqlite3_reset(st);
      if (rc != SQLITE_DONE) {
        std::string m = sqlite3_errmsg(db);
        sqlite3_finalize(st);
        (void)exec("ROLLBACK TO cramq_csv; RELEASE cramq_csv");
        return sql_error(rc, m);
      }
    }
    sqlite3_finalize(st);
    return exec("RELEASE cramq_csv");
  }

  // A CSV field as the SQL value of its column's type.
  static SqlParam csv_value(const Expr& e, Type type, SqliteTermCatalog& catalog) {
    SqlParam p;
    if (type == Type::kString) {
      p.kind = SqlParam::Kind::kText;
      p.s = e.name;
    } else if ((type == Type::kNumber || type == Type::kTime) && e.kind == ExprKind::kFloat) {
      p.kind = SqlParam::Kind::kReal;
      p.d = e.fval;
    } else if (type == Type::kNumber || type == Type::kTime) {
      p.i = e.ival;
    } else {
      p.i = catalog.id(e);
    }
    return p;
  }

  // SQLite's EXPLAIN QUERY PLAN of one statement, one line per plan node, indented by depth.
  Result<std::string> plan_of(const std::string& statement, const std::vector<SqlParam>& params) {
    sqlite3_stmt* st = nullptr;
    std::string sql = "EXPLAIN QUERY PLAN " + statement;
    int rc = sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr);
    if (rc != SQLITE_OK) {
      std::string m = sqlite3_errmsg(db);
      sqlite3_finalize(st);
      return sql_error(rc, m);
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

  const std::string& term_text(std::int64_t id, const SqliteTermCatalog& catalog) {
    if (const std::string* t = catalog.text(id)) return *t;
    auto it = term_texts.find(id);
    if (it != term_texts.end()) return it->second;
    std::string text;
    sqlite3_stmt* st = nullptr;
    if (id < 0) {
      st = cached(pose_lookup, "SELECT x, y, z, qw, qx, qy, qz FROM poses WHERE pose = ?1");
      sqlite3_bind_int64(st, 1, -id);
      if (sqlite3_step(st) == SQLITE_ROW) {
        Pose p;
        p.position = Eigen::Vector3d(sqlite3_column_double(st, 0), sqlite3_column_double(st, 1),
                                     sqlite3_column_double(st, 2));
        p.orientation = Eigen::Quaterniond(sqlite3_column_double(st, 3), sqlite3_column_double(st, 4),
                                           sqlite3_column_double(st, 5), sqlite3_column_double(st, 6));
        text = Term::pose(p).to_string();
      } else {
        text = "Pose#" + std::to_string(-id);
      }
    } else {
      st = cached(term_lookup, "SELECT text FROM terms WHERE term = ?1");
      sqlite3_bind_int64(st, 1, id);
      if (sqlite3_step(st) == SQLITE_ROW) {
        text = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
      } else {
        text = "Term#" + std::to_string(id);
      }
    }
    sqlite3_reset(st);
    return term_texts.emplace(id, std::move(text)).first->second;
  }

  const std::string& episode_name(std::int64_t id) {
    static const std::string kNoEpisode = "-";
    if (id == 0) return kNoEpisode;
    auto it = episode_names.find(id);
    if (it != episode_names.end()) return it->second;
    std::string name = "Episode#" + std::to_string(id);
    sqlite3_stmt* st = cached(episode_lookup, "SELECT name FROM episodes WHERE episode = ?1");
    sqlite3_bind_int64(st, 1, id);
    if (sqlite3_step(st) == SQLITE_ROW) name = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
    sqlite3_reset(st);
    return episode_names.emplace(id, std::move(name)).first->second;
  }

  Value render(sqlite3_stmt* st, int col, Type type, const SqliteTermCatalog& catalog) {
    Value v;
    int sqltype = sqlite3_column_type(st, col);
    if (sqltype == SQLITE_NULL) return v;
    v.id = sqlite3_column_int64(st, col);
    v.number = sqlite3_column_double(st, col);
    switch (type) {
      case Type::kEpisode:
        v.kind = ValueKind::kEpisode;
        v.text = episode_name(v.id);
        break;
      case Type::kTerm:
      case Type::kUnknown:
        v.kind = v.id < 0 ? ValueKind::kPose : ValueKind::kTerm;
        v.text = term_text(v.id, catalog);
        break;
      case Type::kTime:
        v.kind = ValueKind::kTime;
        if (sqltype == SQLITE_FLOAT) v.id = static_cast<std::int64_t>(std::llround(v.number));
        v.text = format_time(v.id);
        break;
      case Type::kNumber:
        v.kind = ValueKind::kNumber;
        if (sqltype == SQLITE_INTEGER) {
          v.text = std::to_string(v.id);
        } else {
          v.text = format_float(v.number);
        }
        break;
      case Type::kTask:
        v.kind = ValueKind::kTask;
        v.text = "Task#" + std::to_string(v.id);
        break;
      case Type::kFailure:
        v.kind = ValueKind::kFailure;
        v.text = "Failure#" + std::to_string(v.id);
        break;
      case Type::kString:
        v.kind = ValueKind::kString;
        v.text = reinterpret_cast<const char*>(sqlite3_column_text(st, col));
        break;
    }
    return v;
  }
};

QueryEngine::QueryEngine(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
QueryEngine::~QueryEngine() = default;

std::vector<std::string> QueryEngine::pass_names() {
  return pass_names_in_order();
}

Result<std::unique_ptr<QueryEngine>> QueryEngine::open(const std::string& db_path,
                                                       const EngineOptions& options) {
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  std::error_code ec;
  if (!fs::exists(db_path, ec)) return Status::not_found(db_path + ": no such database");
  int rc = sqlite3_open_v2(db_path.c_str(), &impl->db, SQLITE_OPEN_READONLY, nullptr);
  if (rc != SQLITE_OK) {
    std::string m = impl->db ? sqlite3_errmsg(impl->db) : "cannot open";
    return Status::io_error(db_path + ": " + m);
  }
  sqlite3_db_config(impl->db, SQLITE_DBCONFIG_DEFENSIVE, 1, nullptr);
  sqlite3_extended_result_codes(impl->db, 1);
  sqlite3_exec(impl->db, kReadConnectionSettings, nullptr, nullptr, nullptr);
  std::optional<int> tables = query_int(impl->db,
                                        "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name IN "
                                        "('tasks', 'terms', 'occasions', 'poses', 'task_closure')");
  if (!tables) return Status::invalid_argument(db_path + ": not an SQLite database");
  if (*tables != 5) return Status::invalid_argument(db_path + ": not a cramq database (no episode tables)");
  // The compiled SQL reads the current schema's columns (designator_values.episode since version 2).
  const int version = query_int(impl->db, "PRAGMA user_version").value_or(0);
  if (version < store::kSchemaVersion)
    return Status::not_supported(db_path + ": database schema version " + std::to_string(version) +
                                 " is older than this cramq (" + std::to_string(store::kSchemaVersion) +
                                 ") and cannot be upgraded; re-import the logs into a new file");
  impl->shares.load(impl->db);
  sqlite3_set_authorizer(impl->db, authorize, nullptr);
  sqlite3_progress_handler(impl->db, 10000, progress, &impl->deadline);
  CRAMQ_RETURN_IF_ERROR(register_pose_functions(impl->db));
  CRAMQ_RETURN_IF_ERROR(register_median_aggregate(impl->db));

  impl->library_dirs = options.library_dirs;
  if (impl->library_dirs.empty()) {
#ifdef CRAMQ_DATALOG_SOURCE_LIB
    impl->library_dirs.push_back(CRAMQ_DATALOG_SOURCE_LIB);
#endif
#ifdef CRAMQ_DATALOG_INSTALL_LIB
    impl->library_dirs.push_back(CRAMQ_DATALOG_INSTALL_LIB);
#endif
  }
  if (options.load_library) {
    // The first library directory that exists provides the default rules.
    for (const std::string& dir : impl->library_dirs) {
      if (!fs::is_directory(dir, ec)) continue;
      std::vector<std::string> files;
      for (const auto& entry : fs::directory_iterator(dir, ec))
        if (entry.path().extension() == ".dl") files.push_back(entry.path().string());
      std::sort(files.begin(), files.end());
      for (const std::string& f : files) {
        NamedText t;
        t.name = f;
        t.library = true;
        if (!read_file(f, t.text)) return Status::io_error(f + ": cannot read");
        impl->rules.push_back(std::move(t));
      }
      break;
    }
  }
  for (const FactsFile& facts : options.facts) {
    CsvData data;
    data.name = facts.predicate;
    data.path = facts.path;
    if (facts.predicate.empty() || !(facts.predicate[0] >= 'A' && facts.predicate[0] <= 'Z'))
      return Status::invalid_argument("--facts " + facts.predicate + "=" + facts.path +
                                      ": the relation name must be Capitalized");
    std::string text;
    if (!read_file(facts.path, text)) return Status::not_found(facts.path + ": cannot read facts file");
    std::istringstream lines(text);
    std::string line;
    int line_no = 0;
    SourceSet sources;
    while (std::getline(lines, line)) {
      ++line_no;
      if (line.empty() || line == "\r" || line[0] == '#') continue;
      std::vector<std::string> fields = split_csv(line);
      if (data.arity == 0) {
        data.arity = static_cast<int>(fields.size());
        // A header row: every field a lowercase name (a constant is never lowercase).
        bool header = std::all_of(fields.begin(), fields.end(), [](const std::string& f) {
          return !f.empty() && f[0] >= 'a' && f[0] <= 'z';
        });
        if (header) continue;
      }
      if (static_cast<int>(fields.size()) != data.arity)
        return Status::invalid_argument(facts.path + ":" + std::to_string(line_no) + ": " +
                                        std::to_string(fields.size()) + " fields, expected " +
                                        std::to_string(data.arity));
      std::vector<Expr> row;
      for (const std::string& f : fields) {
        int src = sources.add(facts.path, f);
        DiagnosticSink sink(sources);
        std::vector<Token> tokens = lex(src, sources.get(src).text, sink);
        std::optional<Expr> e = sink.has_errors() ? std::nullopt : parse_constant(tokens, sink);
        if (!e) {
          std::string why =
              sink.diagnostics().empty() ? "not a constant" : sink.diagnostics().front().message;
          return Status::invalid_argument(facts.path + ":" + std::to_string(line_no) + ": field `" + f +
                                          "`: " + why);
        }
        row.push_back(*e);
      }
      data.rows.push_back(std::move(row));
    }
    if (data.arity == 0) return Status::invalid_argument(facts.path + ": no facts");
    for (int i = 0; i < data.arity; ++i) {
      std::vector<const Expr*> column;
      for (const auto& row : data.rows) column.push_back(&row[static_cast<std::size_t>(i)]);
      data.types.push_back(fact_column_type(column));
    }
    impl->csv.push_back(std::move(data));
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
  std::string text;
  if (!read_file(path, text)) return Status::not_found(path + ": cannot read rule file");
  return load_rules(text, path, diagnostics);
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
  impl_->deadline.active = false;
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
  im.deadline.fired = false;
  im.deadline.active = im.options.timeout_seconds > 0;
  im.deadline.end = std::chrono::steady_clock::now() +
                    std::chrono::microseconds(static_cast<long long>(im.options.timeout_seconds * 1e6));
  std::vector<std::string> cleanup;
  QueryResult result;
  for (const Diagnostic& d : comp->diagnostics)
    if (d.severity != Diagnostic::Severity::kError) result.warnings.push_back(d);
  Status s = im.setup(catalog, comp->lowered, cleanup, &result.vm_steps);
  const LoweredProgram& lw = comp->lowered;
  if (s) {
    sqlite3_stmt* st = nullptr;
    int rc = sqlite3_prepare_v2(im.db, lw.query.c_str(), -1, &st, nullptr);
    if (rc != SQLITE_OK) {
      s = im.sql_error(rc, sqlite3_errmsg(im.db));
    } else {
      bind_params(st, lw.params);
      result.columns.push_back("episode");
      for (const std::string& c : lw.columns) result.columns.push_back(c);
      while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
        std::vector<Value> row;
        row.reserve(1 + lw.column_types.size());
        row.push_back(im.render(st, 0, Type::kEpisode, catalog));
        for (std::size_t c = 0; c < lw.column_types.size(); ++c)
          row.push_back(im.render(st, static_cast<int>(c + 1), lw.column_types[c], catalog));
        result.rows.push_back(std::move(row));
      }
      if (rc != SQLITE_DONE) s = im.sql_error(rc, sqlite3_errmsg(im.db));
      result.vm_steps += sqlite3_stmt_status(st, SQLITE_STMTSTATUS_VM_STEP, 0);
      sqlite3_finalize(st);
    }
  }
  im.deadline.active = false;
  for (const std::string& c : cleanup) (void)im.exec(c);
  if (!s) return s;
  std::sort(
      result.rows.begin(), result.rows.end(), [](const std::vector<Value>& a, const std::vector<Value>& b) {
        for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
          // Numbers and times sort by value, everything else by text.
          bool numeric =
              (a[i].kind == ValueKind::kTime || a[i].kind == ValueKind::kNumber) && a[i].kind == b[i].kind;
          if (numeric && a[i].number != b[i].number) return a[i].number < b[i].number;
          if (!numeric && a[i].text != b[i].text) return a[i].text < b[i].text;
        }
        return false;
      });
  if (options.limit > 0 && result.rows.size() > options.limit) {
    result.rows.resize(options.limit);
    result.truncated = true;
  }
  return result;
}

}  // namespace cramq::datalog
