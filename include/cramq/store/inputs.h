// What a command accepts as the episodes to work on, opened as one database: a cramq database file
// or a PostgreSQL URL (is_postgres_url; opened read-only), a log file (a cramq log or a behaviour-tree
// .btlog/.btdb), or a directory of logs (such files directly inside it). Logs are imported into a temporary
// database (import_to_temporary) deleted when the OpenedInput is destroyed. Used by `query`, `repl`, `check`,
// `diff` and `timeline`, so that they accept the same inputs and say the same thing about bad ones. Never
// throws, never prints.
//
// Every path is classified before anything is opened, with one message and one status each (all of
// them bad input, exit 2 in the CLI): NotFound for a missing path or a dangling symbolic link,
// InvalidArgument for a symbolic link loop, a file that cannot be read (permission), and a path that
// is neither a regular file nor a directory (FIFO, device such as /dev/null, socket) — a FIFO would
// otherwise block the open. A regular file starting with SQLite's header is a database; one starting
// with the log magic, or named `*.cramlog`/`*.btlog`/`*.btdb`/`*.db3`, is a log (a .btdb before the SQLite
// header test: it is SQLite too); any other file is opened as a database, so that
// `query X.db` on an empty or text file says what `import -d X.db` says ("not a cramq database").
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "cramq/core/status.h"
#include "cramq/store/database.h"
#include "cramq/store/importer.h"

namespace cramq::store {

enum class InputKind { kDatabase, kLog, kLogDirectory };

// The kind of `path`, or why it cannot be an input (messages start with the path).
Result<InputKind> classify_input(const std::string& path);

struct OpenedInput {
  std::unique_ptr<Database> db;
  bool imported = false;              // db is a temporary database made from logs
  bool collection = false;            // a database or a directory (many episodes), not one log file
  std::vector<std::string> warnings;  // from the import, one line each (salvaged tails, ...)
};

// One database from `paths`: exactly one database file, or any number of log files and directories
// (all their logs in one temporary database). A database mixed with other inputs is InvalidArgument;
// so is a directory without logs. Otherwise the classification's, the database's or the importer's
// error. `import_options` are the temporary import's (a behaviour-tree mapping, say).
Result<OpenedInput> open_inputs(const std::vector<std::string>& paths,
                                const ImportOptions& import_options = {});

}  // namespace cramq::store
