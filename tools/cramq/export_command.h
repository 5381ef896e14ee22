// `cramq export [DB | -d DB] [-o FILE] [--no-poses]`: the database's facts as Prolog clauses
// (docs/prolog-export.md). Prolog is the only format; `--prolog` names it and may be left out.
#pragma once

#include <ostream>
#include <string>

#include "conventions.h"

namespace cramq::cli {

struct ExportOptions {
  std::string database = "episodes.db";
  std::string db;       // -d: wins over the positional database
  bool prolog = false;  // the only format so far: accepted, not needed
  std::string output;   // "-": write to `out`; empty: `out` unless it is a terminal (refused)
  bool include_poses = true;
  Verbosity verbosity;  // -q: no summary line on `err`
  bool stdout_tty = false;
};

int run_export(const ExportOptions& options, std::ostream& out, std::ostream& err);

}  // namespace cramq::cli
