// `cramq export --prolog [DB] [-o FILE] [--no-poses]`: the database's facts as Prolog clauses
// (docs/prolog-export.md).
#pragma once

#include <ostream>
#include <string>

namespace cramq::cli {

struct ExportOptions {
  std::string database = "episodes.db";
  bool prolog = false;  // the only format so far; required, so that more can be added later
  std::string output;   // empty or "-": write to `out`
  bool include_poses = true;
  bool quiet = false;  // no summary line on `err`
};

int run_export(const ExportOptions& options, std::ostream& out, std::ostream& err);

}  // namespace cramq::cli
