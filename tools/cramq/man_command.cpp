// `cramq man [COMMAND]` and `cramq man -o DIR`: man pages (roff, section 1) generated from the CLI11
// definitions of every command (cli_model.h), the text `--help` shows. The build writes them all to
// build/man/ and `cmake --install` puts them under share/man/man1. Hidden from `cramq --help`: it is
// for the build, not for users.
#include <filesystem>
#include <memory>
#include <ostream>
#include <sstream>

#include "cli_model.h"
#include "commands.h"
#include "conventions.h"
#include "exit_codes.h"
#include "output.h"

namespace cramq::cli {
namespace {

// Text for roff: backslashes and hyphens escaped, no line starting with a control character.
std::string roff(const std::string& text) {
  std::string escaped;
  for (char c : text) {
    if (c == '\\')
      escaped += "\\e";
    else if (c == '-')
      escaped += "\\-";
    else
      escaped += c;
  }
  if (!escaped.empty() && (escaped[0] == '.' || escaped[0] == '\'')) escaped = "\\&" + escaped;
  return escaped;
}

const char* kExitStatus =
    ".SH EXIT STATUS\n"
    ".TP\n0\nSuccess.\n"
    ".TP\n1\nThe command found what it looks for: \\fBcheck\\fR findings, \\fBverify\\fR damage, "
    "\\fBdiff\\fR "
    "differences.\n"
    ".TP\n2\nBad input: usage, a malformed query, a wrong path, an unreadable or corrupted file.\n"
    ".TP\n3\nThe command could not finish: an I/O error while writing, a query timeout, an internal error.\n";

const char* kEnvironment =
    ".SH ENVIRONMENT\n"
    ".TP\nNO_COLOR\nWhen set, no colour, even on a terminal.\n"
    ".TP\nCLICOLOR_FORCE\nWhen 1, colour even when the output is not a terminal (NO_COLOR still wins).\n"
    ".TP\nCOLUMNS\nThe width tables are fitted to.\n";

std::string command_page(const CommandModel& c, const std::string& version) {
  std::ostringstream s;
  std::string upper = "CRAMQ-" + c.name;
  for (char& ch : upper) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  s << ".TH " << roff(upper) << " 1 \"\" \"cramq " << version << "\" \"cramq manual\"\n"
    << ".SH NAME\ncramq\\-" << roff(c.name) << " \\- " << roff(c.description) << "\n"
    << ".SH SYNOPSIS\n.B " << roff(c.usage) << "\n"
    << ".SH DESCRIPTION\n"
    << roff(c.description) << ".\n"
    << "The options shared by every command (\\-d/\\-\\-db, \\-\\-format, \\-o, \\-q, \\-v, \\- for standard "
       "input) follow the conventions of docs/cli.md.\n";
  bool positionals = false;
  for (const OptionModel& o : c.options) {
    if (o.positional.empty()) continue;
    if (!positionals) s << ".SH ARGUMENTS\n";
    positionals = true;
    s << ".TP\n.I " << roff(o.positional) << (o.repeatable ? " ..." : "") << "\n"
      << roff(o.description) << "\n";
  }
  s << ".SH OPTIONS\n";
  for (const OptionModel& o : c.options) {
    if (!o.positional.empty()) continue;
    s << ".TP\n";
    std::string names;
    for (const std::string& name : o.names)
      names += (names.empty() ? "" : ", ") + std::string("\\fB") + roff(name) + "\\fR";
    s << names;
    if (o.takes_value) s << " \\fI" << roff(o.type_name.empty() ? "VALUE" : o.type_name) << "\\fR";
    s << "\n"
      << roff(o.description.empty() ? "(see cramq " + c.name + " \\-\\-help)" : o.description) << "\n";
    if (!o.choices.empty()) {
      std::string choices;
      for (const std::string& choice : o.choices) choices += (choices.empty() ? "" : ", ") + choice;
      s << "One of: " << roff(choices) << ".\n";
    }
  }
  s << kExitStatus << kEnvironment << ".SH SEE ALSO\n.BR cramq (1)\n";
  return s.str();
}

std::string main_page(const std::vector<CommandModel>& commands, const std::string& version) {
  std::ostringstream s;
  s << ".TH CRAMQ 1 \"\" \"cramq " << version << "\" \"cramq manual\"\n"
    << ".SH NAME\ncramq \\- record, import and query robot plan execution logs\n"
    << ".SH SYNOPSIS\n.B cramq\n.I COMMAND\n[OPTIONS] [ARGS]\n"
    << ".SH DESCRIPTION\n"
       "cramq records a plan executor's task tree, goals, failures, designators, belief state and poses into "
       "a compact, crash\\-safe episode log, imports logs into indexed SQLite and answers Datalog queries "
       "over them. \\fBcramq help\\fR \\fICOMMAND\\fR prints a command's help.\n"
    << ".SH COMMANDS\n";
  for (const CommandModel& c : commands) {
    s << ".TP\n.BR cramq\\-" << roff(c.name) << " (1)\n" << roff(c.description) << "\n";
  }
  s << kExitStatus << kEnvironment << ".SH SEE ALSO\n";
  for (std::size_t i = 0; i < commands.size(); ++i)
    s << ".BR cramq\\-" << roff(commands[i].name) << " (1)" << (i + 1 < commands.size() ? ",\n" : "\n");
  return s.str();
}

}  // namespace

Command setup_man(CLI::App& app) {
  auto name = std::make_shared<std::string>();
  auto dir = std::make_shared<std::string>();
  auto verbosity = std::make_shared<Verbosity>();
  Command command;
  command.app = app.add_subcommand("man", "Print the man page of cramq or of one command, or write them all");
  command.app->group("");  // for the build (tools/cramq/CMakeLists.txt), not listed in --help
  command.app->add_option("COMMAND", *name, "The command (default: cramq itself)");
  command.app->add_option("-o,--output-dir", *dir,
                          "Write cramq.1 and cramq-COMMAND.1 for every command here");
  add_verbosity(*command.app, *verbosity);
  const CLI::App* root = &app;
  command.run = [root, name, dir](std::ostream& out, std::ostream& err) {
    const std::vector<CommandModel> commands = command_models(*root);
    const std::string version = CRAMQ_VERSION;
    if (!dir->empty()) {
      std::error_code ec;
      std::filesystem::create_directories(*dir, ec);
      if (ec) {
        err << "cramq man: cannot create directory " << *dir << ": " << ec.message() << "\n";
        return static_cast<int>(kExitFailure);
      }
      Status written =
          write_output_file((std::filesystem::path(*dir) / "cramq.1").string(), main_page(commands, version));
      for (const CommandModel& c : commands) {
        if (!written) break;
        written = write_output_file((std::filesystem::path(*dir) / ("cramq-" + c.name + ".1")).string(),
                                    command_page(c, version));
      }
      if (!written) {
        err << "cramq man: " << written.message() << "\n";
        return static_cast<int>(kExitFailure);
      }
      return static_cast<int>(kExitOk);
    }
    if (name->empty()) {
      out << main_page(commands, version);
      return static_cast<int>(kExitOk);
    }
    for (const CommandModel& c : commands) {
      if (c.name == *name) {
        out << command_page(c, version);
        return static_cast<int>(kExitOk);
      }
    }
    err << "cramq man: no command `" << *name << "` (cramq help lists them)\n";
    return static_cast<int>(kExitBadInput);
  };
  return command;
}

}  // namespace cramq::cli
