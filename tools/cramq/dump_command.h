// `cramq dump LOG [-o FILE]`: the log as JSON Lines (schema: docs/log-format.md, "JSON Lines"); LOG `-`
// reads standard input.
#pragma once

#include <ostream>
#include <string>

#include <istream>

#include "command.h"
#include "conventions.h"

namespace cramq::cli {

struct DumpOptions {
  std::string log;
  std::string output;          // "" or "-": `out`
  Verbosity verbosity;         // -q: no damage warnings
  std::istream* in = nullptr;  // for "-"; null: std::cin
};

// Damage in the log is reported on `err` as warnings ("LOG: byte N: ..."); what is intact is dumped.
// Exit: 0 when dumped (even with warnings); 2 when the log is missing or not a cramq log; 3 on an I/O
// error.
int run_dump(const DumpOptions& options, std::ostream& out, std::ostream& err);

}  // namespace cramq::cli
