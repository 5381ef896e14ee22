// `cramq convert IN.jsonl OUT.cramlog`: writes a log from JSON Lines (as `cramq dump` prints them), so
// that any language can produce logs without linking C++.
#pragma once

#include <ostream>
#include <string>

#include "command.h"

namespace cramq::cli {

struct ConvertOptions {
  std::string input;  // "-": standard input is not supported; a file path
  std::string output;
  bool no_compress = false;
};

// Exit: 0 written; 2 on a bad line ("IN:LINE: what is wrong" on `err`, nothing written) or a missing
// input; 3 on an I/O error.
int run_convert(const ConvertOptions& options, std::ostream& out, std::ostream& err);

}  // namespace cramq::cli
