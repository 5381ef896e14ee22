#include "verify_command.h"

#include <algorithm>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.h"
#include "cramq/log/inspect.h"
#include "exit_codes.h"
#include "info_command.h"
#include "records.h"

namespace cramq::cli {

int run_verify(const VerifyOptions& options, std::ostream& out, std::ostream& err) {
  auto format = resolve_record_format(options.records);
  if (!format) {
    err << "cramq verify: " << format.status().message() << "\n";
    return kExitBadInput;
  }
  int exit = kExitOk;
  std::vector<Record> records;
  std::ostringstream text;
  for (const std::string& log : options.logs) {
    auto info = inspect_named_log(log, options.in != nullptr ? *options.in : std::cin);
    if (!info.is_ok()) {
      err << "cramq verify: " << info.status().message() << "\n";
      exit = std::max(exit, exit_code_for(info.status()));
      continue;
    }
    const log::ReadStats& s = info->stats;
    const bool intact = s.integrity == log::Integrity::kComplete;
    if (!intact) exit = std::max<int>(exit, kExitFindings);
    if (*format != RecordFormat::kTable) {
      Record r;
      r["file"] = log;
      r["integrity"] = intact ? "intact" : log::integrity_name(s.integrity);
      r["events"] = s.events;
      r["chunks"] = s.chunks_read;
      r["file_bytes"] = s.file_bytes;
      r["bytes_skipped"] = s.bytes_dropped;
      r["events_dropped"] = s.events_dropped;
      Record reports = Record::array();
      for (const log::DamageReport& d : info->reports) {
        reports.push_back({{"kind", d.truncation ? "truncated" : "corruption"},
                           {"offset", d.offset},
                           {"bytes", d.bytes},
                           {"reason", d.reason}});
      }
      r["reports"] = std::move(reports);
      records.push_back(std::move(r));
      continue;
    }
    if (intact) {
      if (!options.verbosity.quiet) {
        text << log << ": intact (" << s.events << " events, " << s.chunks_read << " chunks, " << s.file_bytes
             << " bytes)\n";
      }
      continue;
    }
    text << log << ": " << log::integrity_name(s.integrity) << " (" << s.events << " events read, "
         << s.chunks_read << " chunks";
    if (s.bytes_dropped > 0) text << ", " << s.bytes_dropped << " bytes skipped";
    if (s.events_dropped > 0) text << ", " << s.events_dropped << " events dropped";
    text << ")\n";
    for (const log::DamageReport& r : info->reports) {
      text << "  byte " << r.offset << ": " << (r.truncation ? "truncated: " : "") << r.reason;
      if (!r.truncation) text << " (" << r.bytes << " bytes skipped)";
      text << "\n";
    }
  }
  Status written = write_output(options.records.output, out, [&](std::ostream& sink) {
    if (*format == RecordFormat::kTable)
      sink << text.str();
    else
      write_records(*format, records, sink);
    return Status::ok();
  });
  if (!written) {
    err << "cramq verify: " << written.message() << "\n";
    return kExitFailure;
  }
  return exit;
}

Command setup_verify(CLI::App& app) {
  auto options = std::make_shared<VerifyOptions>();
  Command command;
  command.app = app.add_subcommand(
      "verify", "Check episode logs chunk by chunk; exit 0 intact, 1 damaged, 2 not a log");
  command.app->add_option("logs", options->logs, "Episode logs (.cramlog); - reads standard input")
      ->required();
  add_record_output(*command.app, options->records);
  add_verbosity(*command.app, options->verbosity);
  command.run = [options](std::ostream& out, std::ostream& err) { return run_verify(*options, out, err); };
  return command;
}

}  // namespace cramq::cli
