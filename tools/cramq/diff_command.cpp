#include "diff_command.h"

#include <filesystem>
#include <memory>
#include <optional>

#include "commands.h"
#include "cramq/core/display_text.h"
#include "cramq/core/readable.h"
#include "cramq/report/diff.h"
#include "cramq/report/inputs.h"
#include "cramq/store/database.h"
#include "exit_codes.h"
#include "records.h"

namespace cramq::cli {
namespace {

// One side of the comparison: a database, and the episode in it (none: compare all, batch mode).
struct Side {
  report::Input input;
  std::optional<report::EpisodeSummary> episode;
};

Result<Side> resolve_side(const std::string& arg, const std::string& db_path) {
  Side side;
  // symlink_status: a symbolic link loop is an input (store::classify_input says so), not an episode
  // name, and the non-throwing overload, so that no std::filesystem exception escapes (#14 item 18).
  std::error_code ec;
  if (store::is_postgres_url(arg) || std::filesystem::exists(std::filesystem::symlink_status(arg, ec))) {
    auto input = report::open_input(arg);
    if (!input) return input.status();
    side.input = std::move(*input);
    if (!side.input.collection) {
      auto episodes = report::list_episodes(*side.input.db);
      if (!episodes) return episodes.status().with_context(arg);
      if (episodes->size() != 1) return Status::invalid_argument(arg + ": expected one episode in the log");
      side.episode = episodes->front();
    }
    return side;
  }
  auto db = store::Database::open(db_path, store::OpenMode::kReadOnly);
  if (!db) {
    return Status(db.status().code(),
                  "'" + arg + "' is not a file; looking it up as an episode: " + db.status().message());
  }
  side.input.db = std::move(*db);
  side.input.path = db_path;
  side.input.collection = true;
  auto episode = report::find_episode(*side.input.db, arg);
  if (!episode) return episode.status().with_context(db_path);
  side.episode = *episode;
  return side;
}

// "50%,0.5s": a percentage and/or a time, in any order.
Status parse_threshold(const std::string& text, report::DiffOptions& options) {
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = std::min(text.find(',', pos), text.size());
    const std::string part = text.substr(pos, comma - pos);
    std::size_t used = 0;
    double number = 0;
    try {
      number = std::stod(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    const std::string unit = part.substr(used);
    if (used == 0 || number < 0) {
      return Status::invalid_argument("--duration-threshold: '" + part + "' is not a number with %, s or ms");
    }
    if (unit == "%") {
      options.duration_ratio = number / 100.0;
    } else if (unit == "s") {
      options.duration_min = static_cast<TimeNs>(number * 1e9);
    } else if (unit == "ms") {
      options.duration_min = static_cast<TimeNs>(number * 1e6);
    } else {
      return Status::invalid_argument("--duration-threshold: '" + part + "' needs a unit: %, s or ms");
    }
    pos = comma + 1;
  }
  return Status::ok();
}

// A collection side in single-episode mode: fine when it holds exactly one episode.
Status pick_single(Side& side) {
  if (side.episode) return Status::ok();
  auto episodes = report::list_episodes(*side.input.db);
  if (!episodes) return episodes.status().with_context(side.input.path);
  if (episodes->size() != 1) {
    return Status::invalid_argument(side.input.path + " holds " + std::to_string(episodes->size()) +
                                    " episodes; name one (UUID or name, with -d) or give two databases");
  }
  side.episode = episodes->front();
  return Status::ok();
}

// The category word of each difference line in colour: what B lacks red, what B adds green, the rest
// yellow.
// Each line of `text` cut to `columns` (ending in `…`); 0: unchanged. Before colouring, so that the
// escapes do not count.
std::string cut_lines(const std::string& text, std::size_t columns) {
  if (columns == 0) return text;
  std::string result;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    result += truncate_columns(text.substr(pos, end - pos), columns);
    if (end < text.size()) result += '\n';
    pos = end + 1;
  }
  return result;
}

std::string colour_diff(bool on, const std::string& text) {
  if (!on) return text;
  std::string result;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(pos, end - pos);
    if (line.rfind("  ", 0) == 0 && line.size() > 2 && line[2] != ' ') {
      const std::size_t word_end = line.find(' ', 2);
      const std::string word =
          line.substr(2, word_end == std::string::npos ? std::string::npos : word_end - 2);
      const Colour colour = word == "missing" ? Colour::kRed
                            : word == "added" ? Colour::kGreen
                                              : Colour::kYellow;
      line = "  " + paint(true, colour, word) + (word_end == std::string::npos ? "" : line.substr(word_end));
    } else if (!line.empty()) {
      line = paint(true, Colour::kBold, line);
    }
    result += line;
    if (end < text.size()) result += '\n';
    pos = end + 1;
  }
  return result;
}

}  // namespace

int run_diff(const DiffOptions& options, std::ostream& out, std::ostream& err) {
  auto format = resolve_record_format(options.records);
  if (!format) {
    err << "cramq diff: " << format.status().message() << "\n";
    return kExitBadInput;
  }
  if (options.json) format = RecordFormat::kJson;
  report::DiffOptions diff_options;
  if (Status s = parse_threshold(options.duration_threshold, diff_options); !s) {
    err << "cramq diff: " << s.message() << "\n";
    return kExitBadInput;
  }
  auto fail_on = report::parse_diff_categories(options.fail_on);
  if (!fail_on) {
    err << "cramq diff: --fail-on: " << fail_on.status().message() << "\n";
    return kExitBadInput;
  }
  const std::string db_a = options.db.empty() ? store::kDefaultDatabaseName : options.db;
  const std::string db_b = options.db_b.empty() ? db_a : options.db_b;
  auto a = resolve_side(options.a, db_a);
  if (!a) {
    err << "cramq diff: A: " << a.status().message() << "\n";
    return exit_code_for(a.status());
  }
  auto b = resolve_side(options.b, db_b);
  if (!b) {
    err << "cramq diff: B: " << b.status().message() << "\n";
    return exit_code_for(b.status());
  }
  for (const Side* side : {&*a, &*b}) {
    for (const std::string& w : side->input.warnings) err << "cramq diff: warning: " << w << "\n";
  }

  Result<report::BatchDiff> diff = Status::internal("unset");
  if (!a->episode && !b->episode) {
    diff = report::diff_databases(*a->input.db, *b->input.db, diff_options);
  } else {
    Status picked = pick_single(*a);
    if (picked) picked = pick_single(*b);
    if (!picked) {
      err << "cramq diff: " << picked.message() << "\n";
      return exit_code_for(picked);
    }
    auto da = report::load_episode(*a->input.db, a->episode->id);
    auto dbb = report::load_episode(*b->input.db, b->episode->id);
    if (!da || !dbb) {
      const Status& s = da ? dbb.status() : da.status();
      err << "cramq diff: " << s.message() << "\n";
      return exit_code_for(s);
    }
    report::BatchDiff batch;
    batch.pairs.push_back(report::diff_episodes(*da, *dbb, diff_options));
    diff = std::move(batch);
  }
  if (!diff) {
    err << "cramq diff: " << diff.status().message() << "\n";
    return exit_code_for(diff.status());
  }
  // Names and goals come from logs: valid UTF-8 in JSON, and no terminal escapes in the text (#14 items 9,
  // 13).
  const int code = report::has_differences(*diff, *fail_on) ? kExitFindings : kExitOk;
  if (options.verbosity.quiet) return code;
  Status written = write_output(options.records.output, out, [&](std::ostream& sink) {
    switch (*format) {
      case RecordFormat::kJson:
        sink << valid_utf8(report::format_diff_json(*diff));
        break;
      case RecordFormat::kTable:
        sink << colour_diff(options.colour && options.records.output.empty(),
                            cut_lines(display_text(report::format_diff_text(*diff), Newlines::kKeep),
                                      options.wide ? 0 : options.columns));
        break;
      case RecordFormat::kCsv:
      case RecordFormat::kJsonl: {
        std::vector<Record> records;
        for (const report::EpisodeDiff& pair : diff->pairs) {
          for (const report::Difference& d : pair.differences) {
            Record r;
            r["a"] = valid_utf8(pair.a.name);
            r["b"] = valid_utf8(pair.b.name);
            r["category"] = report::diff_category_name(d.category);
            r["subject"] = valid_utf8(d.subject);
            r["a_value"] = valid_utf8(d.a);
            r["b_value"] = valid_utf8(d.b);
            r["detail"] = valid_utf8(d.detail);
            records.push_back(std::move(r));
          }
        }
        write_records(*format, records, sink);
        break;
      }
    }
    return Status::ok();
  });
  if (!written) {
    err << "cramq diff: " << written.message() << "\n";
    return kExitFailure;
  }
  return code;
}

Command setup_diff(CLI::App& app) {
  auto options = std::make_shared<DiffOptions>();
  Command command;
  CLI::App* sub = app.add_subcommand("diff", "Compare two episodes (or two databases / log directories)");
  sub->add_option("A", options->a, "Episode (UUID, UUID prefix, name), log file, database or log directory")
      ->required();
  sub->add_option("B", options->b, "The same for the other side")->required();
  add_database_option(*sub, options->db, "Database the episodes are looked up in (default: episodes.db)");
  sub->add_option("--db-b", options->db_b, "Database for B when it differs from A's");
  sub->add_option("--duration-threshold", options->duration_threshold,
                  "Report duration changes above both a ratio and a time (default: 50%,0.5s)");
  sub->add_option("--fail-on", options->fail_on,
                  "Categories that make the exit status 1: added,missing,outcome,failures,retries,goals,"
                  "duration,occasions,episodes, all (default) or none");
  sub->add_flag("--json", options->json, "")->group("");  // the old spelling of --format json
  add_record_output(*sub, options->records);
  sub->add_flag("--wide", options->wide, "Do not cut the text's lines to the terminal's width");
  add_verbosity(*sub, options->verbosity);
  command.app = sub;
  command.run = [options](std::ostream& out, std::ostream& err) {
    const Terminal terminal = detect_terminal();
    options->colour = terminal.colour_out;
    // As query's tables: the text is cut to a terminal's width (COLUMNS, else its own), never in a file
    // or a pipe.
    const bool to_stdout = options->records.output.empty() || options->records.output == "-";
    options->columns = to_stdout && terminal.stdout_tty ? terminal.columns : 0;
    return run_diff(*options, out, err);
  };
  return command;
}

}  // namespace cramq::cli
