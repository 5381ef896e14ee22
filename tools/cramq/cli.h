// The whole cramq command line, callable in-process (tests) and from main().
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace cramq::cli {

// Parses `args` (args[0] is the program name) and runs the chosen subcommand. Returns the exit code.
int run_cli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace cramq::cli
