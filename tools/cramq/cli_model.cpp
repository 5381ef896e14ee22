#include "cli_model.h"

#include <sstream>

namespace cramq::cli {
namespace {

// Values of options whose set is fixed by the conventions or the commands themselves.
std::vector<std::string> choices_of(const std::string& command, const std::string& option) {
  if (option == "--format") return {"table", "csv", "json", "jsonl"};
  if (command == "record" && option == "--scenario") return {"set-table", "clean-table", "fetch-cup"};
  if (command == "record" && option == "--bug") return {"same-object-twice"};
  if (command == "query" && option == "--dump-after")
    return {"lex", "parse", "resolve", "check", "plan", "lower"};
  return {};
}

}  // namespace

std::vector<CommandModel> command_models(const CLI::App& root) {
  std::vector<CommandModel> commands;
  for (const CLI::App* sub : root.get_subcommands({})) {
    if (sub->get_name().empty() || sub->get_group().empty()) continue;  // hidden
    CommandModel command;
    command.name = sub->get_name();
    command.description = sub->get_description();
    command.help = sub->get_formatter()->make_help(sub, root.get_name() + " " + sub->get_name(),
                                                   CLI::AppFormatMode::Normal);
    std::istringstream lines(command.help);
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind("Usage: ", 0) == 0) command.usage = line.substr(7);
    }
    for (const CLI::Option* opt : sub->get_options()) {
      if (opt->get_group().empty()) continue;  // hidden: an old spelling
      OptionModel model;
      if (opt->get_positional()) {
        model.positional = opt->get_name();
      } else {
        for (const std::string& s : opt->get_snames()) model.names.push_back("-" + s);
        for (const std::string& l : opt->get_lnames()) model.names.push_back("--" + l);
      }
      model.takes_value = opt->get_expected_max() > 0;  // flags expect 0 values
      model.repeatable = opt->get_expected_max() > 1;
      model.required = opt->get_required();
      model.type_name = opt->get_type_name();
      model.description = opt->get_description();
      if (!model.names.empty()) model.choices = choices_of(command.name, model.names.back());
      if (command.name == "completion" && opt->get_positional()) model.choices = {"bash", "zsh", "fish"};
      command.options.push_back(std::move(model));
    }
    for (OptionModel& model : command.options) {
      if (command.name != "help" || model.positional.empty()) continue;
      for (const CLI::App* other : root.get_subcommands({})) {
        if (!other->get_name().empty() && !other->get_group().empty())
          model.choices.push_back(other->get_name());
      }
    }
    commands.push_back(std::move(command));
  }
  return commands;
}

}  // namespace cramq::cli
