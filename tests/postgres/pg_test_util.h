// Helpers of the PostgreSQL tests: the throwaway cluster of the CTest fixture `postgres_cluster`
// (pg_cluster.sh, started before these tests and stopped after them, also when they fail), one fresh
// database per test, and canonical dumps of a cramq database on either backend for comparing them.
#pragma once

#include <libpq-fe.h>
#include <sqlite3.h>

#include <string>
#include <vector>

namespace cramq::testing::pg {

// The directory of the cluster's Unix socket (read from the fixture's state file); fails the test
// with the reason when the fixture did not run.
std::string socket_dir();
// A new empty database `name` (dropped first if a previous run left it); its URL,
// postgresql://postgres@/NAME?host=SOCKET_DIR.
std::string fresh_database(const std::string& name);
// A connection to the database of `url` (test fails if it cannot connect). PQfinish it.
PGconn* connect(const std::string& url);
// One row per line, columns separated by '|', NULL as \N; sorted.
std::vector<std::string> rows(PGconn* conn, const std::string& sql);
std::vector<std::string> rows(sqlite3* db, const std::string& sql);
std::string scalar(PGconn* conn, const std::string& sql);

// Every table of a cramq database as sorted text rows with database ids replaced by what they stand
// for (an episode by its UUID, a task, failure or designator by its episode and log id, a term by its
// text with designator references `Desig#N` so replaced), so that two databases made from the same
// logs dump the same whichever ids they allocated. Key: table name.
using Dump = std::vector<std::pair<std::string, std::vector<std::string>>>;
Dump dump(PGconn* conn);
Dump dump(sqlite3* db);

}  // namespace cramq::testing::pg
