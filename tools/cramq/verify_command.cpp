#include "verify_command.h"

#include <algorithm>
#include <memory>

#include "commands.h"
#include "cramq/log/inspect.h"
#include "exit_codes.h"

namespace cramq::cli {

int run_verify(const VerifyOptions& options, std::ostream& out, std::ostream& err) {
  int exit = kExitOk;
  for (const std::string& path : options.logs) {
    auto info = log::inspect_log(path);
    if (!info.is_ok()) {
      err << "cramq verify: " << info.status().message() << "\n";
      exit = std::max(exit, exit_code_for(info.status()));
      continue;
    }
    const log::ReadStats& s = info->stats;
    if (s.integrity == log::Integrity::kComplete) {
      if (!options.quiet) {
        out << path << ": intact (" << s.events << " events, " << s.chunks_read << " chunks, " << s.file_bytes
            << " bytes)\n";
      }
      continue;
    }
    exit = std::max<int>(exit, kExitFindings);
    out << path << ": " << log::integrity_name(s.integrity) << " (" << s.events << " events read, "
        << s.chunks_read << " chunks";
    if (s.bytes_dropped > 0) out << ", " << s.bytes_dropped << " bytes skipped";
    if (s.events_dropped > 0) out << ", " << s.events_dropped << " events dropped";
    out << ")\n";
    for (const log::DamageReport& r : info->reports) {
      out << "  byte " << r.offset << ": " << (r.truncation ? "truncated: " : "") << r.reason;
      if (!r.truncation) out << " (" << r.bytes << " bytes skipped)";
      out << "\n";
    }
  }
  return exit;
}

Command setup_verify(CLI::App& app) {
  auto options = std::make_shared<VerifyOptions>();
  Command command;
  command.app = app.add_subcommand(
      "verify", "Check episode logs chunk by chunk; exit 0 intact, 1 damaged, 2 not a log");
  command.app->add_option("logs", options->logs, "Episode logs (.cramlog)")->required();
  command.app->add_flag("-q,--quiet", options->quiet, "Print nothing for intact logs");
  command.run = [options](std::ostream& out, std::ostream& err) { return run_verify(*options, out, err); };
  return command;
}

}  // namespace cramq::cli
