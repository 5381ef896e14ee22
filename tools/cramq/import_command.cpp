#include "import_command.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "commands.h"
#include "cramq/btcpp/btcpp.h"
#include "cramq/store/database.h"
#include "cramq/store/importer.h"
#include "exit_codes.h"
#include "records.h"

namespace cramq::cli {

namespace {

// A one-line progress bar redrawn with '\r'. The overall fraction is by bytes: logs already imported
// count whole; within the current log the reader's decoded bytes are scaled by the compression ratio
// of the logs before it (unknown for the first log, which then shows events/s without an ETA).
class ProgressBar {
 public:
  ProgressBar(std::ostream& err, std::uint64_t total_bytes, std::size_t logs)
      : err_(err), total_bytes_(total_bytes), logs_(logs) {}

  void start_log(std::size_t index) { index_ = index; }
  void update(const store::ImportProgress& p) {
    if (p.finished) {
      done_bytes_ += p.file_bytes;
      if (p.bytes_decoded > 0) {
        decoded_ += p.bytes_decoded;
        stored_ += p.file_bytes;
      }
      return;
    }
    std::uint64_t current = 0;
    bool known = stored_ > 0 && decoded_ > 0;
    if (known) {
      const double ratio = static_cast<double>(stored_) / static_cast<double>(decoded_);
      current = std::min<std::uint64_t>(p.file_bytes, static_cast<std::uint64_t>(p.bytes_decoded * ratio));
    }
    const double fraction =
        total_bytes_ > 0 ? static_cast<double>(done_bytes_ + current) / static_cast<double>(total_bytes_)
                         : 0.0;
    const double rate = p.elapsed_seconds > 0 ? static_cast<double>(p.events) / p.elapsed_seconds : 0.0;
    const int width = 30;
    const int filled = static_cast<int>(fraction * width);
    char line[160];
    std::string bar(static_cast<std::size_t>(std::clamp(filled, 0, width)), '=');
    bar.resize(width, ' ');
    if (known && current > 0 && fraction > 0) {
      // ETA from the rate of the current log in bytes.
      const double bytes_rate = static_cast<double>(current) / std::max(p.elapsed_seconds, 1e-9);
      const double eta = static_cast<double>(total_bytes_ - std::min(total_bytes_, done_bytes_ + current)) /
                         std::max(bytes_rate, 1.0);
      std::snprintf(line, sizeof line, "\r[%s] %3.0f%%  log %zu/%zu  %.2fM events/s  ETA %.0fs ", bar.c_str(),
                    fraction * 100, index_ + 1, logs_, rate / 1e6, eta);
    } else {
      std::snprintf(line, sizeof line, "\r[%s] %3.0f%%  log %zu/%zu  %.2fM events/s  ETA --   ", bar.c_str(),
                    fraction * 100, index_ + 1, logs_, rate / 1e6);
    }
    err_ << line << std::flush;
    drawn_ = true;
  }
  // Clears the bar before a normal line is printed.
  void clear() {
    if (!drawn_) return;
    err_ << "\r" << std::string(100, ' ') << "\r" << std::flush;
    drawn_ = false;
  }

 private:
  std::ostream& err_;
  std::uint64_t total_bytes_;
  std::size_t logs_;
  std::size_t index_ = 0;
  std::uint64_t done_bytes_ = 0;
  std::uint64_t decoded_ = 0;
  std::uint64_t stored_ = 0;
  bool drawn_ = false;
};

}  // namespace

int run_import(const ImportOptions& options, std::ostream& out, std::ostream& err) {
  int exit = kExitOk;
  auto worse = [&exit](int code) { exit = std::max(exit, code); };

  store::ImportOptions import_options;
  if (!options.map.empty()) {
    auto mapping = btcpp::load_mapping(options.map);
    if (!mapping) {
      err << "cramq import: error: " << mapping.status().message() << "\n";
      return kExitBadInput;
    }
    import_options.source.bt_mapping = *mapping;
  }
  std::vector<std::string> logs;
  for (const std::string& input : options.inputs) {
    Result<std::vector<std::string>> found = store::list_logs(input);
    if (!found) {
      err << "cramq import: error: " << found.status().message() << "\n";
      worse(kExitBadInput);
      continue;
    }
    if (found->empty()) {
      err << "cramq import: error: " << input
          << ": no *.cramlog, *.btlog or *.btdb files in this directory\n";
      worse(kExitBadInput);
    }
    logs.insert(logs.end(), found->begin(), found->end());
  }
  if (logs.empty()) {
    if (exit == kExitOk) {
      err << "cramq import: error: no logs given\n";
      worse(kExitBadInput);
    }
    return exit;
  }

  auto format = resolve_record_format(options.records);
  if (!format) {
    err << "cramq import: error: " << format.status().message() << "\n";
    return kExitBadInput;
  }
  const bool table = *format == RecordFormat::kTable;
  const bool lines = table && options.verbosity.verbose && !options.verbosity.quiet;
  std::vector<Record> records;
  std::error_code exists_ec;
  const bool existed = std::filesystem::exists(std::filesystem::symlink_status(options.database, exists_ec));
  Result<std::unique_ptr<store::Database>> db =
      store::Database::open(options.database, store::OpenMode::kCreate);
  if (!db) {
    err << "cramq import: error: " << db.status().message() << "\n";
    return std::max(exit, exit_code_for(db.status()));
  }

  std::uint64_t total_bytes = 0;
  for (const std::string& log : logs) {
    std::error_code ec;
    total_bytes += std::filesystem::file_size(log, ec);
  }
  ProgressBar bar(err, total_bytes, logs.size());
  import_options.replace = options.replace;
  import_options.decode_thread = options.decode_thread;
  if (options.progress) import_options.progress = [&bar](const store::ImportProgress& p) { bar.update(p); };

  std::size_t imported = 0, present = 0, failed = 0;
  for (std::size_t i = 0; i < logs.size(); ++i) {
    bar.start_log(i);
    Result<std::vector<store::ImportOutcome>> outcomes = store::import_file(**db, logs[i], import_options);
    bar.clear();
    if (!outcomes) {
      ++failed;
      err << "cramq import: error: " << outcomes.status().message() << "\n";
      worse(exit_code_for(outcomes.status()));
      if (!table) {
        Record r;
        r["file"] = logs[i];
        r["status"] = "failed";
        r["error"] = outcomes.status().message();
        records.push_back(std::move(r));
      }
      continue;
    }
    for (const store::ImportOutcome& o : *outcomes) {
      if (!table) {
        Record r;
        r["file"] = logs[i];
        r["status"] = o.already_present ? "already present" : o.replaced ? "replaced" : "imported";
        r["episode"] = o.episode;
        r["uuid"] = o.uuid;
        r["events"] = o.already_present ? Record(nullptr) : Record(o.events);
        r["integrity"] = o.already_present ? Record(nullptr) : Record(log::integrity_name(o.integrity));
        records.push_back(std::move(r));
      }
      if (o.already_present) {
        ++present;
        if (lines) {
          out << "already present " << logs[i] << ": episode " << o.episode << " (" << o.uuid << ")\n";
        }
        continue;
      }
      ++imported;
      if (lines) {
        out << (o.replaced ? "replaced " : "imported ") << logs[i] << ": episode " << o.episode << " ("
            << o.uuid << "), " << o.events << " events";
        if (o.integrity != log::Integrity::kComplete) out << ", " << log::integrity_name(o.integrity);
        out << "\n";
      }
      // A damaged log (chunks lost in the middle) is imported as far as it could be read, but it is an
      // error: data the user has is missing. A torn tail is the normal result of a crash: a warning.
      const bool damaged = o.integrity == log::Integrity::kDamaged;
      for (std::size_t w = 0; w < o.warnings.size(); ++w) {
        const bool as_error = damaged && w == 0;
        err << "cramq import: " << (as_error ? "error: " : "warning: ") << logs[i] << ": " << o.warnings[w]
            << "\n";
      }
      if (damaged) worse(kExitBadInput);
    }
  }
  if (imported > 0) {
    Status stats = (*db)->update_planner_statistics();
    if (!stats) {
      err << "cramq import: error: " << stats.message() << "\n";
      worse(exit_code_for(stats));
    }
  }
  if (options.compact) {
    Status compacted = (*db)->compact();
    if (!compacted) {
      err << "cramq import: error: " << compacted.message() << "\n";
      worse(exit_code_for(compacted));
    } else if (lines) {
      out << "compacted " << options.database << "\n";
    }
  }
  if (!table) {
    write_records(*format, records, out);
  } else if (!options.verbosity.quiet) {
    out << imported << " imported, " << present << " already present";
    if (present > 0 && !options.replace) out << " (--replace imports them again)";
    out << ", " << failed << " failed; database " << options.database << "\n";
  }
  // A URL (postgresql://) names no file of ours.
  if (!existed && imported == 0 && present == 0 && options.database.find("://") == std::string::npos) {
    // Nothing went in: the file this run created is no database anyone asked for.
    db->reset();
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
      std::error_code ec;
      std::filesystem::remove(options.database + suffix, ec);
    }
  }
  return exit;
}

Command setup_import(CLI::App& app) {
  auto options = std::make_shared<ImportOptions>();
  Command command;
  command.app = app.add_subcommand("import", "Import episode logs into an indexed SQLite database");
  command.app
      ->add_option("logs", options->inputs, "Log files (.cramlog, .btlog, .btdb) or directories of logs")
      ->required();
  add_database_option(*command.app, options->database,
                      "Database file (created if missing; default: episodes.db)");
  command.app->add_flag("--replace", options->replace, "Re-import episodes already in the database");
  command.app->add_option(
      "--map", options->map,
      "Goals and effects of behaviour-tree nodes, for .btlog/.btdb files (docs/btcpp.md)");
  command.app->add_flag("--compact", options->compact,
                        "Rewrite the database file at the end so that each table and index is contiguous "
                        "(VACUUM; for a bulk import: queries then read pages that lie together)");
  command.app->add_flag("--decode-thread", options->decode_thread,
                        "Decode each log on a second thread while this one writes SQLite");
  add_record_output(*command.app, options->records, false);
  add_verbosity(*command.app, options->verbosity);
  command.run = [options](std::ostream& out, std::ostream& err) {
    ImportOptions run_options = *options;
    run_options.progress = detect_terminal().stderr_tty && !run_options.verbosity.quiet;
    return run_import(run_options, out, err);
  };
  return command;
}

}  // namespace cramq::cli
