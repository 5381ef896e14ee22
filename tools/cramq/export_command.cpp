#include "export_command.h"

#include <memory>

#include "commands.h"
#include "cramq/prolog/export.h"
#include "cramq/store/database.h"
#include "exit_codes.h"
#include "output.h"

namespace cramq::cli {

int run_export(const ExportOptions& options, std::ostream& out, std::ostream& err) {
  if (!options.prolog) {
    err << "cramq export: choose a format: --prolog\n";
    return kExitBadInput;
  }
  prolog::ExportOptions export_options;
  export_options.include_poses = options.include_poses;
  const bool to_stream = options.output.empty() || options.output == "-";
  auto db = store::Database::open(options.database, store::OpenMode::kReadOnly);
  if (!db) {
    err << "cramq export: " << db.status().message() << "\n";
    return exit_code_for(db.status());
  }
  std::unique_ptr<OutputFile> file;
  if (!to_stream) {
    auto created = OutputFile::create(options.output);
    if (!created) {
      err << "cramq export: " << created.status().message() << "\n";
      return kExitFailure;
    }
    file = std::move(*created);
  }
  std::ostream& sink = file ? file->stream() : out;
  Result<prolog::ExportStats> stats = prolog::export_facts(**db, sink, export_options);
  // A write error names the output (commit() for a file, run_cli for standard output), not the database.
  if (!stats && sink.good()) {
    err << "cramq export: " << stats.status().with_context(options.database).message() << "\n";
    return exit_code_for(stats.status());
  }
  if (file) {
    if (Status s = file->commit(); !s) {
      err << "cramq export: " << s.message() << "\n";
      return kExitFailure;
    }
  }
  if (!stats) return kExitFailure;
  if (!options.quiet && !to_stream) {
    err << "cramq export: wrote " << stats->facts << " facts (" << stats->bytes << " bytes) to "
        << options.output << "\n";
  }
  return kExitOk;
}

Command setup_export(CLI::App& app) {
  auto options = std::make_shared<ExportOptions>();
  Command command;
  command.app = app.add_subcommand("export", "Write a database's facts in another system's format (Prolog)");
  command.app->add_option("database", options->database, "The episode database")->capture_default_str();
  command.app->add_flag("--prolog", options->prolog,
                        "Prolog facts that SWI-Prolog consults (docs/prolog-export.md)");
  command.app->add_option("-o,--output", options->output, "Output file (default: standard output)");
  command.app->add_flag("!--no-poses", options->include_poses,
                        "Leave out pose/10 (one fact per pose sample)");
  command.app->add_flag("-q,--quiet", options->quiet, "No summary line");
  command.run = [options](std::ostream& out, std::ostream& err) { return run_export(*options, out, err); };
  return command;
}

}  // namespace cramq::cli
