#include "query_command.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "cramq/btcpp/btcpp.h"
#include "cramq/core/display_text.h"
#include "cramq/core/text_file.h"
#include "cramq/datalog/engine.h"
#include "cramq/datalog/provenance.h"
#include "cramq/source/episode_source.h"
#include "cramq/store/database.h"
#include "cramq/store/inputs.h"
#include "exit_codes.h"
#include "records.h"

namespace cramq::cli {

namespace {

// Code points, not bytes: a cell's width on a terminal for the scripts in robot logs (no wide glyphs).
std::size_t display_width(const std::string& text) {
  const std::string shown = display_text(text);
  return static_cast<std::size_t>(std::count_if(
      shown.begin(), shown.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

// Cells are display_text: no terminal escapes, invalid UTF-8 as U+FFFD (#14 items 9, 13).
void print_table(const datalog::QueryResult& r, std::ostream& out) {
  std::vector<std::size_t> width(r.columns.size());
  for (std::size_t i = 0; i < r.columns.size(); ++i) width[i] = display_width(r.columns[i]);
  for (const auto& row : r.rows)
    for (std::size_t i = 0; i < row.size() && i < width.size(); ++i)
      width[i] = std::max(width[i], display_width(row[i].text));
  auto line = [&](const std::vector<std::string>& cells) {
    std::string s;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      s += display_text(cells[i]);
      if (i + 1 < cells.size()) s += std::string(width[i] - display_width(cells[i]) + 2, ' ');
    }
    out << s << "\n";
  };
  line(r.columns);
  std::vector<std::string> rule;
  for (std::size_t w : width) rule.push_back(std::string(w, '-'));
  line(rule);
  for (const auto& row : r.rows) {
    std::vector<std::string> cells;
    for (const auto& v : row) cells.push_back(v.text);
    line(cells);
  }
  out << "(" << r.rows.size() << (r.rows.size() == 1 ? " row" : " rows")
      << (r.truncated ? ", more not shown (--limit)" : "") << ")\n";
}

nlohmann::json row_object(const datalog::QueryResult& r, const std::vector<datalog::Value>& row) {
  nlohmann::json o = nlohmann::json::object();
  for (std::size_t i = 0; i < row.size() && i < r.columns.size(); ++i) {
    const datalog::Value& v = row[i];
    if (v.kind == datalog::ValueKind::kNull)
      o[r.columns[i]] = nullptr;
    else if (v.kind == datalog::ValueKind::kNumber)
      o[r.columns[i]] = v.number;
    else
      o[r.columns[i]] = valid_utf8(v.text);  // nlohmann throws on invalid UTF-8 (#14 item 9)
  }
  return o;
}

}  // namespace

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
    switch (format) {
      case RecordFormat::kTable:
        print_table(r, sink);
        break;
      case RecordFormat::kCsv:
        for (std::size_t i = 0; i < r.columns.size(); ++i)
          sink << (i ? "," : "") << csv_field(valid_utf8(r.columns[i]));
        sink << "\n";
        for (const auto& row : r.rows) {
          for (std::size_t i = 0; i < row.size(); ++i)
            sink << (i ? "," : "") << csv_field(valid_utf8(row[i].text));
          sink << "\n";
        }
        break;
      case RecordFormat::kJson: {
        nlohmann::json doc;
        doc["columns"] = r.columns;
        doc["rows"] = nlohmann::json::array();
        for (const auto& row : r.rows) doc["rows"].push_back(row_object(r, row));
        doc["truncated"] = r.truncated;
        sink << doc.dump(2) << "\n";
        break;
      }
      case RecordFormat::kJsonl:
        for (const auto& row : r.rows) sink << row_object(r, row).dump() << "\n";
        break;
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
  sub->add_flag("--explain", options->explain, "print SQLite's query plan instead of answers");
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
  add_verbosity(*sub, options->verbosity);
  command.app = sub;
  command.run = [options, why](std::ostream& out, std::ostream& err) {
    options->why = why->count() > 0;
    options->colour_err = detect_terminal().colour_err;
    return run_query(*options, out, err);
  };
  return command;
}

}  // namespace cramq::cli
