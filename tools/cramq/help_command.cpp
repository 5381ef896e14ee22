// `cramq help [COMMAND]`: the help of cramq or of one command, exit 0 (as `git help`, `cargo help`).
#include <memory>
#include <ostream>

#include "commands.h"
#include "conventions.h"
#include "exit_codes.h"

namespace cramq::cli {

Command setup_help(CLI::App& app) {
  auto command_name = std::make_shared<std::string>();
  auto verbosity = std::make_shared<Verbosity>();
  Command command;
  command.app = app.add_subcommand("help", "Show the help of cramq, or of one command");
  command.app->add_option("COMMAND", *command_name, "The command (default: cramq itself)");
  add_verbosity(*command.app, *verbosity);
  CLI::App* root = &app;
  command.run = [root, command_name](std::ostream& out, std::ostream& err) {
    if (command_name->empty()) {
      out << root->get_formatter()->make_help(root, root->get_name(), CLI::AppFormatMode::Normal);
      return static_cast<int>(kExitOk);
    }
    CLI::App* sub = nullptr;
    try {
      sub = root->get_subcommand(*command_name);
    } catch (const CLI::OptionNotFound&) {
    }
    if (sub == nullptr) {
      err << "cramq help: no command `" << *command_name << "` (cramq help lists them)\n";
      return static_cast<int>(kExitBadInput);
    }
    out << sub->get_formatter()->make_help(sub, root->get_name() + " " + sub->get_name(),
                                           CLI::AppFormatMode::Normal);
    return static_cast<int>(kExitOk);
  };
  return command;
}

}  // namespace cramq::cli
