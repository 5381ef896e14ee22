// `cramq record`: runs simulated episodes and writes one log each.
#pragma once

#include <cstddef>
#include <ostream>
#include <string>

#include "command.h"
#include "conventions.h"
#include "cramq/exec/scenario.h"

namespace cramq::cli {

struct RecordOptions {
  exec::ScenarioOptions scenario;  // scenario.seed is the first seed
  int episodes = 1;                // seeds seed .. seed+episodes-1
  std::string output;              // a file (one episode) or a directory (several, or an existing dir)
  std::size_t chunk_bytes = 0;     // 0: the writer's default
  bool progress = false;           // draw a progress bar on err (set when stderr is a terminal)
  Verbosity verbosity;             // -q: nothing but errors; -v: a line per episode
  RecordOutput records;            // --format: the episodes as records (-o is the log, not the records)
};

// Table format: one line for one episode, else a summary line (and one per episode with -v); csv, json,
// jsonl: one record per episode on `out`.
int run_record(const RecordOptions& options, std::ostream& out, std::ostream& err);

}  // namespace cramq::cli
