#include <memory>
#include <ostream>

#include "commands.h"
#include "conventions.h"
#include "exit_codes.h"

namespace cramq::cli {

// `cramq version`: the same as `cramq --version`, for scripts that prefer a subcommand.
Command setup_version_info(CLI::App& app) {
  auto verbosity = std::make_shared<Verbosity>();
  Command command;
  command.app = app.add_subcommand("version", "Print the cramq version");
  add_verbosity(*command.app, *verbosity);
  command.run = [](std::ostream& out, std::ostream&) {
    out << "cramq " << CRAMQ_VERSION << "\n";
    return static_cast<int>(kExitOk);
  };
  return command;
}

}  // namespace cramq::cli
