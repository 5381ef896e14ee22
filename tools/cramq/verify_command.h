// `cramq verify LOG...`: checks every chunk of each log.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include <istream>

#include "command.h"
#include "conventions.h"

namespace cramq::cli {

struct VerifyOptions {
  std::vector<std::string> logs;  // "-": standard input
  Verbosity verbosity;            // -q: nothing for intact logs, only damage lines
  RecordOutput records;           // csv/json/jsonl: one record per log instead of the lines below
  std::istream* in = nullptr;     // for "-"; null: std::cin
};

// One line per log: "LOG: intact (...)" or "LOG: damaged|truncated" followed by one indented line per
// finding ("byte N: what (M bytes skipped)"). Exit: 0 when every log is intact (complete, with its
// summary); 1 when any is damaged or truncated; 2 when any is missing or not a cramq log (this wins).
int run_verify(const VerifyOptions& options, std::ostream& out, std::ostream& err);

}  // namespace cramq::cli
