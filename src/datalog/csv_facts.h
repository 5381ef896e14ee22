// `--facts Name=file.csv` (EngineOptions::facts): a CSV file read once at QueryEngine::open into
// constants, and copied into a temp table (table_names.h names it) when a run needs it.
//
// The relation name is the only text of a facts file that reaches SQL as an identifier; it must lex
// as one Capitalized identifier (the lexer's rule, nothing else), so that no name given on a command
// line can add SQL to a statement (#14 item 12). Field values only ever travel as bound parameters.
#pragma once

#include <string>
#include <vector>

#include "ast.h"
#include "cramq/core/status.h"
#include "cramq/datalog/engine.h"
#include "program.h"
#include "term_catalog.h"

namespace cramq::datalog {

struct CsvData {
  std::string name;
  std::string path;
  int arity = 0;
  std::vector<std::vector<Expr>> rows;
  std::vector<Type> types;  // per column (fact_column_type)
  bool loaded = false;      // its temp table holds the rows for the engine's lifetime

  // Term columns may hold ids made for one run (terms the database lacks): then the table is filled
  // for each run; otherwise once, for the engine's lifetime.
  bool per_run() const;
  // The temp table's name (csv_table_name of the relation's key).
  std::string table() const;
};

// Reads and parses `facts.path`: one fact per line, fields parsed as Datalog constants, `#` comment
// lines and one header row (every field a lowercase name) skipped. InvalidArgument for a relation name
// that is not one Capitalized identifier, a row with another number of fields than the first
// (`file:line: 3 fields, expected 2`), a field that is not a constant, or a file without facts;
// NotFound when it cannot be read.
Result<CsvData> read_facts(const FactsFile& facts);

// Inserts its rows into the temp table `data.table()` (created before: a run's temp-table DDL comes
// first, sql_session.h) in one savepoint, one prepared INSERT with bound values. Term fields become ids
// through `catalog` (program-only ids for terms the database lacks). The database's errors come back
// with its message.
Status load_facts(SqlSession& session, const CsvData& data, DatabaseTermCatalog& catalog);

}  // namespace cramq::datalog
