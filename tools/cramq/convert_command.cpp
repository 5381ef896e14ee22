#include "convert_command.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <system_error>

#include "commands.h"
#include "cramq/log/jsonl.h"
#include "exit_codes.h"

namespace cramq::cli {
namespace {

namespace fs = std::filesystem;

struct Job {
  std::string input;
  std::string output;
};

// The JSON Lines files an input names: the file itself, or the `*.jsonl` regular files directly in a
// directory, sorted by name.
Result<std::vector<std::string>> jsonl_files(const std::string& input) {
  std::error_code ec;
  if (!fs::is_directory(input, ec)) {
    if (input == "-") return std::vector<std::string>{input};
    if (!fs::exists(input, ec)) return Status::not_found(input + ": no such file or directory");
    return std::vector<std::string>{input};
  }
  std::vector<std::string> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(input, ec)) {
    if (entry.path().extension() == ".jsonl" && entry.is_regular_file(ec))
      files.push_back(entry.path().string());
  }
  if (ec) return Status::io_error(input + ": " + ec.message());
  std::sort(files.begin(), files.end());
  if (files.empty()) return Status::not_found(input + ": no *.jsonl files in this directory");
  return files;
}

// With -o: one job per input file; nothing when two would write the same output.
int plan_jobs(const ConvertOptions& options, std::vector<Job>& jobs, std::ostream& err) {
  int exit = kExitOk;
  std::map<std::string, std::string> by_output;
  for (const std::string& input : options.inputs) {
    Result<std::vector<std::string>> files = jsonl_files(input);
    if (!files.is_ok()) {
      err << "cramq convert: " << files.status().message() << "\n";
      exit = std::max(exit, exit_code_for(files.status()));
      continue;
    }
    for (const std::string& file : *files) {
      fs::path name = file == "-" ? fs::path("stdin") : fs::path(file).filename();
      if (name.extension() == ".jsonl") name.replace_extension();
      const std::string output = (fs::path(options.output_dir) / name).string() + ".cramlog";
      auto [it, fresh] = by_output.emplace(output, file);
      if (!fresh) {
        err << "cramq convert: " << it->second << " and " << file << " would both write " << output
            << "; nothing written\n";
        jobs.clear();
        return kExitBadInput;
      }
      jobs.push_back({file, output});
    }
  }
  return exit;
}

// OUT `-`: the log is written to a temporary file (the writer seeks back to finish its summary), then
// copied to `out`.
Result<log::ConvertStats> convert_to_stream(const std::string& input, const log::ConvertOptions& lo,
                                            const ConvertOptions& options, std::ostream& out) {
  const char* dir = std::getenv("TMPDIR");
  const fs::path base = dir != nullptr && dir[0] != '\0' ? dir : "/tmp";
  const std::string temporary =
      (base / ("cramq-convert-" + std::to_string(::getpid()) + ".cramlog")).string();
  Result<log::ConvertStats> stats = input == "-"
                                        ? log::convert_jsonl(options.in != nullptr ? *options.in : std::cin,
                                                             "standard input", temporary, lo)
                                        : log::convert_jsonl_file(input, temporary, lo);
  if (stats) {
    std::ifstream file(temporary, std::ios::binary);
    out << file.rdbuf();
  }
  std::error_code ec;
  fs::remove(temporary, ec);
  return stats;
}

}  // namespace

int run_convert(const ConvertOptions& options, std::ostream& out, std::ostream& err) {
  std::vector<Job> jobs;
  int exit = kExitOk;
  if (options.output_dir.empty()) {
    if (options.inputs.size() != 2) {
      err << "cramq convert: give IN.jsonl OUT.cramlog, or -o DIR with any number of inputs\n";
      return kExitBadInput;
    }
    jobs.push_back({options.inputs[0], options.inputs[1]});
  } else {
    exit = plan_jobs(options, jobs, err);
    if (jobs.empty()) return exit;
    std::error_code ec;
    fs::create_directories(options.output_dir, ec);
    if (ec) {
      err << "cramq convert: cannot create directory " << options.output_dir << ": " << ec.message() << "\n";
      return kExitFailure;
    }
  }
  log::ConvertOptions lo;
  lo.compression = options.no_compress ? log::Compression::kNone : log::Compression::kZstd;
  std::size_t written = 0;
  for (const Job& job : jobs) {
    Result<log::ConvertStats> stats = Status::internal("unset");
    if (job.output == "-") {
      if (Status s = refuse_terminal(options.stdout_tty, "", "a binary log"); !s) {
        err << "cramq convert: " << s.message() << "\n";
        return kExitBadInput;
      }
      stats = convert_to_stream(job.input, lo, options, out);
    } else if (job.input == "-") {
      stats = log::convert_jsonl(options.in != nullptr ? *options.in : std::cin, "standard input", job.output,
                                 lo);
    } else {
      stats = log::convert_jsonl_file(job.input, job.output, lo);
    }
    if (!stats.is_ok()) {
      err << "cramq convert: " << stats.status().message() << "\n";
      exit = std::max(exit, exit_code_for(stats.status()));
      continue;
    }
    ++written;
    // The log itself is on standard output: nothing else may go there.
    if (job.output != "-" && !options.verbosity.quiet &&
        (options.output_dir.empty() || options.verbosity.verbose))
      out << "wrote " << job.output << " (" << stats->events << " events)\n";
  }
  if (!options.output_dir.empty() && !options.verbosity.quiet) {
    out << written << " of " << jobs.size() << " converted into " << options.output_dir << "\n";
  }
  return exit;
}

Command setup_convert(CLI::App& app) {
  auto options = std::make_shared<ConvertOptions>();
  Command command;
  command.app = app.add_subcommand(
      "convert",
      "Write episode logs from JSON Lines (the format of `cramq dump`): IN OUT, or -o DIR INPUT...");
  add_verbosity(*command.app, options->verbosity);
  command.app
      ->add_option("inputs", options->inputs,
                   "IN.jsonl OUT.cramlog (- for standard input or output); with -o: JSON Lines files and "
                   "directories of *.jsonl")
      ->required();
  command.app->add_option("-o,--output-dir", options->output_dir,
                          "Write each input to DIR/<name>.cramlog (created when missing)");
  command.app->add_flag("--no-compress", options->no_compress, "Store chunks without zstd");
  command.run = [options](std::ostream& out, std::ostream& err) {
    options->stdout_tty = detect_terminal().stdout_tty;
    return run_convert(*options, out, err);
  };
  return command;
}

}  // namespace cramq::cli
