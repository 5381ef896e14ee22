#include "query_command.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>

#include "answer_format.h"
#include "commands.h"
#include "cramq/btcpp/btcpp.h"
#include "cramq/core/text_file.h"
#include "cramq/datalog/engine.h"
#include "cramq/datalog/provenance.h"
#include "cramq/source/episode_source.h"
#include "cramq/store/database.h"
#include "cramq/store/inputs.h"
#include "exit_codes.h"
#include "records.h"

namespace cramq::cli {

int run_query(const QueryOptions& options, std::ostream& out, std::ostream& err) {
  const char* kPrefix = "cramq query: ";
  if (options.expression.empty() == options.file.empty() && options.predicate.empty()) {
    err << kPrefix << "give exactly one of -e QUERY or -f FILE.dl\n";
    return kExitBadInput;
  }
  auto resolved = resolve_record_format(options.records);
  if (!resolved) {
    err << kPrefix << resolved.status().message() << "\n";
    return kExitBadInput;
  }
  const RecordFormat format = *resolved;
  if (options.why && format != RecordFormat::kTable && format != RecordFormat::kJson) {
    err << kPrefix << "--why prints a table with its explanations, or JSON (--format table or json)\n";
    return kExitBadInput;
  }
  if (options.why_depth < 0) {
    err << kPrefix << "--why-depth must be 0 or more, got " << options.why_depth << "\n";
    return kExitBadInput;
  }
  std::string program = options.expression;
  std::string source = "<query>";
  if (!options.file.empty()) {
    auto text = read_text_file(options.file, "query file");
    if (!text) {
      err << kPrefix << text.status().message() << "\n";
      return exit_code_for(text.status());
    }
    program = std::move(*text);
    source = options.file;
  }
  // The database: one database file, or logs imported into a temporary one (store::open_inputs).
  std::vector<std::string> inputs = options.inputs;
  if (!options.db.empty()) inputs.insert(inputs.begin(), options.db);
  if (inputs.empty()) inputs.push_back(store::kDefaultDatabaseName);
  store::ImportOptions import_options;
  if (!options.map.empty()) {
    auto mapping = btcpp::load_mapping(options.map);
    if (!mapping) {
      err << kPrefix << mapping.status().message() << "\n";
      return kExitBadInput;
    }
    import_options.source.bt_mapping = *mapping;
  }
  auto opened = store::open_inputs(inputs, import_options);
  if (!opened) {
    err << kPrefix << opened.status().message() << "\n";
    return exit_code_for(opened.status());
  }
  if (!options.verbosity.quiet) {
    for (const std::string& w : opened->warnings)
      err << paint_diagnostics(options.colour_err, "warning: " + w) << "\n";
  }
  datalog::EngineOptions engine_options;
  engine_options.library_dirs = options.library_dirs;
  engine_options.load_library = !options.no_library;
  engine_options.timeout_seconds = options.timeout_seconds;
  if (options.memory_limit_mib >= 0) engine_options.memory_limit_bytes = options.memory_limit_mib << 20;
  engine_options.task_ids = options.task_ids;
  for (const std::string& f : options.facts) {
    std::size_t eq = f.find('=');
    if (eq == std::string::npos || eq == 0) {
      err << kPrefix << "--facts expects Name=file.csv, got `" << f << "`\n";
      return kExitBadInput;
    }
    engine_options.facts.push_back(datalog::FactsFile{f.substr(0, eq), f.substr(eq + 1)});
  }
  auto engine = datalog::QueryEngine::open(*opened->db, engine_options);
  if (!engine.is_ok()) {
    err << kPrefix << engine.status().message() << "\n";
    return exit_code_for(engine.status());
  }
  datalog::RunOptions run_options;
  run_options.limit = options.limit;
  run_options.warn_unknown = !options.no_warn_unknown;
  if (!options.predicate.empty()) run_options.predicate = options.predicate;
  auto written = [&](const Status& s) {
    if (s) return static_cast<int>(kExitOk);
    err << kPrefix << s.message() << "\n";
    return static_cast<int>(kExitFailure);
  };
  auto fail = [&](const Status& s) {
    // Diagnostics are already rendered, one per error; other errors get the prefix.
    if (s.code() == StatusCode::kInvalidArgument && s.message().find("error[E") != std::string::npos) {
      err << paint_diagnostics(options.colour_err, s.message()) << "\n";
    } else {
      err << kPrefix << s.message() << "\n";
    }
    return exit_code_for(s);
  };
  if (!options.dump_after.empty() || options.sql || options.explain) {
    Result<std::string> text = !options.dump_after.empty()
                                   ? (*engine)->dump_after(options.dump_after, program, source, run_options)
                               : options.sql ? (*engine)->compile_sql(program, source, run_options)
                                             : (*engine)->explain(program, source, run_options);
    if (!text.is_ok()) return fail(text.status());
    return written(write_output(options.records.output, out, [&](std::ostream& sink) {
      sink << *text;
      return Status::ok();
    }));
  }
  auto result = (*engine)->run(program, source, run_options);
  if (!result.is_ok()) return fail(result.status());
  if (!options.verbosity.quiet) {
    for (const auto& w : result->warnings) err << paint_diagnostics(options.colour_err, w.rendered);
  }
  const datalog::QueryResult& r = *result;
  if (options.verbosity.verbose) {
    err << "cramq query: " << r.rows.size() << (r.rows.size() == 1 ? " row" : " rows") << ", " << r.vm_steps
        << " SQLite VM steps\n";
  }
  TableLayout layout;
  layout.precision = options.precision;
  layout.columns = options.wide ? 0 : options.columns;
  auto print_table = [&layout](const datalog::QueryResult& answers, std::ostream& sink) {
    print_answer_table(answers, layout, sink);
    sink << "(" << answers.rows.size() << (answers.rows.size() == 1 ? " row" : " rows")
         << (answers.truncated ? ", more not shown (--limit)" : "") << ")\n";
  };
  std::optional<std::vector<datalog::Explanation>> explained;
  if (options.why) {
    datalog::WhyOptions why;
    why.depth = options.why_depth;
    if (!options.why_pattern.empty()) why.pattern = options.why_pattern;
    auto found = datalog::explain(**engine, *opened->db, program, source, run_options, r, why);
    if (!found.is_ok()) return fail(found.status());
    explained = std::move(*found);
  }
  return written(write_output(options.records.output, out, [&](std::ostream& sink) {
    if (explained) {
      if (format == RecordFormat::kJson) {
        sink << datalog::render_why_json(r, *explained);
      } else {
        print_table(r, sink);
        sink << "\n" << datalog::render_why_text(*explained);
      }
      return Status::ok();
    }
    if (format == RecordFormat::kTable) {
      print_table(r, sink);
    } else {
      print_answer_records(format, r, options.time_text, sink);
    }
    return Status::ok();
  }));
}

Command setup_query(CLI::App& app) {
  auto options = std::make_shared<QueryOptions>();
  Command command;
  CLI::App* sub = app.add_subcommand("query", "Answer a Datalog query over episodes (a database or logs)");
  sub->add_option("inputs", options->inputs,
                  "episodes.db, or .cramlog files / directories (default episodes.db)");
  sub->add_option("-e,--expression", options->expression, "the program or query text");
  sub->add_option("-f,--file", options->file, "a .dl program file");
  sub->add_option("--print", options->predicate, "print every row of this predicate");
  add_database_option(*sub, options->db, "The episode database (as the first input; default: episodes.db)");
  add_record_output(*sub, options->records);
  sub->add_option("--limit", options->limit, "print at most N rows");
  sub->add_option("--timeout", options->timeout_seconds, "stop a query running longer than S seconds");
  sub->add_option("--memory-limit", options->memory_limit_mib,
                  "stop a query whose memory passes MIB mebibytes (default 1024; 0: no ceiling)")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 40));
  sub->add_flag("--sql", options->sql, "print the generated SQL instead of answers");
  sub->add_flag("--explain", options->explain,
                "print the database's query plan (SQLite's EXPLAIN QUERY PLAN or PostgreSQL's EXPLAIN) "
                "instead of answers");
  sub->add_option("--dump-after", options->dump_after,
                  "print what a compiler pass produced (lex, parse, resolve, check, plan, lower)");
  sub->add_option("--map", options->map,
                  "goals and effects of behaviour-tree nodes for .btlog/.btdb inputs (docs/btcpp.md)");
  sub->add_option("--facts", options->facts, "load a relation from CSV: Name=file.csv (repeatable)");
  sub->add_option("-L,--lib,--library-dir", options->library_dirs,
                  "add a rule directory before the standard library (repeatable, in order)");
  sub->add_flag("--no-lib,--no-library", options->no_library, "do not load the standard library rules");
  CLI::Option* why = sub->add_option("--why", options->why_pattern,
                                     "explain each answer (or those matching PATTERN, e.g. 'Name(Cup1, _)')")
                         ->expected(0, 1);
  sub->add_option("--why-depth", options->why_depth, "rules deep below each answer to explain (default 4)");
  sub->add_flag("--ids", options->task_ids, "print tasks as row ids (Task#12) instead of their paths");
  sub->add_flag("--no-warn-unknown", options->no_warn_unknown,
                "do not warn about constants that occur in no episode");
  sub->add_option("--precision", options->precision, "Decimals of pose positions in tables (default: 3)")
      ->check(CLI::Range(0, 17));
  sub->add_flag("--wide", options->wide, "Do not cut table cells to the terminal's width");
  sub->add_flag("--time-text", options->time_text,
                "csv/json/jsonl: add a formatted `<column>_text` after each time");
  add_verbosity(*sub, options->verbosity);
  command.app = sub;
  command.run = [options, why](std::ostream& out, std::ostream& err) {
    options->why = why->count() > 0;
    const Terminal terminal = detect_terminal();
    options->colour_err = terminal.colour_err;
    // Tables are cut to the width of a terminal (COLUMNS, else the terminal's own), never in a file or a
    // pipe.
    const bool to_stdout = options->records.output.empty() || options->records.output == "-";
    options->columns = to_stdout && terminal.stdout_tty ? terminal.columns : 0;
    return run_query(*options, out, err);
  };
  return command;
}

}  // namespace cramq::cli
