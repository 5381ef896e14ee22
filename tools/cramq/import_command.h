// `cramq import LOG|DIR... [-d episodes.db] [--replace]`: episode logs into the database.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "command.h"
#include "conventions.h"

namespace cramq::cli {

struct ImportOptions {
  std::vector<std::string> inputs;       // log files and directories (their *.cramlog files)
  std::string database = "episodes.db";  // store::kDefaultDatabaseName
  bool replace = false;                  // re-import episodes whose UUID is already present
  bool compact = false;                  // VACUUM at the end (Database::compact)
  bool progress = false;                 // draw a progress bar on `err` (setup: only when stderr is a tty)
  // A second thread decodes each log while this one writes SQLite (store::ImportOptions::decode_thread).
  // Off by default: decoding is a few percent of an import, and on this 2-core machine the hand-over
  // costs about as much as it saves (docs/performance.md, "Many logs in one process").
  bool decode_thread = false;
  std::string map;       // behaviour-tree goals and effects (docs/btcpp.md); "" = none
  Verbosity verbosity;   // -q: errors only; -v: a line per episode
  RecordOutput records;  // csv/json/jsonl: one record per log or episode on `out`, instead of the lines
};

// One summary line on `out` ("3 imported, 100 already present, 0 failed; database episodes.db"), with
// -v one line per episode before it ("imported", "already present", "replaced"); warnings and errors
// on `err`. A database this run created and left empty (every log failed) is removed again. Exit: 0 when
// every log is in the database (truncated ones included, with a warning); 2 when any input was missing,
// unreadable or damaged (the others are still imported); 3 when the database failed (I/O, lock timeout).
int run_import(const ImportOptions& options, std::ostream& out, std::ostream& err);

}  // namespace cramq::cli
