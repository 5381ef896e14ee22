// `cramq diff A B`: compare two episodes, or the episodes of two databases / log directories.
#pragma once

#include <cstddef>
#include <ostream>
#include <string>

#include "command.h"
#include "conventions.h"

namespace cramq::cli {

struct DiffOptions {
  std::string a;  // episode (UUID, prefix, name), log file, database or directory
  std::string b;
  std::string db;    // the database episodes are looked up in; default episodes.db
  std::string db_b;  // B's database when it is another one; default: db
  std::string duration_threshold = "50%,0.5s";
  std::string fail_on = "all";  // categories that make the exit status 1
  bool json = false;            // --json, the old spelling of --format json
  RecordOutput records;         // table: text; json: the report; csv/jsonl: one record per difference
  Verbosity verbosity;          // -q: nothing on `out`, the exit status says it (as `diff -q`)
  bool colour = false;          // colour the text's categories
  bool wide = false;            // --wide: never cut the text's lines
  std::size_t columns = 0;      // the text's lines cut (ending in `…`) to this width; 0: never
};

int run_diff(const DiffOptions& options, std::ostream& out, std::ostream& err);

}  // namespace cramq::cli
