#include "convert_command.h"

#include <algorithm>
#include <filesystem>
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
      fs::path name = fs::path(file).filename();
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
    auto stats = log::convert_jsonl_file(job.input, job.output, lo);
    if (!stats.is_ok()) {
      err << "cramq convert: " << stats.status().message() << "\n";
      exit = std::max(exit, exit_code_for(stats.status()));
      continue;
    }
    ++written;
    out << "wrote " << job.output << " (" << stats->events << " events)\n";
  }
  if (!options.output_dir.empty()) {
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
  command.app
      ->add_option("inputs", options->inputs,
                   "IN.jsonl OUT.cramlog; with -o: JSON Lines files and directories of *.jsonl")
      ->required();
  command.app->add_option("-o,--output-dir", options->output_dir,
                          "Write each input to DIR/<name>.cramlog (created when missing)");
  command.app->add_flag("--no-compress", options->no_compress, "Store chunks without zstd");
  command.run = [options](std::ostream& out, std::ostream& err) { return run_convert(*options, out, err); };
  return command;
}

}  // namespace cramq::cli
