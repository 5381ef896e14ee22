#include "timeline_command.h"

#include <filesystem>
#include <fstream>
#include <memory>

#include "commands.h"
#include "cramq/core/display_text.h"
#include "cramq/report/check.h"
#include "cramq/report/check_html.h"
#include "cramq/report/episode.h"
#include "cramq/report/inputs.h"
#include "cramq/report/timeline.h"
#include "cramq/store/database.h"
#include "exit_codes.h"
#include "output.h"

namespace cramq::cli {
namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

int run_timeline(const TimelineOptions& options, std::ostream& out, std::ostream& err) {
  if (options.why && !options.check) {
    err << "cramq timeline: --why explains the findings of --check; add --check\n";
    return kExitBadInput;
  }
  report::Input input;
  std::optional<report::EpisodeSummary> episode;
  // symlink_status: a symbolic link loop is an input (store::classify_input says so), not an episode
  // name, and the non-throwing overload, so that no std::filesystem exception escapes (#14 item 18).
  std::error_code ec;
  if (std::filesystem::exists(std::filesystem::symlink_status(options.episode, ec))) {
    auto opened = report::open_input(options.episode);
    if (!opened) {
      err << "cramq timeline: " << opened.status().message() << "\n";
      return exit_code_for(opened.status());
    }
    input = std::move(*opened);
    for (const std::string& w : input.warnings) err << "cramq timeline: warning: " << w << "\n";
    auto episodes = report::list_episodes(input.db->handle());
    if (!episodes) {
      err << "cramq timeline: " << episodes.status().message() << "\n";
      return exit_code_for(episodes.status());
    }
    if (episodes->size() != 1) {
      err << "cramq timeline: " << options.episode << " holds " << episodes->size()
          << " episodes; give one episode (UUID or name) and -d " << options.episode << "\n";
      return kExitBadInput;
    }
    episode = episodes->front();
  } else {
    const std::string db_path = options.db.empty() ? store::kDefaultDatabaseName : options.db;
    auto db = store::Database::open(db_path, store::OpenMode::kReadOnly);
    if (!db) {
      err << "cramq timeline: " << db.status().message() << "\n";
      return exit_code_for(db.status());
    }
    input.db = std::move(*db);
    auto found = report::find_episode(input.db->handle(), options.episode);
    if (!found) {
      err << "cramq timeline: " << db_path << ": " << found.status().message() << "\n";
      return exit_code_for(found.status());
    }
    episode = *found;
  }

  report::LoadOptions load;
  load.robot_path = true;
  load.max_path_points = options.max_path_points;
  auto data = report::load_episode(input.db->handle(), episode->id, load);
  if (!data) {
    err << "cramq timeline: " << data.status().message() << "\n";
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
      err << "cramq timeline: " << result.status().message() << "\n";
      return exit_code_for(result.status());
    }
    for (const report::CheckCase& c : result->cases) {
      if (c.episode_uuid != episode->uuid) continue;
      checks.push_back(report::timeline_check(c));
    }
  }
  const std::string text =
      html ? report::render_timeline_html(*data, checks, render) : report::render_timeline_svg(*data, render);
  if (options.output.empty()) {
    out << valid_utf8(text);
    return kExitOk;
  }
  if (Status written = write_output_file(options.output, valid_utf8(text)); !written) {
    err << "cramq timeline: " << written.message() << "\n";
    return kExitFailure;
  }
  out << "wrote " << options.output << " (" << data->tasks.size() << " tasks, " << data->failures.size()
      << " failures)\n";
  return kExitOk;
}

Command setup_timeline(CLI::App& app) {
  auto options = std::make_shared<TimelineOptions>();
  Command command;
  CLI::App* sub =
      app.add_subcommand("timeline", "Draw one episode: task bars over time, occasions, robot path");
  sub->add_option("EPISODE", options->episode, "UUID, UUID prefix or name (in -d DB), or a log file")
      ->required();
  sub->add_option("-d,--db", options->db, "Database (default: episodes.db)");
  sub->add_option("-o,--output", options->output, "out.svg or out.html (default: SVG on standard output)");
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
  command.app = sub;
  command.run = [options](std::ostream& out, std::ostream& err) { return run_timeline(*options, out, err); };
  return command;
}

}  // namespace cramq::cli
