// The PostgreSQL schema (schema.sql, embedded at build time): creation in an empty database and the
// checks that a database is cramq's, of this version, with every table and column of the SQLite
// schema (so that the two cannot drift apart: a column added to src/store/schema.sql and not here is
// refused on the first open).
#pragma once

#include <map>
#include <set>
#include <string>

#include "connection.h"
#include "cramq/core/status.h"
#include "cramq/store/database.h"

namespace cramq::store::postgres {

// The text of src/store/postgres/schema.sql.
const char* schema_sql();
// How many hash partitions each per-episode table gets when the schema is created.
inline constexpr int kPartitions = 8;

// The tables of the SQLite schema with their columns (database.cpp reads them from schema_sql()).
using TableColumns = std::map<std::string, std::set<std::string>>;

// Creates the schema when `create` and the database has no tables; then checks the version and the
// tables against `sqlite_tables`. Messages start with the connection's display name.
Status ensure_schema(Connection& connection, bool create, const TableColumns& sqlite_tables);

}  // namespace cramq::store::postgres
