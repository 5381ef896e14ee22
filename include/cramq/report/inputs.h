// What `cramq check`, `diff` and `timeline` accept as an input path, opened as a database.
//
// A path names a cramq database (opened read-only), a log file, or a directory of logs, as for every
// command (store::open_inputs). Logs are imported into a temporary database that is deleted when the
// Input is destroyed; report code itself never reads the log format. Never throws, never prints.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "cramq/core/status.h"
#include "cramq/store/database.h"

namespace cramq::report {

struct Input {
  std::unique_ptr<store::Database> db;
  std::string path;                   // as given
  bool imported = false;              // true: db is a temporary database made from logs
  bool collection = false;            // a database or a directory (many episodes), not one log file
  std::vector<std::string> warnings;  // from the import, one line each (salvaged tails, ...)
};

// store::open_inputs of one path (its classification and messages: include/cramq/store/inputs.h).
Result<Input> open_input(const std::string& path);

}  // namespace cramq::report
