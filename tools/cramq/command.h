// How a subcommand plugs into the CLI: each <name>_command.cpp has
//   Command setup_<name>(CLI::App& app);   // adds the subcommand and its options to `app`
//   int run_<name>(const <Name>Options&, std::ostream& out, std::ostream& err);
// run_<name> never touches std::cout/std::cerr, so tests call it in-process.
#pragma once

#include <functional>
#include <ostream>

#include <CLI/CLI.hpp>

namespace cramq::cli {

struct Command {
  CLI::App* app = nullptr;  // the subcommand, owned by the parent CLI::App
  std::function<int(std::ostream& out, std::ostream& err)> run;
};

}  // namespace cramq::cli
