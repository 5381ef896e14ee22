#include "check_command.h"

#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <memory>

#include "commands.h"
#include "cramq/core/display_text.h"
#include "cramq/report/check.h"
#include "cramq/report/check_html.h"
#include "cramq/report/inputs.h"
#include "cramq/store/database.h"
#include "exit_codes.h"
#include "output.h"
#include "records.h"

namespace cramq::cli {
namespace {}  // namespace

int run_check(const CheckOptions& options, std::ostream& out, std::ostream& err) {
  auto format = resolve_record_format(options.records);
  if (!format) {
    err << "cramq check: " << format.status().message() << "\n";
    return kExitBadInput;
  }
  std::vector<std::string> paths = options.inputs;
  if (!options.db.empty()) paths.insert(paths.begin(), options.db);
  if (paths.empty()) paths.push_back(store::kDefaultDatabaseName);
  std::vector<report::Input> inputs;
  std::vector<store::Database*> databases;
  std::vector<std::string> sources;
  for (const std::string& path : paths) {
    auto input = report::open_input(path);
    if (!input) {
      err << "cramq check: " << input.status().message() << "\n";
      return exit_code_for(input.status());
    }
    for (const std::string& w : input->warnings) err << "cramq check: warning: " << w << "\n";
    databases.push_back(input->db.get());
    sources.push_back(path);
    inputs.push_back(std::move(*input));
  }
  report::Baseline baseline;
  if (!options.baseline.empty()) {
    auto read = report::read_baseline(options.baseline);
    if (!read) {
      err << "cramq check: " << read.status().message() << "\n";
      return exit_code_for(read.status());
    }
    baseline = std::move(*read);
  }
  report::CheckOptions check;
  check.rule_files = options.rules;
  check.library_dirs = options.library_dirs;
  check.load_library = !options.no_library;
  check.explain = options.why;
  const bool bar = options.progress && !options.verbosity.quiet && ::isatty(STDERR_FILENO);
  if (bar) {
    check.progress = [&err](std::size_t done, std::size_t total) {
      const std::size_t width = 30;
      const std::size_t filled = total == 0 ? width : done * width / total;
      err << "\rchecking [" << std::string(filled, '#') << std::string(width - filled, ' ') << "] " << done
          << "/" << total << " rule runs" << std::flush;
      if (done == total) err << "\n";
    };
  }
  auto result = report::run_check(databases, sources, check, baseline);
  if (!result) {
    err << "cramq check: " << result.status().message()
        << (result.status().message().ends_with("\n") ? "" : "\n");
    return exit_code_for(result.status());
  }
  const report::CheckReport& report = *result;
  const std::pair<const std::string*, std::string> outputs[] = {
      {&options.junit, options.junit.empty() ? "" : report::format_junit(report)},
      {&options.json, options.json.empty() ? "" : report::format_check_json(report)},
      {&options.markdown, options.markdown.empty() ? "" : report::format_check_markdown(report)},
      {&options.write_baseline, options.write_baseline.empty() ? "" : report::format_baseline(report)},
  };
  for (const auto& [path, text] : outputs) {
    if (path->empty()) continue;
    if (Status s = write_output_file(*path, text); !s) {
      err << "cramq check: " << s.message() << "\n";
      return kExitFailure;
    }
  }
  if (!options.html_dir.empty()) {
    if (Status s = report::write_check_html(options.html_dir, databases, report); !s) {
      err << "cramq check: " << s.message() << "\n";
      return exit_code_for(s);
    }
  }

  Status written = write_output(options.records.output, out, [&](std::ostream& sink) {
    if (*format == RecordFormat::kJson) {
      sink << report::format_check_json(report);
      return Status::ok();
    }
    if (*format != RecordFormat::kTable) {
      std::vector<Record> records;
      for (const report::CheckCase& c : report.cases) {
        for (const report::Finding& f : c.findings) {
          Record r;
          r["episode"] = valid_utf8(c.episode_name);
          r["uuid"] = c.episode_uuid;
          r["rule"] = c.rule;
          r["answer"] = valid_utf8(f.answer);
          r["t_ns"] = f.t >= 0 ? Record(f.t) : Record(nullptr);
          r["accepted"] = f.accepted;
          records.push_back(std::move(r));
        }
      }
      write_records(*format, records, sink);
      return Status::ok();
    }
    const bool colour = options.colour && options.records.output.empty();
    std::size_t shown = 0;
    const std::size_t cap = options.verbosity.verbose ? SIZE_MAX : 50;
    for (const report::CheckCase& c : report.cases) {
      for (const report::Finding& f : c.findings) {
        if (f.accepted) continue;
        if (++shown > cap) continue;
        sink << paint(colour, Colour::kBold, display_text(c.episode_name)) << ": "
             << paint(colour, Colour::kRed, display_text(f.answer))
             << (f.t >= 0 ? " at " + format_time(f.t) : std::string()) << "\n";
      }
    }
    if (shown > cap) sink << "... " << shown - cap << " more findings (-v shows all)\n";
    for (const report::DamagedEpisode& d : report.damaged) {
      sink << paint(colour, Colour::kBold, display_text(d.episode_name)) << ": "
           << paint(colour, Colour::kRed, "log " + display_text(d.summary())) << "\n";
    }
    if (!options.verbosity.quiet) {
      sink << report.episodes << " episodes, " << report.rules.size() << " error rules: "
           << paint(colour && report.new_findings() > 0, Colour::kRed,
                    std::to_string(report.new_findings()) + " new findings")
           << ", " << report.accepted_findings() << " accepted by the baseline";
      if (!report.damaged.empty()) sink << ", " << report.damaged.size() << " logs not read whole";
      sink << "\n";
    }
    return Status::ok();
  });
  if (!written) {
    err << "cramq check: " << written.message() << "\n";
    return kExitFailure;
  }
  if (!options.write_baseline.empty()) return kExitOk;  // every finding is now accepted
  // A log not read whole fails the check as a finding does: its episode was checked only in part.
  return report.new_findings() > 0 || !report.damaged.empty() ? kExitFindings : kExitOk;
}

Command setup_check(CLI::App& app) {
  auto options = std::make_shared<CheckOptions>();
  Command command;
  CLI::App* sub =
      app.add_subcommand("check", "Run every error rule (name ending in Error) over every episode");
  sub->add_option("INPUT", options->inputs,
                  "Databases, log files or directories of logs (default: episodes.db)");
  add_database_option(*sub, options->db, "An episode database (one more input)");
  add_record_output(*sub, options->records);
  sub->add_option("--rules", options->rules, "Extra rule files (.dl)");
  sub->add_option("-L,--lib,--library-dir", options->library_dirs,
                  "add a rule directory before the standard library (repeatable, in order)");
  sub->add_flag("--no-lib,--no-library", options->no_library, "Do not load the standard library of rules");
  sub->add_flag("--why", options->why, "Explain each finding (its rule, facts and intervals) in the reports");
  sub->add_option("--junit", options->junit, "Write JUnit XML here");
  sub->add_option("--json", options->json, "Write the JSON report here (as -o FILE.json)")->type_name("FILE");
  sub->add_option("--markdown", options->markdown, "Write a Markdown summary here (a CI job summary)");
  sub->add_option("--baseline", options->baseline, "Accepted findings: they do not fail the run");
  sub->add_option("--write-baseline", options->write_baseline,
                  "Write every current finding as a baseline file");
  sub->add_option("--html", options->html_dir, "Write a timeline page per episode and an index.html here");
  add_verbosity(*sub, options->verbosity);
  command.app = sub;
  command.run = [options](std::ostream& out, std::ostream& err) {
    options->colour = detect_terminal().colour_out;
    return run_check(*options, out, err);
  };
  return command;
}

}  // namespace cramq::cli
