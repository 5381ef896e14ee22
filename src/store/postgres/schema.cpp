#include "schema.h"

#include <string>

namespace cramq::store::postgres {

namespace {

// Any constant shared by every cramq: the advisory lock that serialises schema creation.
constexpr const char* kSchemaLock = "SELECT pg_advisory_xact_lock(7301850)";

struct SchemaTables {
  bool versioned = false;  // cramq_schema_version exists
  std::int64_t tables = 0;
};

// Both from one scan of pg_class, so from one snapshot: read by two statements, another importer's
// schema could commit between them (it creates every table and the version in one transaction), and
// its tables without the version would look like a foreign database's (eight importers starting on
// an empty database met that).
Result<SchemaTables> inspect_tables(Connection& c) {
  Result<Rows> rows = c.query(
      "SELECT count(*) FILTER (WHERE relname = 'cramq_schema_version'), count(*) FROM pg_class "
      "WHERE relnamespace = current_schema()::regnamespace AND relkind IN ('r', 'p', 'v', 'f')");
  if (!rows) return rows.status();
  return SchemaTables{rows->integer(0, 0) > 0, rows->integer(0, 1)};
}

Result<bool> has_version_table(Connection& c) {
  Result<Rows> rows = c.query("SELECT to_regclass('cramq_schema_version') IS NOT NULL");
  if (!rows) return rows.status();
  return rows->text(0, 0) == "t";
}

Status create_schema(Connection& c) {
  CRAMQ_RETURN_IF_ERROR(c.exec(schema_sql()));
  // The partitions of every partitioned table, named <table>_p<i>.
  Result<Rows> parents = c.query(
      "SELECT c.relname FROM pg_partitioned_table p JOIN pg_class c ON c.oid = p.partrelid "
      "WHERE c.relnamespace = current_schema()::regnamespace ORDER BY 1");
  if (!parents) return parents.status();
  std::string ddl;
  for (std::size_t r = 0; r < parents->size(); ++r) {
    const std::string table = parents->text(r, 0);
    for (int i = 0; i < kPartitions; ++i) {
      ddl += "CREATE TABLE " + table + "_p" + std::to_string(i) + " PARTITION OF " + table +
             " FOR VALUES WITH (MODULUS " + std::to_string(kPartitions) + ", REMAINDER " + std::to_string(i) +
             ");\n";
    }
  }
  CRAMQ_RETURN_IF_ERROR(c.exec(ddl));
  return c.exec("INSERT INTO cramq_schema_version VALUES (" + std::to_string(kSchemaVersion) + ")");
}

Status check_tables(Connection& c, const TableColumns& expected) {
  // The catalog itself, not information_schema.columns: that view checks privileges column by column
  // and costs a new session several times as much, on every open.
  Result<Rows> rows = c.query(
      "SELECT c.relname, a.attname FROM pg_attribute a JOIN pg_class c ON c.oid = a.attrelid "
      "WHERE c.relnamespace = current_schema()::regnamespace AND c.relkind IN ('r', 'p', 'v', 'f') "
      "AND NOT c.relispartition AND a.attnum > 0 AND NOT a.attisdropped");
  if (!rows) return rows.status();
  TableColumns have;
  for (std::size_t r = 0; r < rows->size(); ++r) have[rows->text(r, 0)].insert(rows->text(r, 1));
  for (const auto& [table, columns] : expected) {
    auto found = have.find(table);
    if (found == have.end()) {
      return Status::invalid_argument(c.display() + ": not a cramq database (no `" + table + "` table)");
    }
    for (const std::string& column : columns) {
      if (!found->second.count(column)) {
        return Status::invalid_argument(c.display() + ": not a cramq database (table `" + table +
                                        "` has no `" + column + "` column)");
      }
    }
  }
  return Status::ok();
}

}  // namespace

Status ensure_schema(Connection& c, bool create, const TableColumns& sqlite_tables) {
  Result<SchemaTables> found = inspect_tables(c);
  if (!found) return found.status();
  if (!found->versioned) {
    if (found->tables > 0) {
      return Status::invalid_argument(c.display() +
                                      ": not a cramq database (tables without a cramq_schema_version); "
                                      "use another database");
    }
    if (!create) {
      return Status::invalid_argument(c.display() +
                                      ": empty database, not a cramq database; create one with `cramq import "
                                      "LOG -d URL`");
    }
    CRAMQ_RETURN_IF_ERROR(c.exec("BEGIN"));
    Status status = c.exec(kSchemaLock);
    // Another importer may have created it while this one waited for the lock.
    Result<bool> now = status ? has_version_table(c) : Result<bool>(status);
    if (!now) status = now.status();
    if (status && !*now) status = create_schema(c);
    if (status) status = c.exec("COMMIT");
    if (!status) {
      c.rollback();
      return status;
    }
  }
  Result<Rows> version = c.query("SELECT max(version) FROM cramq_schema_version");
  if (!version) return version.status();
  const std::int64_t v = version->integer(0, 0);
  if (v > kSchemaVersion) {
    return Status::not_supported(c.display() + ": database schema version " + std::to_string(v) +
                                 " is newer than this cramq (" + std::to_string(kSchemaVersion) +
                                 "); use a newer cramq or import the logs into a new database");
  }
  // Version 5 changed SQLite's storage of pose samples only; PostgreSQL's tables are those of version 4.
  constexpr std::int64_t kOldestSameTables = 4;
  if (v < kOldestSameTables) {
    return Status::not_supported(c.display() + ": database schema version " + std::to_string(v) +
                                 " is older than this cramq (" + std::to_string(kSchemaVersion) +
                                 ") and cannot be upgraded; import the logs into a new database");
  }
  return check_tables(c, sqlite_tables);
}

}  // namespace cramq::store::postgres
