// `cramq convert IN.jsonl OUT.cramlog` and `cramq convert -o DIR INPUT...`: writes logs from JSON Lines
// (as `cramq dump` prints them), so that any language can produce logs without linking C++. With -o,
// every input file, and every `*.jsonl` file directly inside an input directory (in name order), is
// converted in this one process to DIR/<name without .jsonl>.cramlog. IN `-` reads standard input, OUT `-`
// writes the log to standard output.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include <istream>

#include "command.h"
#include "conventions.h"

namespace cramq::cli {

struct ConvertOptions {
  // Without output_dir: exactly two, IN.jsonl and OUT.cramlog. With it: files and directories.
  std::vector<std::string> inputs;
  std::string output_dir;  // created when missing
  bool no_compress = false;
  Verbosity verbosity;         // -q: errors only; -v: a line per file also with -o DIR
  bool stdout_tty = false;     // OUT `-` (the log on standard output) is refused on a terminal
  std::istream* in = nullptr;  // IN `-`; null: std::cin
};

// Exit: 0 all written; 2 when an input has a bad line ("IN:LINE: what is wrong" on `err`, nothing
// written for it), is missing, or two inputs would write the same output (then nothing is written);
// 3 on an I/O error. One input's error does not stop the others; the exit code is the worst.
int run_convert(const ConvertOptions& options, std::ostream& out, std::ostream& err);

}  // namespace cramq::cli
