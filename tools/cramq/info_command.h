// `cramq info LOG...`: what each log holds — episode, event counts by type, duration, chunks,
// compression ratio, integrity. `-` reads a log from standard input.
#pragma once

#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "command.h"
#include "conventions.h"
#include "cramq/core/status.h"
#include "cramq/log/inspect.h"

namespace cramq::cli {

struct InfoOptions {
  std::vector<std::string> logs;  // "-": standard input
  RecordOutput records;           // table: one block per log; csv/json/jsonl: one record per log
  bool json_object = false;       // --json, the old spelling: one JSON object for one log
  Verbosity verbosity;
  std::istream* in = nullptr;  // for "-"; null: std::cin
};

// Exit: 0 when every log could be read (damage is shown, not an error: `cramq verify` judges it);
// 2 when one is missing or not a cramq log (the message says what it is instead: a database, JSON
// Lines); 3 on an I/O error. The others are still shown.
int run_info(const InfoOptions& options, std::ostream& out, std::ostream& err);

// What a file that is not a cramq log is, for messages ("an SQLite database (cramq query reads it)"),
// or "" when its first bytes say nothing known.
std::string describe_non_log(const std::string& path);

// inspect_log of a log as the command line names it: `-` is read from `in` first. An error's message
// names the log as given ("standard input" for `-`) and says what a file that is no log is instead.
Result<log::LogInfo> inspect_named_log(const std::string& log, std::istream& in);

}  // namespace cramq::cli
