// `cramq repl` as a person uses it: the built binary on a pseudo-terminal, keystrokes in, screen out.
// The episode is recorded with `cramq record` and imported with `cramq import` first.
#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "common/cli_runner.h"
#include "pty_session.h"

namespace cramq {
namespace {

namespace fs = std::filesystem;

class Repl : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("cramq_repl_test_" + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    fs::create_directories(*dir_);
    const std::string log = (*dir_ / "set-table-1.cramlog").string();
    const auto record = testing::run_cramq({"record", "--scenario", "set-table", "--seed", "1", "-o", log});
    ASSERT_EQ(record.exit_code, 0) << record.describe();
    const auto import = testing::run_cramq({"import", "-d", db(), log});
    ASSERT_EQ(import.exit_code, 0) << import.describe();
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static std::string db() { return (*dir_ / "episodes.db").string(); }

  // A count straight from the database, independent of the compiler.
  static long long sql_count(const std::string& sql) {
    sqlite3* handle = nullptr;
    sqlite3_open_v2(db().c_str(), &handle, SQLITE_OPEN_READONLY, nullptr);
    sqlite3_stmt* stmt = nullptr;
    long long n = -1;
    if (sqlite3_prepare_v2(handle, sql.c_str(), -1, &stmt, nullptr) == SQLITE_OK &&
        sqlite3_step(stmt) == SQLITE_ROW) {
      n = sqlite3_column_int64(stmt, 0);
    }
    sqlite3_finalize(stmt);
    sqlite3_close(handle);
    return n;
  }

  std::unique_ptr<testing::PtySession> start(const std::vector<std::string>& extra = {}) {
    std::vector<std::string> argv = {CRAMQ_CLI_PATH, "repl", db()};
    argv.insert(argv.end(), extra.begin(), extra.end());
    history_ =
        (*dir_ / ("history_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name())))
            .string();
    auto session = std::make_unique<testing::PtySession>(
        argv, std::vector<std::pair<std::string, std::string>>{{"CRAMQ_HISTORY", history_},
                                                               {"HOME", dir_->string()}});
    EXPECT_TRUE(session->started());
    EXPECT_TRUE(session->expect("cramq> ")) << session->output();
    return session;
  }

  static fs::path* dir_;
  std::string history_;
};
fs::path* Repl::dir_ = nullptr;

TEST_F(Repl, MultiLineQueryEndsAtTheDotAndPrintsTheRows) {
  const long long expected = sql_count(
      "SELECT count(*) FROM tasks t JOIN terms g ON g.term = t.goal JOIN terms o ON o.term = t.outcome "
      "WHERE g.text LIKE 'Achieve(ObjectInHand(%' AND o.text = 'Done'");
  ASSERT_GT(expected, 0);
  auto repl = start();
  repl->type("TaskGoal(t, Achieve(ObjectInHand(obj))),\r");
  EXPECT_TRUE(repl->expect("...> ")) << repl->output();  // the statement is not complete yet
  repl->type("  TaskOutcome(t, Done).\r");
  EXPECT_TRUE(repl->expect("(" + std::to_string(expected) + " rows)")) << repl->output();
  EXPECT_TRUE(repl->expect("cramq> "));
  repl->type(":quit\r");
  EXPECT_EQ(repl->wait_exit(), 0);
}

TEST_F(Repl, UpArrowRecallsThePreviousStatementAndHistoryIsSaved) {
  const long long tasks = sql_count("SELECT count(*) FROM tasks");
  auto repl = start();
  repl->type("Task(t).\r");
  ASSERT_TRUE(repl->expect("(" + std::to_string(tasks) + " rows)")) << repl->output();
  ASSERT_TRUE(repl->expect("cramq> "));
  repl->type("\x1b[A\r");  // Up, Enter: the same query again
  EXPECT_TRUE(repl->expect("(" + std::to_string(tasks) + " rows)")) << repl->output();
  EXPECT_TRUE(repl->expect("cramq> "));
  repl->type("\x04");  // Ctrl-D leaves
  EXPECT_EQ(repl->wait_exit(), 0);
  std::ifstream history(history_);
  std::stringstream text;
  text << history.rdbuf();
  EXPECT_NE(text.str().find("Task(t)."), std::string::npos) << text.str();
}

TEST_F(Repl, AMistypedPredicateGetsTheCompilerDiagnosticWithCaret) {
  auto repl = start();
  repl->type("TaskGoall(t, g).\r");
  EXPECT_TRUE(repl->expect("error[")) << repl->output();
  EXPECT_TRUE(repl->expect("TaskGoall(t, g).")) << repl->output();  // the source line
  EXPECT_TRUE(repl->expect("^")) << repl->output();
  EXPECT_TRUE(repl->expect("TaskGoal")) << repl->output();  // did you mean
  EXPECT_TRUE(repl->expect("cramq> "));                     // the session goes on
  repl->type("TopLevel(t).\r");
  EXPECT_TRUE(repl->expect("(1 row)")) << repl->output();
}

TEST_F(Repl, SqlPlanTimeAndPredicatesDescribeTheLastQuery) {
  auto repl = start();
  repl->type("TopLevel(t).\r");
  ASSERT_TRUE(repl->expect("(1 row)")) << repl->output();
  repl->type(":sql\r");
  EXPECT_TRUE(repl->expect("SELECT")) << repl->output();
  EXPECT_TRUE(repl->expect("cramq> "));
  repl->type(":plan\r");
  EXPECT_TRUE(repl->expect("tasks")) << repl->output();
  EXPECT_TRUE(repl->expect("cramq> "));
  repl->type(":time\r");
  EXPECT_TRUE(repl->expect("last query: ")) << repl->output();
  EXPECT_TRUE(repl->expect(" ms, 1 row")) << repl->output();
  repl->type(":predicates Task\r");
  EXPECT_TRUE(repl->expect("TaskGoal/2")) << repl->output();
  EXPECT_TRUE(repl->expect("built-in")) << repl->output();
  repl->type(":help\r");
  EXPECT_TRUE(repl->expect(":load FILE")) << repl->output();
  repl->type(":nonsense\r");
  EXPECT_TRUE(repl->expect("unknown command :nonsense")) << repl->output();
  repl->type(":quit\r");
  EXPECT_EQ(repl->wait_exit(), 0);
}

// #19 item 3: `:why N` explains a row of the last result, with the session's own rules.
TEST_F(Repl, WhyExplainsARowOfTheLastResult) {
  auto repl = start();
  repl->type(":why\r");
  EXPECT_TRUE(repl->expect(":why: no query yet")) << repl->output();
  repl->type("Top(t) :- TopLevel(t).\r");
  ASSERT_TRUE(repl->expect("ok: rules added")) << repl->output();
  repl->type("Top(t), TaskEnd(t, e).\r");
  ASSERT_TRUE(repl->expect("(1 row)")) << repl->output();
  repl->type(":why 1\r");
  EXPECT_TRUE(repl->expect("answer 1: ")) << repl->output();
  EXPECT_TRUE(repl->expect("  by <repl>:1")) << repl->output();  // the rule typed above
  EXPECT_TRUE(repl->expect("TopLevel(")) << repl->output();
  EXPECT_TRUE(repl->expect("stored")) << repl->output();
  EXPECT_TRUE(repl->expect("task: ")) << repl->output();
  repl->type(":why 2\r");
  EXPECT_TRUE(repl->expect(":why: give a row number from 1 to 1, got `2`")) << repl->output();
  repl->type(":quit\r");
  EXPECT_EQ(repl->wait_exit(), 0);
}

TEST_F(Repl, LoadedAndTypedRulesStayForTheSession) {
  const std::string rules = (*dir_ / "rules.dl").string();
  std::ofstream(rules) << "% Grasp tasks.\nGraspTask(t) :- TaskGoal(t, Achieve(ObjectInHand(_))).\n";
  const long long grasps = sql_count(
      "SELECT count(*) FROM tasks t JOIN terms g ON g.term = t.goal WHERE g.text LIKE "
      "'Achieve(ObjectInHand(%'");
  auto repl = start();
  repl->type(":load " + rules + "\r");
  EXPECT_TRUE(repl->expect("ok: loaded")) << repl->output();
  repl->type("GraspTask(t).\r");
  EXPECT_TRUE(repl->expect("(" + std::to_string(grasps) + " rows)")) << repl->output();
  repl->type("TopTask(t) :- TopLevel(t).\r");
  EXPECT_TRUE(repl->expect("ok: rules added")) << repl->output();
  repl->type("TopTask(t).\r");
  EXPECT_TRUE(repl->expect("(1 row)")) << repl->output();
  repl->type(":predicates GraspTask\r");
  EXPECT_TRUE(repl->expect("rules.dl")) << repl->output();
  repl->type(":quit\r");
  EXPECT_EQ(repl->wait_exit(), 0);
}

TEST_F(Repl, CtrlCDropsTheUnfinishedStatement) {
  auto repl = start();
  repl->type("TaskGoal(t,\r");
  ASSERT_TRUE(repl->expect("...> ")) << repl->output();
  repl->type("\x03");  // Ctrl-C
  // #16 item 4: back at the main prompt, not the continuation one.
  ASSERT_TRUE(repl->expect("cramq> ")) << repl->output();
  EXPECT_EQ(repl->rest().find("...> "), std::string::npos) << repl->output();
  repl->type("TopLevel(t).\r");
  EXPECT_TRUE(repl->expect("(1 row)")) << repl->output();
  repl->type(":quit\r");
  EXPECT_EQ(repl->wait_exit(), 0);
}

// #16 item 4: Tab completes predicates (with their parenthesis), the database's atoms and :commands.
TEST_F(Repl, TabCompletesPredicatesAtomsAndCommands) {
  auto repl = start();
  repl->type("TaskGo\t");
  ASSERT_TRUE(repl->expect("TaskGoal(")) << repl->output();
  repl->type("t, Achieve(Loc(Robot, Si\t");
  ASSERT_TRUE(repl->expect("Sink")) << repl->output();
  repl->type("))).\r");
  const long long grasps = sql_count(
      "SELECT count(*) FROM tasks k JOIN terms g ON g.term = k.goal WHERE g.text = "
      "'Achieve(Loc(Robot, Sink))'");
  ASSERT_GT(grasps, 0);
  EXPECT_TRUE(repl->expect("(" + std::to_string(grasps) + (grasps == 1 ? " row)" : " rows)")))
      << repl->output();
  // Two candidates (the atoms Cup and Cup1): the second Tab lists them.
  repl->type("Cup\t\t");
  EXPECT_TRUE(repl->expect("Cup1")) << repl->output();
  repl->type("\x03");
  ASSERT_TRUE(repl->expect("cramq> ")) << repl->output();
  repl->type(":he\t\r");
  EXPECT_TRUE(repl->expect("Commands:")) << repl->output();
  EXPECT_TRUE(repl->expect(":all")) << repl->output();
  repl->type(":quit\r");
  EXPECT_EQ(repl->wait_exit(), 0);
}

// #16 item 4: a long result prints its first 100 rows and how many more; :all prints them all.
TEST_F(Repl, LongResultsShowTheFirstHundredRowsAndAllOnRequest) {
  const long long tasks = sql_count("SELECT count(*) FROM tasks");
  ASSERT_GT(tasks, 100);
  auto repl = start({"--ids"});  // tasks as Task#N, one per row, to count them
  repl->type("Task(t).\r");
  ASSERT_TRUE(repl->expect("\xE2\x80\xA6 " + std::to_string(tasks - 100) + " more (:all)")) << repl->output();
  ASSERT_TRUE(repl->expect("(" + std::to_string(tasks) + " rows)")) << repl->output();
  const std::size_t before = repl->output().size();
  repl->type(":all\r");
  ASSERT_TRUE(repl->expect("(" + std::to_string(tasks) + " rows)")) << repl->output();
  const std::string all = repl->output().substr(before);
  long long rows = 0;
  for (std::size_t at = all.find("Task#"); at != std::string::npos; at = all.find("Task#", at + 1)) ++rows;
  EXPECT_EQ(rows, tasks);
  EXPECT_EQ(all.find("more (:all)"), std::string::npos);
  repl->type(":quit\r");
  EXPECT_EQ(repl->wait_exit(), 0);
}

TEST_F(Repl, AMissingDatabaseIsBadInput) {
  testing::PtySession repl({CRAMQ_CLI_PATH, "repl", (*dir_ / "nope.db").string()}, {});
  EXPECT_TRUE(repl.expect("cramq repl: ")) << repl.output();
  EXPECT_EQ(repl.wait_exit(), 2);
}

}  // namespace
}  // namespace cramq
