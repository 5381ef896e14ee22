// `cramq import` black-box (the built binary on real files) and in-process (run_import).
#include <sqlite3.h>
#include <sys/stat.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/cli_runner.h"
#include "cramq/store/database.h"
#include "import_command.h"
#include "store_test_util.h"

namespace cramq::store {
namespace {

using cramq::testing::ProcessResult;
using cramq::testing::run_cramq_shell;
using cramq::testing::run_shell;
using cramq::testing::shell_quote;
using testing::count;
using testing::TempDir;

std::string slurp(const std::string& path) {
  std::vector<char> bytes = testing::read_file(path);
  return {bytes.begin(), bytes.end()};
}

std::string q(const std::string& path) {
  return shell_quote(path);
}

std::int64_t episodes_in(const std::string& db_path) {
  auto db = Database::open(db_path, OpenMode::kReadOnly);
  if (!db) return -1;
  return count((*db)->handle(), "SELECT count(*) FROM episodes");
}

TEST(ImportCli, ImportsALogIntoANewDatabaseQuietly) {
  TempDir dir;
  const std::string log = dir.file("a.cramlog"), db = dir.file("episodes.db");
  testing::write_pose_log(log, 1, 3, 100);
  ProcessResult run = run_cramq_shell("import " + q(log) + " -d " + q(db));
  EXPECT_EQ(run.exit_code, 0) << run.err;
  // #16 item 3: one summary line by default, the per-episode lines only with -v.
  EXPECT_EQ(run.out, "1 imported, 0 already present, 0 failed; database " + db + "\n");
  EXPECT_EQ(run.err, "");  // stderr is not a terminal: no progress bar
  EXPECT_EQ(episodes_in(db), 1);
  ProcessResult verbose = run_cramq_shell("import -v --replace " + q(log) + " -d " + q(db));
  EXPECT_NE(verbose.out.find("replaced " + log + ": episode 1 ("), std::string::npos) << verbose.out;
  EXPECT_EQ(run_cramq_shell("import -q " + q(log) + " -d " + q(db)).out, "");
}

// #16 item 3: a re-run over many logs says "already present" once, as a count.
TEST(ImportCli, ReimportOfManyLogsIsOneLine) {
  TempDir dir;
  const std::string db = dir.file("x.db");
  std::filesystem::create_directories(dir.file("logs"));
  for (std::uint8_t i = 0; i < 12; ++i)
    testing::write_pose_log(dir.file("logs/" + std::to_string(i) + ".cramlog"),
                            static_cast<std::uint8_t>(i + 1), 1, 10);
  ASSERT_EQ(run_cramq_shell("import " + q(dir.file("logs")) + " -d " + q(db)).exit_code, 0);
  ProcessResult again = run_cramq_shell("import " + q(dir.file("logs")) + " -d " + q(db));
  EXPECT_EQ(again.exit_code, 0);
  EXPECT_EQ(again.out,
            "0 imported, 12 already present (--replace imports them again), 0 failed; database " + db + "\n");
  ProcessResult records = run_cramq_shell("import --format jsonl " + q(dir.file("logs")) + " -d " + q(db));
  EXPECT_EQ(std::count(records.out.begin(), records.out.end(), '\n'), 12) << records.out;
  EXPECT_NE(records.out.find("\"status\":\"already present\""), std::string::npos) << records.out;
}

// #16 item 3: an import that stores nothing leaves no database file it created (it left an empty
// x.db); one that was there before stays.
TEST(ImportCli, FailedImportLeavesNoFileItCreated) {
  TempDir dir;
  const std::string junk = dir.file("junk.cramlog"), db = dir.file("x.db");
  testing::write_file(junk, std::vector<char>(500, 'j'));
  ProcessResult run = run_cramq_shell("import " + q(junk) + " -d " + q(db));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("cramq import: error: " + junk + ": not a cramq log"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(db));
  EXPECT_FALSE(std::filesystem::exists(db + "-wal"));
  const std::string log = dir.file("a.cramlog");
  testing::write_pose_log(log, 1, 1, 10);
  ASSERT_EQ(run_cramq_shell("import " + q(log) + " -d " + q(db)).exit_code, 0);
  EXPECT_EQ(run_cramq_shell("import " + q(junk) + " -d " + q(db)).exit_code, 2);
  EXPECT_EQ(episodes_in(db), 1);
}

TEST(ImportCli, DefaultDatabaseIsEpisodesDbInTheWorkingDirectory) {
  TempDir dir;
  const std::string log = dir.file("a.cramlog");
  testing::write_pose_log(log, 1, 1, 10);
  // Run from inside the directory, so that the default lands there.
  const std::string command =
      "cd " + q(dir.path().string()) + " && '" + CRAMQ_CLI_PATH + "' import a.cramlog >/dev/null";
  ASSERT_EQ(run_shell(command).exit_code, 0);
  EXPECT_EQ(episodes_in(dir.file(kDefaultDatabaseName)), 1);
}

TEST(ImportCli, ReimportIsANoOpAndReplaceImportsAgain) {
  TempDir dir;
  const std::string log = dir.file("a.cramlog"), db = dir.file("x.db");
  testing::write_pose_log(log, 1, 3, 100);
  ASSERT_EQ(run_cramq_shell("import " + q(log) + " -d " + q(db)).exit_code, 0);
  ProcessResult again = run_cramq_shell("import -v " + q(log) + " -d " + q(db));
  EXPECT_EQ(again.exit_code, 0);
  EXPECT_NE(again.out.find("already present " + log), std::string::npos) << again.out;
  EXPECT_NE(again.out.find("--replace imports them again"), std::string::npos);
  ProcessResult replaced = run_cramq_shell("import -v --replace " + q(log) + " -d " + q(db));
  EXPECT_EQ(replaced.exit_code, 0) << replaced.err;
  EXPECT_NE(replaced.out.find("replaced " + log + ": episode 1"), std::string::npos) << replaced.out;
  EXPECT_EQ(episodes_in(db), 1);
}

// --compact rewrites the file after the import: no free pages are left, every row is still there,
// and the planner statistics survive.
TEST(ImportCli, CompactLeavesTheSameRowsInAFileWithoutFreePages) {
  TempDir dir;
  const std::string a = dir.file("a.cramlog"), b = dir.file("b.cramlog"), db = dir.file("x.db");
  testing::write_pose_log(a, 1, 3, 100);
  testing::write_pose_log(b, 2, 3, 100);
  ASSERT_EQ(run_cramq_shell("import " + q(a) + " " + q(b) + " -d " + q(db)).exit_code, 0);
  std::vector<std::int64_t> before;
  {
    auto opened = Database::open(db, OpenMode::kReadWrite);
    ASSERT_TRUE(opened);
    // Free pages in the middle of the file, as deleting or replacing episodes leaves them.
    ASSERT_TRUE((*opened)->exec("CREATE TABLE scratch AS SELECT * FROM poses; DROP TABLE scratch"));
    before = testing::table_counts((*opened)->handle());
    ASSERT_GT(count((*opened)->handle(), "PRAGMA freelist_count"), 0);
  }
  ProcessResult run = run_cramq_shell("import -v --compact " + q(a) + " -d " + q(db));
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("compacted " + db), std::string::npos) << run.out;
  auto opened = Database::open(db, OpenMode::kReadOnly);
  ASSERT_TRUE(opened);
  sqlite3* h = (*opened)->handle();
  EXPECT_EQ(count(h, "PRAGMA freelist_count"), 0);
  EXPECT_EQ(testing::table_counts(h), before);
  EXPECT_GT(count(h, "SELECT count(*) FROM sqlite_stat1"), 0);
}

// column_values holds the shares of term columns only, and for tasks.outcome they are the real ones.
TEST(ImportCli, ColumnValuesHoldEachOutcomesShareOfTheTasksAndNoRowIds) {
  TempDir dir;
  const std::string db = dir.file("x.db");
  const std::string logs = std::string(CRAMQ_SOURCE_DIR) + "/sample_logs/";
  ASSERT_EQ(run_cramq_shell("import " + q(logs + "set-table-bug.cramlog") + " " +
                            q(logs + "set-table-recovered.cramlog") + " -d " + q(db))
                .exit_code,
            0);
  auto opened = Database::open(db, OpenMode::kReadOnly);
  ASSERT_TRUE(opened);
  sqlite3* h = (*opened)->handle();
  for (const auto& row : testing::rows(h, "SELECT DISTINCT tbl || '.' || col FROM column_values"))
    EXPECT_NE(std::string(".name.goal.outcome.status.class.value.property.term")
                  .find(row[0].substr(row[0].find('.'))),
              std::string::npos)
        << row[0] << " is not a term column";
  EXPECT_EQ(count(h, "SELECT count(*) FROM column_values WHERE col IN ('episode', 'task', 'designator')"), 0);
  // Each outcome's rows and share, against a count of the tasks themselves.
  const auto expected = testing::rows(
      h,
      "SELECT outcome, count(*), printf('%.6f', count(*) * 1.0 / (SELECT count(*) FROM tasks)) FROM tasks "
      "WHERE outcome IS NOT NULL GROUP BY outcome ORDER BY outcome");
  ASSERT_GE(expected.size(), 2u);
  EXPECT_EQ(testing::rows(h,
                          "SELECT value, rows, printf('%.6f', share) FROM column_values "
                          "WHERE tbl = 'tasks' AND col = 'outcome' ORDER BY value"),
            expected);
}

TEST(ImportCli, DirectoryImportsEveryLogInIt) {
  TempDir dir;
  std::filesystem::create_directories(dir.file("logs"));
  for (std::uint8_t i = 0; i < 3; ++i) {
    testing::write_pose_log(dir.file("logs/e" + std::to_string(i) + ".cramlog"),
                            static_cast<std::uint8_t>(10 + i), 2, 50);
  }
  const std::string db = dir.file("x.db");
  ProcessResult run = run_cramq_shell("import " + q(dir.file("logs")) + " -d " + q(db));
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("3 imported"), std::string::npos) << run.out;
  EXPECT_EQ(episodes_in(db), 3);
}

TEST(ImportCli, BadLogGetsOneErrorLineAndTheOthersStillImport) {
  TempDir dir;
  const std::string good = dir.file("good.cramlog"), junk = dir.file("junk.cramlog"), db = dir.file("x.db");
  testing::write_pose_log(good, 1, 2, 50);
  testing::write_file(junk, std::vector<char>(500, 'j'));
  ProcessResult run = run_cramq_shell("import -v " + q(junk) + " " + q(good) + " " +
                                      q(dir.file("missing.cramlog")) + " -d " + q(db));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("cramq import: error: " + junk + ": not a cramq log"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("missing.cramlog: no such file or directory"), std::string::npos) << run.err;
  // One line per bad input.
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 2) << run.err;
  EXPECT_NE(run.out.find("imported " + good), std::string::npos);
  EXPECT_EQ(episodes_in(db), 1);
}

TEST(ImportCli, TruncatedLogIsImportedWithAWarningAndExitZero) {
  TempDir dir;
  const std::string full = dir.file("full.cramlog"), torn = dir.file("torn.cramlog"), db = dir.file("x.db");
  testing::write_pose_log(full, 1, 10, 20000);
  std::vector<char> bytes = testing::read_file(full);
  bytes.resize(bytes.size() / 2);
  testing::write_file(torn, bytes);
  ProcessResult run = run_cramq_shell("import -v " + q(torn) + " -d " + q(db));
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find(", truncated"), std::string::npos) << run.out;
  EXPECT_NE(run.err.find("cramq import: warning: " + torn + ": truncated: imported the "), std::string::npos)
      << run.err;
}

TEST(ImportCli, DamagedLogIsImportedButReportedAsAnErrorWithExitTwo) {
  TempDir dir;
  const std::string full = dir.file("full.cramlog"), bad = dir.file("bad.cramlog"), db = dir.file("x.db");
  testing::write_pose_log(full, 1, 10, 20000);
  std::vector<char> bytes = testing::read_file(full);
  for (std::size_t i = bytes.size() / 3; i < bytes.size() / 3 + 32; ++i)
    bytes[i] = static_cast<char>(bytes[i] ^ 0x5a);
  testing::write_file(bad, bytes);
  ProcessResult run = run_cramq_shell("import -v " + q(bad) + " -d " + q(db));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("cramq import: error: " + bad + ": damaged: "), std::string::npos) << run.err;
  EXPECT_NE(run.out.find(", damaged"), std::string::npos) << run.out;
  EXPECT_EQ(episodes_in(db), 1);
}

TEST(ImportCli, DatabaseOfNewerSchemaIsRefused) {
  TempDir dir;
  const std::string log = dir.file("a.cramlog"), db = dir.file("x.db");
  testing::write_pose_log(log, 1, 1, 10);
  {
    auto opened = Database::open(db, OpenMode::kCreate);
    ASSERT_TRUE(opened);
    ASSERT_TRUE((*opened)->exec("PRAGMA user_version = 9"));
  }
  ProcessResult run = run_cramq_shell("import " + q(log) + " -d " + q(db));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("database schema version 9 is newer than this cramq (" +
                         std::to_string(cramq::store::kSchemaVersion) + ")"),
            std::string::npos)
      << run.err;
}

TEST(ImportCli, TwoConcurrentImportersIntoOneDatabaseBothSucceed) {
  TempDir dir;
  const std::string db = dir.file("shared.db");
  std::vector<std::string> logs;
  for (std::uint8_t i = 0; i < 4; ++i) {
    logs.push_back(dir.file("e" + std::to_string(i) + ".cramlog"));
    testing::write_pose_log(logs.back(), static_cast<std::uint8_t>(20 + i), 20, 60000);
  }
  // Both processes start on a database that does not exist yet, and their transactions overlap.
  const std::string cli = std::string("'") + CRAMQ_CLI_PATH + "'";
  const std::string script = "(" + cli + " import " + q(logs[0]) + " " + q(logs[1]) + " -d " + q(db) + " >" +
                             q(dir.file("o1")) + " 2>&1; echo $? >" + q(dir.file("rc1")) + ") & (" + cli +
                             " import " + q(logs[2]) + " " + q(logs[3]) + " " + q(logs[0]) + " -d " + q(db) +
                             " >" + q(dir.file("o2")) + " 2>&1; echo $? >" + q(dir.file("rc2")) + ") & wait";
  ASSERT_EQ(run_shell(script).exit_code, 0);
  EXPECT_EQ(slurp(dir.file("rc1")), "0\n") << slurp(dir.file("o1"));
  EXPECT_EQ(slurp(dir.file("rc2")), "0\n") << slurp(dir.file("o2"));
  EXPECT_EQ(episodes_in(db), 4);
  auto opened = Database::open(db, OpenMode::kReadOnly);
  ASSERT_TRUE(opened);
  EXPECT_EQ(count((*opened)->handle(), "SELECT count(*) FROM poses"), 4 * 60000);
  EXPECT_EQ(count((*opened)->handle(), "SELECT count(DISTINCT task) FROM tasks"), 4 * 20 * 3);
}

// #14 item 16: both importers refresh the planner statistics when they finish; finishing at once, their
// refreshes raced (`UNIQUE constraint failed: column_values`, exit 3, about one round in seven). Many
// rounds of small imports, so that the refreshes overlap often.
TEST(ImportCli, ConcurrentImportersRefreshStatisticsWithoutRacingOverManyRounds) {
  TempDir dir;
  std::vector<std::string> logs;
  for (std::uint8_t i = 0; i < 2; ++i) {
    logs.push_back(dir.file("e" + std::to_string(i) + ".cramlog"));
    testing::write_pose_log(logs.back(), static_cast<std::uint8_t>(40 + i), 4, 200);
  }
  const std::string cli = std::string("'") + CRAMQ_CLI_PATH + "'";
  constexpr int kRounds = 16;
  for (int round = 0; round < kRounds; ++round) {
    const std::string db = dir.file("r" + std::to_string(round) + ".db");
    ASSERT_EQ(run_shell(cli + " import " + q(logs[0]) + " -d " + q(db) + " -q").exit_code, 0);  // schema made
    const std::string script = "(" + cli + " import " + q(logs[0]) + " -d " + q(db) + " --replace -q >" +
                               q(dir.file("o1")) + " 2>&1; echo $? >" + q(dir.file("rc1")) + ") & (" + cli +
                               " import " + q(logs[1]) + " -d " + q(db) + " -q >" + q(dir.file("o2")) +
                               " 2>&1; echo $? >" + q(dir.file("rc2")) + ") & wait";
    ASSERT_EQ(run_shell(script).exit_code, 0);
    ASSERT_EQ(slurp(dir.file("rc1")), "0\n") << "round " << round << ": " << slurp(dir.file("o1"));
    ASSERT_EQ(slurp(dir.file("rc2")), "0\n") << "round " << round << ": " << slurp(dir.file("o2"));
    ASSERT_EQ(episodes_in(db), 2) << "round " << round;
    auto opened = Database::open(db, OpenMode::kReadOnly);
    ASSERT_TRUE(opened);
    // The statistics are whole and of both episodes: every task with a compound goal counted once.
    EXPECT_GT(count((*opened)->handle(), "SELECT count(*) FROM sqlite_stat1"), 0) << "round " << round;
    EXPECT_EQ(count((*opened)->handle(), "SELECT COALESCE(sum(goal_tasks), 0) FROM term_shapes"),
              count((*opened)->handle(),
                    "SELECT count(*) FROM tasks k JOIN terms t ON t.term = k.goal WHERE t.kind = 5"))
        << "round " << round;
  }
}

TEST(ImportCli, ProgressBarShowsRateWhenAskedFor) {
  TempDir dir;
  const std::string log = dir.file("a.cramlog");
  testing::write_pose_log(log, 1, 2, 600000);
  cli::ImportOptions options;
  options.inputs = {log};
  options.database = dir.file("x.db");
  options.progress = true;
  std::ostringstream out, err;
  EXPECT_EQ(cli::run_import(options, out, err), 0) << err.str();
  EXPECT_NE(err.str().find("\r["), std::string::npos);
  EXPECT_NE(err.str().find("events/s"), std::string::npos);
  EXPECT_NE(err.str().find("log 1/1"), std::string::npos);
  options.progress = false;
  options.replace = true;
  std::ostringstream out2, err2;
  EXPECT_EQ(cli::run_import(options, out2, err2), 0);
  EXPECT_EQ(err2.str(), "");
}

}  // namespace
}  // namespace cramq::store

namespace cramq::store {
namespace {

// A database with one imported episode, for the commands that read one.
std::string imported_db(const TempDir& dir) {
  const std::string log = dir.file("one.cramlog"), db = dir.file("one.db");
  testing::write_pose_log(log, 1, 2, 10);
  EXPECT_EQ(run_cramq_shell("import " + q(log) + " -d " + q(db)).exit_code, 0);
  return db;
}

// #14 item 17: `cramq query` answered on a database of a newer schema version, which every other
// command refused. One version check (store::Database::open) for all.
TEST(InputsCli, EveryCommandRefusesANewerSchemaVersion) {
  TempDir dir;
  const std::string db = imported_db(dir);
  {
    auto opened = Database::open(db, OpenMode::kReadWrite);
    ASSERT_TRUE(opened);
    ASSERT_TRUE((*opened)->exec("PRAGMA user_version = 9"));
  }
  for (const std::string& command : {"query " + q(db) + " --no-lib -e '?- Task(t).'", "check " + q(db),
                                     "export --prolog " + q(db), "diff " + q(db) + " " + q(db)}) {
    ProcessResult run = run_cramq_shell(command);
    EXPECT_EQ(run.exit_code, 2) << command << ": " << run.err;
    EXPECT_NE(run.err.find("database schema version 9 is newer than this cramq"), std::string::npos)
        << command << ": " << run.err;
  }
}

// #14 item 18: a symbolic link loop gave three messages and exit codes (an uncaught std::filesystem
// exception from timeline and diff); /dev/null, a FIFO or a directory without logs exited 3 where
// README says 2. One classification, one message each, exit 2, for every command that reads inputs.
TEST(InputsCli, BadInputPathsGetOneMessageAndExitTwoFromEveryCommand) {
  TempDir dir;
  const std::string loop = dir.file("loop.cramlog"), fifo = dir.file("fifo.cramlog"),
                    empty = dir.file("empty");
  std::filesystem::create_symlink(loop, loop);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::filesystem::create_directories(empty);
  const std::pair<std::string, std::string> cases[] = {
      {loop, "symbolic link loop"},
      {"/dev/null", "not a regular file or directory"},
      {fifo, "not a regular file or directory"},
      {empty, "directory holds no *.cramlog, *.btlog or *.btdb files"},
  };
  for (const auto& [path, message] : cases) {
    for (const std::string& command : {"query " + q(path) + " --no-lib -e '?- Task(t).'", "check " + q(path),
                                       "timeline " + q(path), "diff " + q(path) + " " + q(path)}) {
      ProcessResult run = run_cramq_shell(command);
      EXPECT_EQ(run.exit_code, 2) << command << ": " << run.err;
      EXPECT_NE(run.err.find(message), std::string::npos) << command << ": " << run.err;
      EXPECT_EQ(run.err.find("internal error"), std::string::npos) << command << ": " << run.err;
    }
  }
}

// #14 item 20: `query X.db` on an empty or a text file said "not a cramq log" where `import` says "not
// a cramq database"; a foreign SQLite file with an `episodes` table failed with "no such column".
TEST(InputsCli, FilesThatAreNotCramqDatabasesAreRefusedAsSuch) {
  TempDir dir;
  const std::string empty = dir.file("empty.db"), text = dir.file("text.db"),
                    foreign = dir.file("foreign.db");
  { std::ofstream touch(empty); }
  std::ofstream(text) << "hello, not a database\n";
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(foreign.c_str(), &db), SQLITE_OK);
    // This cramq's own schema version, so that only the tables tell it apart from a cramq database.
    const std::string sql = "CREATE TABLE episodes (id INTEGER, label TEXT); PRAGMA user_version = " +
                            std::to_string(cramq::store::kSchemaVersion);
    ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
  }
  for (const std::string& path : {empty, text, foreign}) {
    for (const std::string& command : {"query " + q(path) + " --no-lib -e '?- Task(t).'", "check " + q(path),
                                       "export --prolog " + q(path)}) {
      ProcessResult run = run_cramq_shell(command);
      EXPECT_EQ(run.exit_code, 2) << command << ": " << run.err;
      EXPECT_NE(run.err.find("not a cramq database"), std::string::npos) << command << ": " << run.err;
    }
  }
}

}  // namespace
}  // namespace cramq::store
