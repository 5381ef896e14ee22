// How a query's answers print, the same in `cramq query` and the repl (docs/cli.md, "Readable values"):
// tables for people (poses as `(x, y, z) yaw θ°`, times as `12.345s`, cells cut to the terminal's
// width), CSV/JSON/JSON Lines for programs (times as integer ns, poses as their seven numbers at full
// precision, keys in column order).
#pragma once

#include <cstddef>
#include <limits>
#include <ostream>

#include "conventions.h"
#include "cramq/datalog/engine.h"
#include "records.h"

namespace cramq::cli {

struct TableLayout {
  int precision = 3;        // decimals of pose positions (0..17)
  std::size_t columns = 0;  // cells cut (ending in `…`) so that a row fits this width; 0: never cut
  std::size_t max_rows = std::numeric_limits<std::size_t>::max();  // the rest as `… N more (:all)`
};

// The column names, a dashed rule and the rows, columns two spaces apart; no row count.
void print_answer_table(const datalog::QueryResult& result, const TableLayout& layout, std::ostream& out);

// One answer row as a record: numbers as numbers, times as integer ns (followed by `<column>_text`,
// `12.345s`, when `time_text`), a pose as {x, y, z, qx, qy, qz, qw}, null as null, the rest as text.
Record answer_record(const datalog::QueryResult& result, const std::vector<datalog::Value>& row,
                     bool time_text);

// kCsv (each column as text, times as integer ns; a column with poses followed by `p.x` … `p.qw`), kJson (`{"columns", "rows", "truncated"}`) or kJsonl
// (one row per line).
void print_answer_records(RecordFormat format, const datalog::QueryResult& result, bool time_text,
                          std::ostream& out);

}  // namespace cramq::cli
