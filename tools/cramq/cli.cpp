#include "cli.h"

#include <exception>
#include <vector>

#include "commands.h"
#include "conventions.h"
#include "exit_codes.h"
#include "output.h"

namespace cramq::cli {

int run_cli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CLI::App app{"cramq: record, import and query robot plan execution logs", "cramq"};
  app.formatter(make_formatter());  // before the subcommands: they copy it
  app.require_subcommand(0, 1);
  app.set_version_flag("--version", std::string("cramq ") + CRAMQ_VERSION);

  std::vector<Command> commands;
  // -- setup calls: one line each --
  commands.push_back(setup_record(app));
  commands.push_back(setup_info(app));
  commands.push_back(setup_dump(app));
  commands.push_back(setup_verify(app));
  commands.push_back(setup_convert(app));
  commands.push_back(setup_import(app));
  commands.push_back(setup_query(app));
  commands.push_back(setup_repl(app));
  commands.push_back(setup_export(app));
  commands.push_back(setup_check(app));
  commands.push_back(setup_diff(app));
  commands.push_back(setup_timeline(app));
  commands.push_back(setup_stats(app));
  commands.push_back(setup_version_info(app));
  commands.push_back(setup_completion(app));
  commands.push_back(setup_man(app));
  commands.push_back(setup_help(app));

  std::vector<std::string> reversed(args.rbegin(), args.rend());
  if (!reversed.empty()) reversed.pop_back();  // the program name
  try {
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    out << app.help();
    return kExitOk;
  } catch (const CLI::CallForAllHelp&) {
    out << app.help("", CLI::AppFormatMode::All);
    return kExitOk;
  } catch (const CLI::CallForVersion&) {
    out << "cramq " << CRAMQ_VERSION << "\n";
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    // Help of a subcommand arrives here too (CLI11 raises CallForHelp from the subcommand's parse).
    if (e.get_exit_code() == 0) {
      out << e.what();
      return kExitOk;
    }
    err << "cramq: " << e.what() << "\n";
    return kExitBadInput;
  }
  for (const Command& command : commands) {
    if (command.app->parsed()) {
      try {
        int code = command.run(out, err);
        // Every command's output is checked here, once: answers lost to a full disk are a failure.
        if (Status written = check_written(out, standard_output_name()); !written) {
          err << "cramq " << command.app->get_name() << ": " << written.message() << "\n";
          if (code == kExitOk || code == kExitFindings) code = kExitFailure;
        }
        return code;
      } catch (const std::exception& e) {
        // Library code does not throw; reaching this is a bug, but it still gets one clear line.
        err << "cramq " << command.app->get_name() << ": internal error: " << e.what() << "\n";
        return kExitFailure;
      }
    }
  }
  out << app.help();
  return kExitOk;
}

}  // namespace cramq::cli
