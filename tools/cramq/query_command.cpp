#include "query_command.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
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

namespace cramq::cli {

namespace {

// Valid UTF-8 (#14 item 9); quoted when it holds a separator, a quote or a line break.
std::string csv_field(const std::string& text) {
  const std::string s = valid_utf8(text);
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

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
  if (options.format != "table" && options.format != "csv" && options.format != "json" &&
      options.format != "jsonl") {
    err << kPrefix << "unknown --format `" << options.format << "` (table, csv, json, jsonl)\n";
    return kExitBadInput;
  }
  if (options.why && options.format != "table" && options.format != "json") {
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
  for (const std::string& w : opened->warnings) err << "warning: " << w << "\n";
  datalog::EngineOptions engine_options;
  engine_options.library_dirs = options.library_dirs;
  engine_options.load_library = !options.no_library;
  engine_options.timeout_seconds = options.timeout_seconds;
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
  auto fail = [&](const Status& s) {
    // Diagnostics are already rendered, one per error; other errors get the prefix.
    if (s.code() == StatusCode::kInvalidArgument && s.message().find("error[E") != std::string::npos) {
      err << s.message() << "\n";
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
    out << *text;
    return kExitOk;
  }
  auto result = (*engine)->run(program, source, run_options);
  if (!result.is_ok()) return fail(result.status());
  for (const auto& w : result->warnings) err << w.rendered;
  const datalog::QueryResult& r = *result;
  if (options.why) {
    datalog::WhyOptions why;
    why.depth = options.why_depth;
    if (!options.why_pattern.empty()) why.pattern = options.why_pattern;
    auto explained = datalog::explain(**engine, *opened->db, program, source, run_options, r, why);
    if (!explained.is_ok()) return fail(explained.status());
    if (options.format == "json") {
      out << datalog::render_why_json(r, *explained);
    } else {
      print_table(r, out);
      out << "\n" << datalog::render_why_text(*explained);
    }
    return kExitOk;
  }
  if (options.format == "table") {
    print_table(r, out);
  } else if (options.format == "csv") {
    for (std::size_t i = 0; i < r.columns.size(); ++i) out << (i ? "," : "") << csv_field(r.columns[i]);
    out << "\n";
    for (const auto& row : r.rows) {
      for (std::size_t i = 0; i < row.size(); ++i) out << (i ? "," : "") << csv_field(row[i].text);
      out << "\n";
    }
  } else if (options.format == "json") {
    nlohmann::json doc;
    doc["columns"] = r.columns;
    doc["rows"] = nlohmann::json::array();
    for (const auto& row : r.rows) doc["rows"].push_back(row_object(r, row));
    doc["truncated"] = r.truncated;
    out << doc.dump(2) << "\n";
  } else {
    for (const auto& row : r.rows) out << row_object(r, row).dump() << "\n";
  }
  return kExitOk;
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
  sub->add_option("--format", options->format, "table (default), csv, json, jsonl");
  sub->add_option("--limit", options->limit, "print at most N rows");
  sub->add_option("--timeout", options->timeout_seconds, "stop a query running longer than S seconds");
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
  sub->add_flag("--no-warn-unknown", options->no_warn_unknown,
                "do not warn about constants that occur in no episode");
  command.app = sub;
  command.run = [options, why](std::ostream& out, std::ostream& err) {
    options->why = why->count() > 0;
    return run_query(*options, out, err);
  };
  return command;
}

}  // namespace cramq::cli
