// The command line as data, read from the CLI11 app itself (the same definitions `--help` prints), for
// the generators that must not drift from it: shell completion (completion_command.cpp) and man pages
// (man_command.cpp).
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace cramq::cli {

struct OptionModel {
  std::vector<std::string> names;  // "-d", "--db"; empty for a positional
  std::string positional;          // the positional's name; empty for an option
  bool takes_value = false;
  bool repeatable = false;  // a positional or option that takes any number of values
  bool required = false;
  std::string type_name;  // TEXT, FILE, INT, ...
  std::string description;
  std::vector<std::string> choices;  // the values it takes, when they are a fixed set
};

struct CommandModel {
  std::string name;
  std::string description;
  std::vector<OptionModel> options;  // in definition order; hidden ones (the old spellings) left out
  std::string usage;                 // `cramq NAME [OPTIONS] ...`, as --help shows it
  std::string help;                  // the whole --help text
};

// The visible subcommands of `root`, in the order of `cramq --help`.
std::vector<CommandModel> command_models(const CLI::App& root);

}  // namespace cramq::cli
