// Import into PostgreSQL: the same rows as the SQLite import, by way of it. Each file is first imported
// by the SQLite importer into a temporary SQLite database (so there is one importer, one set of
// derived tables and one set of rules for damaged logs), then each episode is copied to the server:
//   1. its terms, in one short transaction under an advisory lock (terms are shared and hash-consed
//      by their key; compound keys hold their arguments' ids and designator keys the episode, so keys
//      are recomputed with the server's ids; `Desig#N` texts name the server's term id);
//   2. its rows, in one transaction: the episodes row first (uuid UNIQUE: a concurrent importer of the
//      same log makes this one an `already present`), then every per-episode table by binary COPY with
//      the ids remapped (tasks and failures from the server's sequences).
// Readers never see a half episode (one transaction); concurrent importers of different logs wait for
// each other only while interning terms. A failed copy leaves at most terms no episode uses (terms
// are never deleted, as on SQLite), never rows of the episode.
#pragma once

#include <string>
#include <vector>

#include "cramq/store/database.h"
#include "cramq/store/importer.h"

namespace cramq::store::postgres {

// import_file for a PostgreSQL Database (db.backend() == Backend::kPostgres); the same contract.
Result<std::vector<ImportOutcome>> import_file(Database& db, const std::string& path,
                                               const ImportOptions& opts);

}  // namespace cramq::store::postgres
