// #18: the PostgreSQL backend through the real CLI on a real server (the fixture's throwaway cluster):
// URLs and their refusals, the schema, `cramq import` row for row against SQLite's import of the same
// logs, idempotence by UUID, and concurrent importers.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <set>
#include <thread>

#include "btcpp/btcpp_util.h"
#include "common/cli_runner.h"
#include "common/temp_dir.h"
#include "cramq/store/pose_samples.h"
#include "pg_test_util.h"

namespace cramq::testing {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> sample_logs() {
  std::vector<std::string> logs;
  for (const auto& entry : fs::directory_iterator(std::string(CRAMQ_SOURCE_DIR) + "/sample_logs")) {
    if (entry.path().extension() == ".cramlog") logs.push_back(entry.path().string());
  }
  std::sort(logs.begin(), logs.end());
  return logs;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();
    out.push_back(text.substr(at, end - at));
    at = end + 1;
  }
  return out;
}

pg::Dump sqlite_dump(const std::string& path) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  EXPECT_TRUE(store::attach_pose_samples(db));
  pg::Dump out = pg::dump(db);
  sqlite3_close(db);
  return out;
}

pg::Dump postgres_dump(const std::string& url) {
  PGconn* conn = pg::connect(url);
  pg::Dump out = pg::dump(conn);
  PQfinish(conn);
  return out;
}

// Table by table, so that a difference names its table and first differing row.
void expect_same(const pg::Dump& sqlite, const pg::Dump& postgres) {
  ASSERT_EQ(sqlite.size(), postgres.size());
  for (std::size_t i = 0; i < sqlite.size(); ++i) {
    const auto& [table, want] = sqlite[i];
    const auto& got = postgres[i].second;
    EXPECT_EQ(got.size(), want.size()) << table;
    auto diff = std::mismatch(want.begin(), want.end(), got.begin(), got.end());
    if (diff.first != want.end() || diff.second != got.end()) {
      ADD_FAILURE() << table << ": SQLite has " << (diff.first != want.end() ? *diff.first : "(end)")
                    << "\nPostgreSQL has " << (diff.second != got.end() ? *diff.second : "(end)");
    }
  }
}

TEST(PostgresCluster, ListensOnItsUnixSocketOnly) {
  const std::string url = pg::fresh_database("cramq_cluster");
  PGconn* conn = pg::connect(url);
  EXPECT_EQ(pg::scalar(conn, "SHOW listen_addresses"), "");
  EXPECT_EQ(pg::scalar(conn, "SHOW unix_socket_directories"), pg::socket_dir());
  PQfinish(conn);
}

TEST(PostgresUrl, PasswordInTheUrlIsRefusedWithoutRepeatingIt) {
  const std::string dir = pg::socket_dir();
  for (const std::string& url : {"postgresql://postgres:s3cret@/cramq_pw?host=" + dir,
                                 "postgres:///cramq_pw?host=" + dir + "&password=s3cret"}) {
    ProcessResult r =
        run_cramq({"import", CRAMQ_SOURCE_DIR "/sample_logs/set-table-clean.cramlog", "-d", url});
    EXPECT_EQ(r.exit_code, 2) << r.describe();
    EXPECT_EQ(lines_of(r.err).size(), 1u) << r.describe();
    EXPECT_NE(r.err.find("holds a password"), std::string::npos) << r.describe();
    EXPECT_NE(r.err.find("PGPASSFILE"), std::string::npos) << r.describe();
    EXPECT_EQ(r.err.find("s3cret"), std::string::npos) << r.describe();
    EXPECT_EQ(r.out.find("s3cret"), std::string::npos) << r.describe();
  }
}

TEST(PostgresUrl, ServerThatCannotBeReachedIsExit3) {
  TempDir dir;
  ProcessResult r = run_cramq({"import", CRAMQ_SOURCE_DIR "/sample_logs/set-table-clean.cramlog", "-d",
                               "postgres:///cramq?host=" + dir.path().string()});
  EXPECT_EQ(r.exit_code, 3) << r.describe();
  EXPECT_EQ(lines_of(r.err).size(), 1u) << r.describe();
  EXPECT_NE(r.err.find("cannot connect"), std::string::npos) << r.describe();
}

TEST(PostgresSchema, DatabaseWithOtherTablesIsNotACramqDatabase) {
  const std::string url = pg::fresh_database("cramq_foreign");
  PGconn* conn = pg::connect(url);
  PQclear(PQexec(conn, "CREATE TABLE episodes (id int)"));
  PQfinish(conn);
  ProcessResult r = run_cramq({"import", CRAMQ_SOURCE_DIR "/sample_logs/set-table-clean.cramlog", "-d", url});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_NE(r.err.find("not a cramq database"), std::string::npos) << r.describe();
}

// The clean sample log imported into a new database `name`, whose schema version is then set to
// `version`; its URL.
std::string imported_with_version(const std::string& name, int version) {
  const std::string url = pg::fresh_database(name);
  ProcessResult first =
      run_cramq({"import", CRAMQ_SOURCE_DIR "/sample_logs/set-table-clean.cramlog", "-d", url});
  EXPECT_EQ(first.exit_code, 0) << first.describe();
  PGconn* conn = pg::connect(url);
  PQclear(PQexec(conn, ("UPDATE cramq_schema_version SET version = " + std::to_string(version)).c_str()));
  PQfinish(conn);
  return url;
}

TEST(PostgresSchema, NewerSchemaVersionIsRefused) {
  const std::string url = imported_with_version("cramq_newer", 99);
  ProcessResult r = run_cramq({"import", CRAMQ_SOURCE_DIR "/sample_logs/set-table-bug.cramlog", "-d", url});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_NE(r.err.find("schema version 99 is newer than this cramq"), std::string::npos) << r.describe();
}

// Version 5 changed only SQLite's pose storage: a PostgreSQL database of version 4 has the same tables
// and is read and imported into as it is; version 3 is refused.
TEST(PostgresSchema, AVersionFourDatabaseIsUsedAndVersionThreeRefused) {
  const std::string url = imported_with_version("cramq_v4", 4);
  ProcessResult more =
      run_cramq({"import", CRAMQ_SOURCE_DIR "/sample_logs/set-table-bug.cramlog", "-d", url});
  EXPECT_EQ(more.exit_code, 0) << more.describe();
  ProcessResult asked = run_cramq({"query", "-d", url, "-e", "Episode(e).", "--format", "csv"});
  EXPECT_EQ(asked.exit_code, 0) << asked.describe();
  EXPECT_NE(asked.out.find("set-table-1-same-object-twice"), std::string::npos) << asked.out;
  const std::string older = imported_with_version("cramq_v3", 3);
  ProcessResult refused = run_cramq({"query", "-d", older, "-e", "Episode(e)."});
  EXPECT_EQ(refused.exit_code, 2) << refused.describe();
  EXPECT_NE(refused.err.find("schema version 3 is older than this cramq"), std::string::npos)
      << refused.describe();
}

TEST(PostgresSchema, PerEpisodeTablesArePartitionedByEpisodeAndTermTablesShared) {
  const std::string url = pg::fresh_database("cramq_parts");
  ProcessResult r = run_cramq({"import", CRAMQ_SOURCE_DIR "/sample_logs/set-table-clean.cramlog", "-d", url});
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  PGconn* conn = pg::connect(url);
  const std::vector<std::string> partitioned = pg::rows(
      conn,
      "SELECT c.relname || ':' || pg_get_partkeydef(c.oid) FROM pg_partitioned_table p JOIN pg_class c ON "
      "c.oid = p.partrelid");
  for (const char* table :
       {"tasks", "task_closure", "task_status", "failures", "failure_attributes", "fluents", "designators",
        "designator_properties", "designator_equates", "designator_newest", "designator_chain",
        "designator_values", "occasions", "events", "poses", "annotations"}) {
    EXPECT_NE(std::find(partitioned.begin(), partitioned.end(), std::string(table) + ":HASH (episode)"),
              partitioned.end())
        << table;
  }
  for (const char* table : {"terms", "term_args", "term_poses", "episodes"}) {
    EXPECT_EQ(std::find_if(partitioned.begin(), partitioned.end(),
                           [&](const std::string& p) { return p.rfind(std::string(table) + ":", 0) == 0; }),
              partitioned.end())
        << table;
  }
  // The rows are in the partitions, and ANALYZE ran (the planner's statistics are the server's).
  EXPECT_NE(pg::scalar(conn, "SELECT count(*) FROM pg_inherits WHERE inhparent = 'tasks'::regclass"), "0");
  EXPECT_NE(pg::scalar(conn, "SELECT count(*) FROM pg_stats WHERE tablename LIKE 'tasks_p%'"), "0");
  EXPECT_NE(pg::scalar(conn, "SELECT count(*) FROM term_shapes"), "0");
  PQfinish(conn);
}

// Every row of every table, with ids replaced by what they name, equals SQLite's import of the same
// logs: cramq's own (with a truncated one) and BehaviorTree.CPP's (.btdb with its sessions, .btlog).
TEST(PostgresImport, SameRowsAsSqliteOnTheSameLogs) {
  TempDir dir;
  std::vector<std::string> logs = sample_logs();
  CRAMQ_REQUIRE_BT_LOGS();
  for (const char* name :
       {"set-table-1.btdb", "set-table-4-same-object-twice.btlog", "set-table-7-crashed.btlog"}) {
    logs.push_back((btcpp::testing::real_logs() / name).string());
  }
  const std::string url = pg::fresh_database("cramq_same_rows");
  const std::string db = dir.file("episodes.db");
  for (const std::string& target : {db, url}) {
    std::vector<std::string> args = {"import"};
    args.insert(args.end(), logs.begin(), logs.end());
    args.insert(args.end(), {"-d", target, "--map", CRAMQ_SOURCE_DIR "/share/btcpp/set-table-map.json"});
    ProcessResult r = run_cramq(args);
    ASSERT_EQ(r.exit_code, 0) << target << ": " << r.describe();
  }
  const pg::Dump want = sqlite_dump(db);
  const pg::Dump got = postgres_dump(url);
  expect_same(want, got);
  EXPECT_GE(want[0].second.size(), 8u);  // episodes: the .btdb holds several sessions
}

TEST(PostgresImport, SecondImportIsAlreadyPresentAndReplaceKeepsTheEpisode) {
  const std::string url = pg::fresh_database("cramq_idempotent");
  const std::string log = CRAMQ_SOURCE_DIR "/sample_logs/set-table-recovered.cramlog";
  ProcessResult first = run_cramq({"import", log, "-d", url});
  ASSERT_EQ(first.exit_code, 0) << first.describe();
  const pg::Dump before = postgres_dump(url);
  ProcessResult again = run_cramq({"import", log, "-d", url});
  EXPECT_EQ(again.exit_code, 0) << again.describe();
  EXPECT_NE(again.out.find("already present"), std::string::npos) << again.describe();
  EXPECT_NE(again.out.find("0 imported, 1 already present"), std::string::npos) << again.describe();
  expect_same(before, postgres_dump(url));

  PGconn* conn = pg::connect(url);
  const std::string episode = pg::scalar(conn, "SELECT episode FROM episodes");
  ProcessResult replaced = run_cramq({"import", "-v", log, "-d", url, "--replace"});
  EXPECT_EQ(replaced.exit_code, 0) << replaced.describe();
  EXPECT_NE(replaced.out.find("replaced"), std::string::npos) << replaced.describe();
  EXPECT_EQ(pg::scalar(conn, "SELECT episode FROM episodes"), episode);
  PQfinish(conn);
  expect_same(before, postgres_dump(url));
}

// #18 item 2: an episode the server refuses part-way (here a constraint on poses, checked after the
// tasks, failures and designators were copied) leaves none of its rows; the import says why, once.
TEST(PostgresImport, EpisodeRefusedPartWayLeavesNoneOfItsRows) {
  const std::string url = pg::fresh_database("cramq_atomic");
  ProcessResult first =
      run_cramq({"import", CRAMQ_SOURCE_DIR "/sample_logs/set-table-clean.cramlog", "-d", url});
  ASSERT_EQ(first.exit_code, 0) << first.describe();
  PGconn* conn = pg::connect(url);
  const pg::Dump before = pg::dump(conn);
  PQclear(PQexec(conn, "ALTER TABLE poses ADD CONSTRAINT refuse_new CHECK (episode = 1)"));
  const std::string log = CRAMQ_SOURCE_DIR "/sample_logs/set-table-bug.cramlog";
  ProcessResult r = run_cramq({"import", log, "-d", url});
  EXPECT_EQ(r.exit_code, 3) << r.describe();
  EXPECT_EQ(lines_of(r.err).size(), 1u) << r.describe();
  EXPECT_NE(r.err.find(log + ": "), std::string::npos) << r.describe();
  EXPECT_NE(r.err.find("refuse_new"), std::string::npos) << r.describe();
  EXPECT_EQ(pg::scalar(conn, "SELECT count(*) FROM episodes"), "1");
  EXPECT_EQ(pg::scalar(conn, "SELECT count(DISTINCT episode) FROM tasks"), "1");
  // Terms the refused episode interned may stay (shared, never deleted); no table of rows changed.
  pg::Dump after = pg::dump(conn);
  PQfinish(conn);
  for (std::size_t i = 0; i < before.size(); ++i) {
    if (before[i].first.rfind("term", 0) == 0) continue;
    EXPECT_EQ(after[i].second, before[i].second) << before[i].first;
  }
}

// #18 item 2: 8 importers at once, overlapping logs, no error and no lost episode, and a reader that
// never sees an episode without all its tasks and events.
TEST(PostgresImport, EightConcurrentImportersLoseNothingAndReadersSeeWholeEpisodes) {
  TempDir dir;
  const std::string logs = dir.file("logs");
  ProcessResult recorded = run_cramq(
      {"record", "--scenario", "set-table", "--seed", "1", "--episodes", "32", "--objects", "2", "-o", logs});
  ASSERT_EQ(recorded.exit_code, 0) << recorded.describe();
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(logs)) files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  ASSERT_EQ(files.size(), 32u);

  const std::string db = dir.file("episodes.db");
  ProcessResult reference = run_cramq({"import", logs, "-d", db});
  ASSERT_EQ(reference.exit_code, 0) << reference.describe();
  sqlite3* lite = nullptr;
  ASSERT_EQ(sqlite3_open_v2(db.c_str(), &lite, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  ASSERT_TRUE(store::attach_pose_samples(lite));
  const char* kPerEpisode =
      "SELECT e.uuid, (SELECT count(*) FROM tasks k WHERE k.episode = e.episode), (SELECT count(*) FROM "
      "events "
      "v WHERE v.episode = e.episode), (SELECT count(*) FROM poses p WHERE p.episode = e.episode) FROM "
      "episodes e";
  const std::vector<std::string> whole = pg::rows(lite, kPerEpisode);
  sqlite3_close(lite);
  const std::set<std::string> whole_set(whole.begin(), whole.end());

  const std::string url = pg::fresh_database("cramq_concurrent");
  // Importer i takes 8 consecutive logs from 4 i on (wrapping): every log is imported by two of them.
  std::vector<ProcessResult> results(8);
  std::atomic<bool> done{false};
  std::atomic<int> half_seen{0}, reads{0};
  std::thread reader([&] {
    PGconn* conn = pg::connect(url);
    while (!done) {
      PGresult* r = PQexec(conn, kPerEpisode);
      if (PQresultStatus(r) == PGRES_TUPLES_OK) {
        ++reads;
        for (int i = 0; i < PQntuples(r); ++i) {
          std::string line = std::string(PQgetvalue(r, i, 0)) + "|" + PQgetvalue(r, i, 1) + "|" +
                             PQgetvalue(r, i, 2) + "|" + PQgetvalue(r, i, 3);
          if (!whole_set.count(line)) ++half_seen;
        }
      }
      PQclear(r);
    }
    PQfinish(conn);
  });
  std::vector<std::thread> importers;
  for (int i = 0; i < 8; ++i) {
    importers.emplace_back([&, i] {
      std::vector<std::string> args = {"import", "-v"};  // a line per episode (docs/cli.md)
      for (int k = 0; k < 8; ++k) args.push_back(files[static_cast<std::size_t>((4 * i + k) % 32)]);
      args.insert(args.end(), {"-d", url});
      results[static_cast<std::size_t>(i)] = run_cramq(args);
    });
  }
  for (std::thread& t : importers) t.join();
  done = true;
  reader.join();
  int imported = 0;
  for (const ProcessResult& r : results) {
    EXPECT_EQ(r.exit_code, 0) << r.describe();
    EXPECT_EQ(r.err, "") << r.describe();
    for (const std::string& line : lines_of(r.out)) imported += line.rfind("imported ", 0) == 0;
  }
  EXPECT_EQ(imported, 32);  // each log imported once, by one of its two importers
  EXPECT_EQ(half_seen, 0) << "in " << reads << " reads";
  EXPECT_GT(reads, 0);
  PGconn* conn = pg::connect(url);
  EXPECT_EQ(pg::rows(conn, kPerEpisode), whole);
  PQfinish(conn);
}

}  // namespace
}  // namespace cramq::testing
