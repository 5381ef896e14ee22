#include "stats_command.h"

#include <memory>

#include "commands.h"
#include "conventions.h"
#include "cramq/core/display_text.h"
#include "cramq/report/inputs.h"
#include "cramq/report/stats.h"
#include "cramq/store/database.h"
#include "exit_codes.h"
#include "output.h"

namespace cramq::cli {
namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

int run_stats(const StatsOptions& options, std::ostream& out, std::ostream& err) {
  const bool html = ends_with(options.output, ".html") || ends_with(options.output, ".htm");
  const bool json = ends_with(options.output, ".json");
  if (!options.output.empty() && !html && !json) {
    err << "cramq stats: -o " << options.output << ": give a .html or .json file\n";
    return kExitBadInput;
  }
  report::StatsBuilder builder;
  for (const std::string& path : options.inputs) {
    // One input at a time: a directory of logs is imported, read, and its temporary database deleted.
    auto input = report::open_input(path);
    if (!input) {
      err << "cramq stats: " << input.status().message() << "\n";
      return exit_code_for(input.status());
    }
    for (const std::string& w : input->warnings) err << "cramq stats: warning: " << w << "\n";
    if (Status added = builder.add(*input->db, path); !added) {
      err << "cramq stats: " << path << ": " << added.message() << "\n";
      return exit_code_for(added);
    }
  }
  const report::StatsReport stats = builder.finish();
  if (options.output.empty()) {
    out << valid_utf8(report::format_stats_text(stats));
    return kExitOk;
  }
  const std::string text = html ? report::render_stats_html(stats) : report::format_stats_json(stats);
  if (Status written = write_output_file(options.output, valid_utf8(text)); !written) {
    err << "cramq stats: " << written.message() << "\n";
    return kExitFailure;
  }
  out << "wrote " << options.output << " (" << stats.durations.size() << " task names, "
      << stats.episodes.size() << " episodes)\n";
  return kExitOk;
}

Command setup_stats(CLI::App& app) {
  auto options = std::make_shared<StatsOptions>();
  Command command;
  CLI::App* sub =
      app.add_subcommand("stats", "Task durations across episodes (box plots) and failures per class");
  sub->add_option("INPUT", options->inputs, "Databases, log files or directories of logs");
  auto db = std::make_shared<std::string>();
  auto verbosity = std::make_shared<Verbosity>();
  add_database_option(*sub, *db, "An episode database (one more input)");
  sub->add_option(
      "-o,--output", options->output,
      "durations.html (box plots, failure table) or stats.json (default: a table on standard output)");
  add_verbosity(*sub, *verbosity);
  command.app = sub;
  command.run = [options, db](std::ostream& out, std::ostream& err) {
    if (!db->empty()) options->inputs.insert(options->inputs.begin(), *db);
    if (options->inputs.empty()) options->inputs.push_back(store::kDefaultDatabaseName);
    return run_stats(*options, out, err);
  };
  return command;
}

}  // namespace cramq::cli
