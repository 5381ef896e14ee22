// cramq::store importer — one episode log into the tables of docs/schema.md.
//
// Each log is imported in one SQLite transaction (BEGIN IMMEDIATE ... COMMIT): the episode lands whole
// or not at all, whatever fails in between (a SQLite error, a log that turns out unreadable). An
// episode is identified by its log's UUID: importing a UUID already present is a no-op
// (already_present = true) unless `replace` is set, in which case the old episode's rows are deleted
// and the log imported again, in the same transaction. Terms are hash-consed across episodes and never
// deleted. Damage in the log (torn tail, dropped chunks) is not an error: what the Reader salvaged is
// imported, the episode is marked truncated or damaged, and a warning says so. Errors are returned only
// when nothing can be imported (NotFound, Corruption "not a cramq log", NotSupported, IOError) or the
// database refused the transaction; the database is then unchanged.
// Thread-safety: as Database (one importer per connection at a time). Never throws, never prints.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cramq/core/status.h"
#include "cramq/log/reader.h"
#include "cramq/source/episode_source.h"
#include "cramq/store/database.h"

namespace cramq::store {

struct ImportProgress {
  std::string log_path;
  std::uint64_t events = 0;         // event records imported so far from this log
  std::uint64_t bytes_decoded = 0;  // uncompressed chunk payload bytes read so far (ReadStats)
  std::uint64_t file_bytes = 0;     // the log's size on disk
  double elapsed_seconds = 0.0;     // since this log's import began
  bool finished = false;            // the last call for this log (after COMMIT)
};

struct ImportOptions {
  // Delete an episode of the same UUID and import the log again (otherwise: a no-op).
  bool replace = false;
  // Called every few hundred thousand events and once at the end of each log, on the importing
  // thread. May be empty.
  std::function<void(const ImportProgress&)> progress;
  // Decode the log on a second thread while this one writes SQLite (log::ReaderOptions::decode_thread).
  // The same rows, outcome and errors either way.
  bool decode_thread = false;
  // How foreign files are read (the behaviour-tree mapping of `--map`).
  source::SourceOptions source;
};

struct ImportOutcome {
  std::string uuid;              // 8-4-4-4-12 lowercase hex
  std::int64_t episode = 0;      // episodes.episode
  bool already_present = false;  // the UUID was in the database and replace was not set: nothing done
  bool replaced = false;         // the UUID was in the database and its episode was imported again
  log::Integrity integrity = log::Integrity::kComplete;
  std::uint64_t events = 0;           // event records imported (for already_present: the stored count)
  std::vector<std::string> warnings;  // one line each: salvage, an occasion end without begin, ...
};

// Imports one log file that holds one episode. Messages start with the log path.
Result<ImportOutcome> import_log(Database& db, const std::string& log_path, const ImportOptions& opts = {});

// Imports every episode of a file of episodes (source::open_source: a cramq log, a BehaviorTree.CPP
// .btlog, each session of a .btdb), each in its own transaction, in file order. A file that cannot be
// read whole is an error before any of its episodes is imported; an error in a later episode leaves
// the earlier ones imported (outcomes so far are lost with the error).
Result<std::vector<ImportOutcome>> import_file(Database& db, const std::string& path,
                                               const ImportOptions& opts = {});

// The log files named by `path`: the file itself, or every regular file directly inside a directory
// that source::is_episode_file accepts (*.cramlog, *.btlog, *.btdb, *.db3), sorted by name. NotFound when
// `path` does not exist; an empty list for a directory with no logs.
Result<std::vector<std::string>> list_logs(const std::string& path);

// For `cramq query LOG...`: a temporary database (Database::create_temporary, deleted on close) with
// every log in `logs` imported. The first log that cannot be imported at all is the error (its path in
// the message). Outcomes (warnings for truncated logs) go to `outcomes` when given.
Result<std::unique_ptr<Database>> import_to_temporary(const std::vector<std::string>& logs,
                                                      std::vector<ImportOutcome>* outcomes = nullptr,
                                                      const ImportOptions& opts = {});

}  // namespace cramq::store
