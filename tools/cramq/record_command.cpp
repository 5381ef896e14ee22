#include "record_command.h"

#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <system_error>

#include "commands.h"
#include "exit_codes.h"
#include "records.h"

namespace cramq::cli {
namespace {

std::string kilobytes(std::uint64_t bytes) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f KB", static_cast<double>(bytes) / 1024.0);
  return buffer;
}

void draw_progress(std::ostream& err, int done, int total) {
  const int width = 30;
  const int filled = total > 0 ? done * width / total : width;
  err << "\r[" << std::string(static_cast<std::size_t>(filled), '=')
      << std::string(static_cast<std::size_t>(width - filled), ' ') << "] " << done << "/" << total
      << " episodes" << std::flush;
}

// Test hook, for the crash tests only (tests/log/record_crash_test.cpp): with
// CRAMQ_TEST_STOP_AFTER_CHUNKS=N the process stops itself (SIGSTOP) right after its N-th record chunk
// reached the file, so that a test can SIGKILL it at a known point in the episode.
void install_stop_hook(log::WriterOptions& writer) {
  const char* text = std::getenv("CRAMQ_TEST_STOP_AFTER_CHUNKS");
  if (text == nullptr) return;
  const std::uint64_t stop_at = std::strtoull(text, nullptr, 10);
  writer.chunk_written = [stop_at](std::uint64_t chunks) {
    if (chunks == stop_at) std::raise(SIGSTOP);
  };
}

}  // namespace

int run_record(const RecordOptions& options, std::ostream& out, std::ostream& err) {
  if (Status s = exec::validate(options.scenario); !s.is_ok()) {
    err << "cramq record: " << s.message() << "\n";
    return kExitBadInput;
  }
  if (options.episodes < 1) {
    err << "cramq record: --episodes must be at least 1\n";
    return kExitBadInput;
  }
  auto format = resolve_record_format(options.records);
  if (!format) {
    err << "cramq record: " << format.status().message() << "\n";
    return kExitBadInput;
  }
  const bool table = *format == RecordFormat::kTable;
  std::vector<Record> records;
  namespace fs = std::filesystem;
  std::error_code ec;
  const bool to_directory = options.episodes > 1 || fs::is_directory(options.output, ec);
  if (to_directory) {
    fs::create_directories(options.output, ec);
    if (ec) {
      err << "cramq record: cannot create directory " << options.output << ": " << ec.message() << "\n";
      return kExitFailure;
    }
  }
  std::uint64_t tasks = 0, failures = 0, bytes = 0, failed_episodes = 0;
  for (int i = 0; i < options.episodes; ++i) {
    exec::ScenarioOptions episode = options.scenario;
    episode.seed = options.scenario.seed + static_cast<std::uint64_t>(i);
    const std::string name = exec::episode_name(episode) + ".cramlog";
    const std::string path = to_directory ? (fs::path(options.output) / name).string() : options.output;
    log::WriterOptions writer = exec::deterministic_writer_options(path);
    if (options.chunk_bytes > 0) writer.chunk_bytes = options.chunk_bytes;
    install_stop_hook(writer);
    Result<exec::EpisodeSummary> summary = exec::record_episode(episode, writer);
    if (!summary.is_ok()) {
      if (options.progress) err << "\n";
      err << "cramq record: " << path << ": " << summary.status().to_string() << "\n";
      return exit_code_for(summary.status());
    }
    tasks += summary->tasks;
    failures += summary->failures;
    bytes += summary->writer.bytes_written;
    failed_episodes += summary->succeeded ? 0 : 1;
    if (!table) {
      Record r;
      r["name"] = exec::episode_name(episode);
      r["seed"] = episode.seed;
      r["file"] = path;
      r["tasks"] = summary->tasks;
      r["failures"] = summary->failures;
      r["duration_ns"] = summary->duration;
      r["events"] = summary->writer.events;
      r["bytes"] = summary->writer.bytes_written;
      r["succeeded"] = summary->succeeded;
      r["failure_class"] = summary->succeeded ? Record(nullptr) : Record(summary->failure_class);
      records.push_back(std::move(r));
    } else if (!options.verbosity.quiet && (options.episodes == 1 || options.verbosity.verbose)) {
      if (options.progress) err << "\r" << std::string(60, ' ') << "\r" << std::flush;
      out << "recorded " << exec::episode_name(episode) << " -> " << path << ": " << summary->tasks
          << " tasks, " << summary->failures << " failures, " << format_time(summary->duration)
          << " simulated, " << summary->writer.events << " events, "
          << kilobytes(summary->writer.bytes_written) << "; "
          << (summary->succeeded ? "succeeded" : "FAILED with " + summary->failure_class) << "\n";
    }
    if (options.progress) draw_progress(err, i + 1, options.episodes);
  }
  if (options.progress) err << "\n";
  if (!table) {
    write_records(*format, records, out);
  } else if (options.episodes > 1 && !options.verbosity.quiet) {
    out << "recorded " << options.episodes << " episodes -> " << options.output << ": " << tasks << " tasks, "
        << failures << " failures, " << failed_episodes << " episodes failed, " << kilobytes(bytes) << "\n";
  }
  return kExitOk;
}

Command setup_record(CLI::App& app) {
  auto options = std::make_shared<RecordOptions>();
  Command command;
  CLI::App* sub =
      app.add_subcommand("record", "Record simulated plan execution episodes (the built-in kitchen)");
  exec::ScenarioOptions& s = options->scenario;
  sub->add_option("--scenario", s.scenario, "set-table, clean-table or fetch-cup")->required();
  sub->add_option("--seed", s.seed, "Seed of the first episode")->capture_default_str();
  sub->add_option("--episodes", options->episodes, "Episodes to record (seeds seed, seed+1, ...)")
      ->capture_default_str();
  sub->add_option("--objects", s.objects, "Objects to bring (set-table) or in the scene")
      ->capture_default_str();
  sub->add_option("--pose-rate", s.pose_rate_hz, "Robot pose samples per second")->capture_default_str();
  sub->add_option("--grasp-failure", s.grasp_failure, "Probability that a grasp fails")
      ->capture_default_str();
  sub->add_option("--perception-miss", s.perception_miss,
                  "Probability that perception misses a visible object")
      ->capture_default_str();
  sub->add_option("--navigation-failure", s.navigation_failure, "Probability that a navigation fails")
      ->capture_default_str();
  sub->add_option("--collision", s.collision, "Probability of bumping the chair when driving past it")
      ->capture_default_str();
  sub->add_option("--bug", s.bug, "Plan bug to inject: same-object-twice");
  sub->add_option("--chunk-bytes", options->chunk_bytes, "Close log chunks at this uncompressed size");
  sub->add_option("-o,--output", options->output, "Log file (one episode) or directory (several)")
      ->required();
  add_record_output(*sub, options->records, false);
  add_verbosity(*sub, options->verbosity);
  command.app = sub;
  command.run = [options](std::ostream& out, std::ostream& err) {
    options->progress = detect_terminal().stderr_tty && !options->verbosity.quiet;
    return run_record(*options, out, err);
  };
  return command;
}

}  // namespace cramq::cli
