#include "export_command.h"

#include <memory>

#include "commands.h"
#include "cramq/prolog/export.h"
#include "cramq/store/database.h"
#include "exit_codes.h"
#include "output.h"

namespace cramq::cli {

int run_export(const ExportOptions& options, std::ostream& out, std::ostream& err) {
  if (Status s = refuse_terminal(options.stdout_tty, options.output, "Prolog facts"); !s) {
    err << "cramq export: " << s.message() << "\n";
    return kExitBadInput;
  }
  prolog::ExportOptions export_options;
  export_options.include_poses = options.include_poses;
  const bool to_stream = options.output.empty() || options.output == "-";
  const std::string database = options.db.empty() ? options.database : options.db;
  auto db = store::Database::open(database, store::OpenMode::kReadOnly);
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
    err << "cramq export: " << stats.status().with_context(database).message() << "\n";
    return exit_code_for(stats.status());
  }
  if (file) {
    if (Status s = file->commit(); !s) {
      err << "cramq export: " << s.message() << "\n";
      return kExitFailure;
    }
  }
  if (!stats) return kExitFailure;
  if (!options.verbosity.quiet && !to_stream) {
    err << "cramq export: wrote " << stats->facts << " facts (" << stats->bytes << " bytes) to "
        << options.output << "\n";
  }
  return kExitOk;
}

Command setup_export(CLI::App& app) {
  auto options = std::make_shared<ExportOptions>();
  Command command;
  command.app = app.add_subcommand("export", "Write a database's facts in another system's format (Prolog)");
  command.app->add_option("database", options->database, "The episode database (default: episodes.db)");
  add_database_option(*command.app, options->db, "The episode database (instead of the positional one)");
  command.app->add_flag("--prolog", options->prolog,
                        "Prolog facts that SWI-Prolog consults, the only format (docs/prolog-export.md)");
  command.app
      ->add_option("-o,--output", options->output,
                   "Output file; - for standard output (refused on a terminal unless -o -)")
      ->type_name("FILE");
  auto no_poses = std::make_shared<bool>(false);
  command.app->add_flag("--no-poses", *no_poses, "Leave out pose/10 (one fact per pose sample)");
  add_verbosity(*command.app, options->verbosity);
  command.run = [options, no_poses](std::ostream& out, std::ostream& err) {
    options->include_poses = !*no_poses;
    options->stdout_tty = detect_terminal().stdout_tty;
    return run_export(*options, out, err);
  };
  return command;
}

}  // namespace cramq::cli
