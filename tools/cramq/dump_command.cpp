#include "dump_command.h"

#include <fstream>
#include <memory>

#include "commands.h"
#include "cramq/log/jsonl.h"
#include "exit_codes.h"

namespace cramq::cli {
namespace {

class WarningReporter final : public log::Reporter {
 public:
  WarningReporter(std::ostream& err, std::string path) : err_(err), path_(std::move(path)) {}
  void corruption(std::uint64_t offset, std::uint64_t bytes, const std::string& reason) override {
    err_ << "cramq dump: warning: " << path_ << ": byte " << offset << ": " << reason << " (" << bytes
         << " bytes skipped)\n";
  }
  void truncated(std::uint64_t offset, const std::string& reason) override {
    err_ << "cramq dump: warning: " << path_ << ": truncated at byte " << offset << ": " << reason << "\n";
  }

 private:
  std::ostream& err_;
  std::string path_;
};

}  // namespace

int run_dump(const DumpOptions& options, std::ostream& out, std::ostream& err) {
  WarningReporter reporter(err, options.log);
  auto reader = log::Reader::open(options.log, &reporter);
  if (!reader.is_ok()) {
    err << "cramq dump: " << reader.status().message() << "\n";
    return exit_code_for(reader.status());
  }
  std::ofstream file;
  std::ostream* sink = &out;
  if (!options.output.empty() && options.output != "-") {
    file.open(options.output, std::ios::binary | std::ios::trunc);
    if (!file) {
      err << "cramq dump: " << options.output << ": cannot create\n";
      return kExitFailure;
    }
    sink = &file;
  }
  auto stats = log::dump_jsonl(**reader, *sink);
  if (!stats.is_ok()) {
    err << "cramq dump: " << stats.status().message() << "\n";
    return exit_code_for(stats.status());
  }
  return kExitOk;
}

Command setup_dump(CLI::App& app) {
  auto options = std::make_shared<DumpOptions>();
  Command command;
  command.app = app.add_subcommand("dump", "Print an episode log as JSON Lines, one event per line");
  command.app->add_option("log", options->log, "Episode log (.cramlog)")->required();
  command.app->add_option("-o,--output", options->output, "Write to this file instead of standard output");
  command.run = [options](std::ostream& out, std::ostream& err) { return run_dump(*options, out, err); };
  return command;
}

}  // namespace cramq::cli
