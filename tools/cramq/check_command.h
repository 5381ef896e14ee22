// `cramq check DB|LOG|DIR...`: every error rule over every episode, with CI reports.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "command.h"
#include "conventions.h"

namespace cramq::cli {

struct CheckOptions {
  std::vector<std::string> inputs;  // databases, log files, log directories
  std::vector<std::string> rules;   // extra .dl rule files
  std::vector<std::string> library_dirs;
  bool no_library = false;
  bool why = false;  // --why: each finding carries its explanation (docs/query-language.md, "Why")
  std::string junit, json, markdown;  // output files; empty: not written
  std::string baseline;               // accepted findings (read)
  std::string write_baseline;         // write every current finding as the new baseline
  std::string html_dir;               // one timeline page per episode, and index.html
  bool progress = true;               // a progress bar when stderr is a terminal
  std::string db;                     // -d: one more input, the database
  RecordOutput records;  // the findings: table (text), csv/jsonl (one per finding), json (report)
  Verbosity verbosity;   // -q: findings only, no summary; -v: every finding, not the first 50
  bool colour = false;   // colour the findings on `out`
};

int run_check(const CheckOptions& options, std::ostream& out, std::ostream& err);

}  // namespace cramq::cli
