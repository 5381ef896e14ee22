#include "dump_command.h"

#include <iostream>
#include <memory>

#include "commands.h"
#include "cramq/log/jsonl.h"
#include "exit_codes.h"
#include "output.h"

namespace cramq::cli {
namespace {

class WarningReporter final : public log::Reporter {
 public:
  WarningReporter(std::ostream& err, std::string path, bool quiet)
      : err_(err), path_(std::move(path)), quiet_(quiet) {}
  void corruption(std::uint64_t offset, std::uint64_t bytes, const std::string& reason) override {
    if (quiet_) return;
    err_ << "cramq dump: warning: " << path_ << ": byte " << offset << ": " << reason << " (" << bytes
         << " bytes skipped)\n";
  }
  void truncated(std::uint64_t offset, const std::string& reason) override {
    if (quiet_) return;
    err_ << "cramq dump: warning: " << path_ << ": truncated at byte " << offset << ": " << reason << "\n";
  }

 private:
  std::ostream& err_;
  std::string path_;
  bool quiet_;
};

}  // namespace

int run_dump(const DumpOptions& options, std::ostream& out, std::ostream& err) {
  std::unique_ptr<StdinFile> spooled;
  std::string path = options.log;
  if (options.log == "-") {
    auto read = StdinFile::read(options.in != nullptr ? *options.in : std::cin);
    if (!read) {
      err << "cramq dump: " << read.status().message() << "\n";
      return exit_code_for(read.status());
    }
    spooled = std::move(*read);
    path = spooled->path();
  }
  WarningReporter reporter(err, options.log == "-" ? "standard input" : options.log, options.verbosity.quiet);
  auto reader = log::Reader::open(path, &reporter);
  if (!reader.is_ok()) {
    err << "cramq dump: "
        << (spooled ? replace_all(reader.status().message(), path, "standard input")
                    : reader.status().message())
        << "\n";
    return exit_code_for(reader.status());
  }
  std::unique_ptr<OutputFile> file;
  if (!options.output.empty() && options.output != "-") {
    auto created = OutputFile::create(options.output);
    if (!created) {
      err << "cramq dump: " << created.status().message() << "\n";
      return kExitFailure;
    }
    file = std::move(*created);
  }
  std::ostream& sink = file ? file->stream() : out;
  auto stats = log::dump_jsonl(**reader, sink);
  // A write error is reported with the path that failed: by commit() for a file, by run_cli for
  // standard output.
  if (!stats.is_ok() && sink.good()) {
    err << "cramq dump: " << stats.status().message() << "\n";
    return exit_code_for(stats.status());
  }
  if (file) {
    if (Status s = file->commit(); !s) {
      err << "cramq dump: " << s.message() << "\n";
      return kExitFailure;
    }
  }
  return stats.is_ok() ? kExitOk : kExitFailure;
}

Command setup_dump(CLI::App& app) {
  auto options = std::make_shared<DumpOptions>();
  Command command;
  command.app = app.add_subcommand("dump", "Print an episode log as JSON Lines, one event per line");
  command.app->add_option("log", options->log, "Episode log (.cramlog); - reads standard input")->required();
  command.app->add_option("-o,--output", options->output, "Write to this file instead of standard output")
      ->type_name("FILE");
  add_verbosity(*command.app, options->verbosity);
  command.run = [options](std::ostream& out, std::ostream& err) { return run_dump(*options, out, err); };
  return command;
}

}  // namespace cramq::cli
