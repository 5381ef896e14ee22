// Every subcommand's setup function; cli.cpp wires them in this order (the order of `cramq --help`).
#pragma once

#include "command.h"

namespace cramq::cli {

// -- commands: one line each --
Command setup_record(CLI::App& app);
Command setup_info(CLI::App& app);
Command setup_dump(CLI::App& app);
Command setup_verify(CLI::App& app);
Command setup_convert(CLI::App& app);
Command setup_import(CLI::App& app);
Command setup_query(CLI::App& app);
Command setup_repl(CLI::App& app);
Command setup_export(CLI::App& app);
Command setup_check(CLI::App& app);
Command setup_diff(CLI::App& app);
Command setup_timeline(CLI::App& app);
Command setup_stats(CLI::App& app);
Command setup_version_info(CLI::App& app);
Command setup_completion(CLI::App& app);  // `cramq completion bash|zsh|fish`
Command setup_man(CLI::App& app);         // `cramq man` (hidden): man pages for the build
Command setup_help(CLI::App& app);        // `cramq help [COMMAND]`, over every command set up before it

}  // namespace cramq::cli
