#include "convert_command.h"

#include <memory>

#include "commands.h"
#include "cramq/log/jsonl.h"
#include "exit_codes.h"

namespace cramq::cli {

int run_convert(const ConvertOptions& options, std::ostream& out, std::ostream& err) {
  log::ConvertOptions lo;
  lo.compression = options.no_compress ? log::Compression::kNone : log::Compression::kZstd;
  auto stats = log::convert_jsonl_file(options.input, options.output, lo);
  if (!stats.is_ok()) {
    err << "cramq convert: " << stats.status().message() << "\n";
    return exit_code_for(stats.status());
  }
  out << "wrote " << options.output << " (" << stats->events << " events)\n";
  return kExitOk;
}

Command setup_convert(CLI::App& app) {
  auto options = std::make_shared<ConvertOptions>();
  Command command;
  command.app =
      app.add_subcommand("convert", "Write an episode log from JSON Lines (the format of `cramq dump`)");
  command.app->add_option("input", options->input, "JSON Lines file")->required();
  command.app->add_option("output", options->output, "Episode log to write (.cramlog)")->required();
  command.app->add_flag("--no-compress", options->no_compress, "Store chunks without zstd");
  command.run = [options](std::ostream& out, std::ostream& err) { return run_convert(*options, out, err); };
  return command;
}

}  // namespace cramq::cli
