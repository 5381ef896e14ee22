// `cramq stats DB|LOG|DIR... [-o durations.html|stats.json]`: task durations by name across
// episodes, and failure counts per class and episode.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "command.h"

namespace cramq::cli {

struct StatsOptions {
  std::vector<std::string> inputs;  // databases, log files, log directories
  std::string output;               // .html/.htm: the page; .json: JSON; empty: a table on stdout
};

int run_stats(const StatsOptions& options, std::ostream& out, std::ostream& err);

}  // namespace cramq::cli
