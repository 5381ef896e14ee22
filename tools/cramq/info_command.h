// `cramq info LOG [--json]`: what a log holds — episode, event counts by type, duration, chunks,
// compression ratio, integrity.
#pragma once

#include <ostream>
#include <string>

#include "command.h"

namespace cramq::cli {

struct InfoOptions {
  std::string log;
  bool json = false;
};

// Exit: 0 when the log could be read (damage is shown, not an error: `cramq verify` judges it);
// 2 when it is missing or not a cramq log; 3 on an I/O error.
int run_info(const InfoOptions& options, std::ostream& out, std::ostream& err);

}  // namespace cramq::cli
