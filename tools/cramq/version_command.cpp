#include <ostream>

#include "commands.h"
#include "exit_codes.h"

namespace cramq::cli {

// `cramq version`: the same as `cramq --version`, for scripts that prefer a subcommand.
Command setup_version_info(CLI::App& app) {
  Command command;
  command.app = app.add_subcommand("version", "Print the cramq version");
  command.run = [](std::ostream& out, std::ostream&) {
    out << "cramq " << CRAMQ_VERSION << "\n";
    return static_cast<int>(kExitOk);
  };
  return command;
}

}  // namespace cramq::cli
