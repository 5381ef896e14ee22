#include "timeline_command.h"

#include <filesystem>
#include <fstream>
#include <memory>

#include "commands.h"
#include "conventions.h"
#include "cramq/core/display_text.h"
#include "cramq/report/check.h"
#include "cramq/report/check_html.h"
#include "cramq/report/diff.h"
#include "cramq/report/episode.h"
#include "cramq/report/inputs.h"
#include "cramq/report/timeline.h"
#include "cramq/report/timeline_compare.h"
#include "cramq/store/database.h"
#include "exit_codes.h"
#include "output.h"

namespace cramq::cli {
namespace {

constexpr const char* kPrefix = "cramq timeline: ";

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// One episode, opened: a log file or a database of one episode (`selector` is a path), or a UUID,
// UUID prefix or name in `db`. Returns the exit code of the error it printed, or -1.
int open_episode(const std::string& selector, const std::string& db, report::Input& input,
                 report::EpisodeSummary& episode, std::ostream& err) {
  // symlink_status: a symbolic link loop is an input (store::classify_input says so), not an episode
  // name, and the non-throwing overload, so that no std::filesystem exception escapes (#14 item 18).
  std::error_code ec;
  if (store::is_postgres_url(selector) ||
      std::filesystem::exists(std::filesystem::symlink_status(selector, ec))) {
    auto opened = report::open_input(selector);
    if (!opened) {
      err << kPrefix << opened.status().message() << "\n";
      return exit_code_for(opened.status());
    }
    input = std::move(*opened);
    for (const std::string& w : input.warnings) err << kPrefix << "warning: " << w << "\n";
    auto episodes = report::list_episodes(*input.db);
    if (!episodes) {
      err << kPrefix << episodes.status().message() << "\n";
      return exit_code_for(episodes.status());
    }
    if (episodes->size() != 1) {
      err << kPrefix << selector << " holds " << episodes->size()
          << " episodes; give one episode (UUID or name) and -d " << selector << "\n";
      return kExitBadInput;
    }
    episode = episodes->front();
    return -1;
  }
  const std::string db_path = db.empty() ? store::kDefaultDatabaseName : db;
  auto opened = store::Database::open(db_path, store::OpenMode::kReadOnly);
  if (!opened) {
    err << kPrefix << opened.status().message() << "\n";
    return exit_code_for(opened.status());
  }
  input.db = std::move(*opened);
  auto found = report::find_episode(*input.db, selector);
  if (!found) {
    err << kPrefix << db_path << ": " << found.status().message() << "\n";
    return exit_code_for(found.status());
  }
  episode = *found;
  return -1;
}

int write_page(const TimelineOptions& options, const std::string& text, std::size_t tasks,
               std::size_t failures, std::ostream& out, std::ostream& err) {
  if (options.output.empty()) {
    out << valid_utf8(text);
    return kExitOk;
  }
  if (Status written = write_output_file(options.output, valid_utf8(text)); !written) {
    err << kPrefix << written.message() << "\n";
    return kExitFailure;
  }
  if (!options.quiet)
    out << "wrote " << options.output << " (" << tasks << " tasks, " << failures << " failures)\n";
  return kExitOk;
}

int run_compare(const TimelineOptions& options, std::ostream& out, std::ostream& err) {
  if (!ends_with(options.output, ".html") && !ends_with(options.output, ".htm")) {
    err << kPrefix << "--compare writes an HTML page: give -o out.html\n";
    return kExitBadInput;
  }
  report::Input inputs[2];
  report::EpisodeData data[2];
  for (int k = 0; k < 2; ++k) {
    report::EpisodeSummary episode;
    const std::string& db = k == 1 && !options.db_b.empty() ? options.db_b : options.db;
    if (int code = open_episode(options.compare[k], db, inputs[k], episode, err); code >= 0) return code;
    auto loaded = report::load_episode(*inputs[k].db, episode.id);
    if (!loaded) {
      err << kPrefix << loaded.status().message() << "\n";
      return exit_code_for(loaded.status());
    }
    data[k] = std::move(*loaded);
  }
  const report::EpisodeDiff diff = report::diff_episodes(data[0], data[1]);
  return write_page(options, report::render_compare_html(data[0], data[1], diff),
                    data[0].tasks.size() + data[1].tasks.size(),
                    data[0].failures.size() + data[1].failures.size(), out, err);
}

}  // namespace

int run_timeline(const TimelineOptions& options, std::ostream& out, std::ostream& err) {
  if (options.why && !options.check) {
    err << kPrefix << "--why explains the findings of --check; add --check\n";
    return kExitBadInput;
  }
  if (!options.compare.empty()) {
    if (!options.episode.empty() || options.compare.size() != 2) {
      err << kPrefix << "--compare takes the two episodes: cramq timeline --compare A B -o out.html\n";
      return kExitBadInput;
    }
    return run_compare(options, out, err);
  }
  if (options.episode.empty()) {
    err << kPrefix << "give an EPISODE (or --compare A B)\n";
    return kExitBadInput;
  }
  report::Input input;
  report::EpisodeSummary episode;
  if (int code = open_episode(options.episode, options.db, input, episode, err); code >= 0) return code;

  report::LoadOptions load;
  load.robot_path = true;
  load.max_path_points = options.max_path_points;
  auto data = report::load_episode(*input.db, episode.id, load);
  if (!data) {
    err << kPrefix << data.status().message() << "\n";
    return exit_code_for(data.status());
  }
  report::TimelineOptions render;
  render.width = options.width;
  const bool html = ends_with(options.output, ".html") || ends_with(options.output, ".htm");
  std::vector<report::TimelineCheck> checks;
  if (html && options.check) {
    report::CheckOptions check;
    check.rule_files = options.rules;
    check.load_library = !options.no_library;
    check.explain = options.why;
    auto result = report::run_check({input.db.get()}, {}, check);
    if (!result) {
      err << kPrefix << result.status().message() << "\n";
      return exit_code_for(result.status());
    }
    for (const report::CheckCase& c : result->cases) {
      if (c.episode_uuid == episode.uuid) checks.push_back(report::timeline_check(c));
    }
  }
  const std::string text =
      html ? report::render_timeline_html(*data, checks, render) : report::render_timeline_svg(*data, render);
  return write_page(options, text, data->tasks.size(), data->failures.size(), out, err);
}

Command setup_timeline(CLI::App& app) {
  auto options = std::make_shared<TimelineOptions>();
  Command command;
  CLI::App* sub =
      app.add_subcommand("timeline", "Draw one episode: task bars over time, occasions, robot path");
  sub->add_option("EPISODE", options->episode, "UUID, UUID prefix or name (in -d DB), or a log file");
  sub->add_option(
         "--compare", options->compare,
         "A B: two episodes (as EPISODE) aligned as cramq diff aligns them, on one page (-o out.html)")
      ->expected(2);
  sub->add_option("--db-b", options->db_b, "With --compare: the database of B (default: -d)");
  add_database_option(*sub, options->db, "Database (default: episodes.db)");
  sub->add_option("-o,--output", options->output,
                  "out.svg or out.html; - for SVG on standard output (refused on a terminal unless -o -)")
      ->type_name("FILE");
  sub->add_option("--width", options->width, "Width of the picture in px (default: 1400)")
      ->check(CLI::Range(600, 20000));
  sub->add_option("--max-path-points", options->max_path_points, "Robot path samples drawn (default: 1000)")
      ->check(CLI::Range(2, 1000000));
  sub->add_flag("--check", options->check, "HTML: run the error rules and show this episode's results");
  sub->add_flag("--why", options->why,
                "With --check: explain each finding; clicking it on the page highlights its proof's tasks, "
                "failures and times");
  sub->add_option("--rules", options->rules, "With --check: extra rule files (.dl)");
  sub->add_flag("--no-lib,--no-library", options->no_library,
                "With --check: do not load the standard library");
  auto verbosity = std::make_shared<Verbosity>();
  add_verbosity(*sub, *verbosity);
  command.app = sub;
  command.run = [options, verbosity](std::ostream& out, std::ostream& err) {
    // The shared output conventions (docs/cli.md), before the picture is drawn.
    const std::string extension = std::filesystem::path(options->output).extension().string();
    // No extension (a device, a plain name) stays SVG; a picture format cramq does not write is an error.
    if (!extension.empty() && extension != ".svg" && extension != ".html" && extension != ".htm") {
      err << "cramq timeline: " << options->output << ": unknown extension `" << extension
          << "` (.svg or .html; -o - writes SVG to standard output)\n";
      return static_cast<int>(kExitBadInput);
    }
    if (Status s = refuse_terminal(detect_terminal().stdout_tty, options->output, "SVG"); !s) {
      err << "cramq timeline: " << s.message() << "\n";
      return static_cast<int>(kExitBadInput);
    }
    TimelineOptions run = *options;
    if (run.output == "-") run.output.clear();
    run.quiet = verbosity->quiet;
    return run_timeline(run, out, err);
  };
  return command;
}

}  // namespace cramq::cli
