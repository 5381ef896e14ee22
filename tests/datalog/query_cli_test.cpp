// `cramq query` end to end: the built binary on a real database file (black box), and in-process
// through run_cli.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli.h"
#include "common/cli_runner.h"
#include "kitchen_db.h"

namespace cramq::datalog::testing {
namespace {

using cramq::testing::ProcessResult;
using cramq::testing::run_cramq_shell;
using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;

// One database per test: ctest runs the tests of this suite as parallel processes, and a shared file
// rebuilt by each process's setup would be rewritten under another's query.
class QueryCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    name_ = std::string("cli-") + ::testing::UnitTest::GetInstance()->current_test_info()->name();
    FixtureDb db(fixture_db_path(name_));
    kitchen_ = build_kitchen(db);
  }
  std::string db() const { return std::string(CRAMQ_BINARY_DIR) + "/test-dbs/" + name_ + ".db"; }
  std::string name_;
  Kitchen kitchen_;
};

TEST_F(QueryCliTest, PrintsATableWithTheEpisodeColumn) {
  ProcessResult r = run_cramq_shell(
      "query " + db() +
      " --no-lib -e 'UnachievedGoalError(o) :- TopLevel(tt), Task(task), "
      "Subtask(tt, task), TaskGoal(task, o), TaskEnd(tt, t), not Holds(o, t). UnachievedGoalError.'");
  EXPECT_EQ(r.exit_code, 0) << r.describe();
  EXPECT_EQ(r.out,
            "episode  o\n"
            "-------  ----------------------------\n"
            "ep-1     Achieve(ObjectInHand(Bowl1))\n"
            "ep-2     Achieve(ObjectInHand(Cup1))\n"
            "(2 rows)\n");
}

TEST_F(QueryCliTest, BadQueryGetsDiagnosticsAndExitCode2) {
  ProcessResult r = run_cramq_shell("query " + db() + " --no-lib -e '?- TaskGoals(t, g), Holds(g, x).'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("<query>:1:4: error[E030]: unknown predicate `TaskGoals`"));
  EXPECT_THAT(r.err, HasSubstr("did you mean `TaskGoal`?"));
  EXPECT_THAT(r.err, HasSubstr("   ^~~~~~~~~"));
}

// A program on one very long line (generated, minified): the diagnostic shows the part around the
// error, not 40,000 characters.
TEST_F(QueryCliTest, ADiagnosticOnAVeryLongLineShowsTheTextAroundTheError) {
  std::string program = "?- ";
  for (int i = 0; i < 2000; ++i) program += "Task(t" + std::to_string(i) + "), ";
  program += "TaskGoals(t, g).";
  const fs::path file = fs::path(CRAMQ_BINARY_DIR) / "test-tmp" / (name_ + ".dl");
  fs::create_directories(file.parent_path());
  std::ofstream(file) << program << "\n";
  ProcessResult r = cramq::testing::run_cramq({"query", db(), "--no-lib", "-f", file.string()});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  const std::string column = std::to_string(program.find("TaskGoals") + 1);
  EXPECT_THAT(r.err, HasSubstr(".dl:1:" + column + ": error[E030]: unknown predicate `TaskGoals`"));
  EXPECT_THAT(r.err, HasSubstr("  …1997), Task(t1998), Task(t1999), TaskGoals(t, g).\n"));
  EXPECT_THAT(r.err, HasSubstr("\n" + std::string(2 + 1 + 33, ' ') + "^~~~~~~~~\n"));
  EXPECT_LT(r.err.size(), 1000u) << r.err.size();
}

// SQLite turns an integer overflow into a float; a time that no longer fits 64-bit nanoseconds is an
// error (exit 3, as PostgreSQL's "bigint out of range"), in every format, not a rounded other time.
TEST_F(QueryCliTest, TimeArithmeticBeyondSixtyFourBitsIsAnErrorNotAnInventedTime) {
  const std::string q = "?- t = 9000000000s, u = 0s - 9000000000s, d = t - u.";
  for (const char* format : {"table", "csv", "json", "jsonl"}) {
    ProcessResult r = cramq::testing::run_cramq({"query", db(), "--no-lib", "--format", format, "-e", q});
    EXPECT_EQ(r.exit_code, 3) << format << ": " << r.describe();
    EXPECT_EQ(r.out, "") << format;
    EXPECT_EQ(
        r.err,
        "cramq query: `d`: a time beyond the range of 64-bit nanoseconds (1.8e+19 ns): integer overflow in "
        "the query's time arithmetic\n")
        << format;
  }
  // The same times within range answer.
  ProcessResult ok = cramq::testing::run_cramq({"query", db(), "--no-lib", "--format", "csv", "-e",
                                                "?- t = 4000000000s, u = 0s - 4000000000s, d = t - u."});
  EXPECT_EQ(ok.exit_code, 0) << ok.describe();
  EXPECT_THAT(ok.out, HasSubstr(",8000000000000000000\n"));
}

TEST_F(QueryCliTest, CsvJsonAndJsonlFormats) {
  std::string q = " --no-lib -e '?- TaskName(t, Navigate), TaskEnd(t, e).'";
  std::string task = "Task#" + std::to_string(kitchen_.navigate);
  EXPECT_EQ(run_cramq_shell("query " + db() + " --format csv" + q).out,
            "episode,t,e\nep-1," + task + ",10000000000\n");
  // Keys in column order, times as integer ns; --time-text adds the formatted time after it.
  EXPECT_EQ(run_cramq_shell("query " + db() + " --format jsonl" + q).out,
            "{\"episode\":\"ep-1\",\"t\":\"" + task + "\",\"e\":10000000000}\n");
  EXPECT_EQ(run_cramq_shell("query " + db() + " --format jsonl --time-text" + q).out,
            "{\"episode\":\"ep-1\",\"t\":\"" + task + "\",\"e\":10000000000,\"e_text\":\"10.000s\"}\n");
  EXPECT_EQ(run_cramq_shell("query " + db() + " --format csv --time-text" + q).out,
            "episode,t,e,e_text\nep-1," + task + ",10000000000,10.000s\n");
  EXPECT_THAT(run_cramq_shell("query " + db() + " --format json" + q).out, HasSubstr("\"columns\": ["));
  ProcessResult bad = run_cramq_shell("query " + db() + " --format xml" + q);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("unknown --format `xml`"));
}

TEST_F(QueryCliTest, SqlExplainAndDumpAfter) {
  std::string q = " --no-lib -e '?- TaskOutcome(t, Failed).'";
  ProcessResult sql = run_cramq_shell("query " + db() + " --sql" + q);
  EXPECT_EQ(sql.exit_code, 0);
  EXPECT_THAT(sql.out, HasSubstr("WITH RECURSIVE"));
  EXPECT_THAT(sql.out, HasSubstr("-- parameters: ?1="));
  ProcessResult plan = run_cramq_shell("query " + db() + " --explain" + q);
  EXPECT_EQ(plan.exit_code, 0);
  EXPECT_THAT(plan.out, HasSubstr("SCAN"));
  ProcessResult dump = run_cramq_shell("query " + db() + " --dump-after=resolve" + q);
  EXPECT_EQ(dump.exit_code, 0);
  EXPECT_THAT(dump.out, HasSubstr("$Query/1"));
}

TEST_F(QueryCliTest, QueryFileAndLimit) {
  std::string file = std::string(CRAMQ_BINARY_DIR) + "/test-dbs/" + name_ + ".dl";
  std::ofstream(file) << "% all tasks\n?- Task(t).\n";
  ProcessResult r = run_cramq_shell("query " + db() + " --no-lib -f " + file + " --limit 3");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr("(3 rows, more not shown (--limit))"));
}

// #13 item 4: --limit prints N rows, sorted, and says that more were cut off; a program that never ends
// stops at the memory ceiling with one line and exit code 3 (could not finish).
TEST_F(QueryCliTest, LimitPrintsSortedRowsOfACrossProduct) {
  ProcessResult r =
      run_cramq_shell("query " + db() + " --no-lib --format csv --limit 4 -e '?- Task(a), Task(b).'");
  ASSERT_EQ(r.exit_code, 0) << r.describe();
  std::istringstream lines(r.out);
  std::vector<std::string> rows;
  for (std::string line; std::getline(lines, line);) rows.push_back(line);
  ASSERT_EQ(rows.size(), 5u) << r.out;
  EXPECT_EQ(rows[0], "episode,a,b");
  EXPECT_TRUE(std::is_sorted(rows.begin() + 1, rows.end())) << r.out;
  ProcessResult table = run_cramq_shell("query " + db() + " --no-lib --limit 4 -e '?- Task(a), Task(b).'");
  EXPECT_THAT(table.out, HasSubstr("(4 rows, more not shown (--limit))"));
}

TEST_F(QueryCliTest, AProgramThatNeverEndsStopsAtTheMemoryCeiling) {
  ProcessResult r = run_cramq_shell(
      "query " + db() + " --no-lib --memory-limit 16 -e 'N(0). N(x) :- N(y), x = y + 1. ?- N(x).'");
  EXPECT_EQ(r.exit_code, 3) << r.describe();
  EXPECT_EQ(r.err,
            "cramq query: query stopped at the memory ceiling of 16 MiB (raise it with --memory-limit, or "
            "print fewer rows with --limit)\n");
  EXPECT_EQ(r.out, "");
  ProcessResult bad = run_cramq_shell("query " + db() + " --no-lib --memory-limit -3 -e '?- Task(t).'");
  EXPECT_EQ(bad.exit_code, 2) << bad.describe();
}

TEST_F(QueryCliTest, MissingDatabaseAndBothOrNeitherQuery) {
  EXPECT_EQ(run_cramq_shell("query /nonexistent/x.db --no-lib -e '?- Task(t).'").exit_code, 2);
  EXPECT_EQ(run_cramq_shell("query " + db()).exit_code, 2);
  EXPECT_EQ(run_cramq_shell("query " + db() + " -e '?- Task(t).' -f x.dl").exit_code, 2);
}

// #13 item 6: the lowering and the engine named a --facts relation's temp table differently when
// the name held `_` (one dropped it), so `--facts My_Colors=f.csv` failed with "no such table".
TEST_F(QueryCliTest, AFactsRelationNameWithAnUnderscoreIsQueried) {
  std::string csv = std::string(CRAMQ_BINARY_DIR) + "/test-dbs/" + name_ + ".csv";
  std::ofstream(csv) << "Cup1,Green\nBowl1,Red\n";
  ProcessResult r =
      run_cramq_shell("query " + db() + " --no-lib --facts My_Colors=" + csv + " --facts MyColors=" + csv +
                      " -e '?- My_Colors(o, Green), MyColors(o, c).'");
  EXPECT_EQ(r.exit_code, 0) << r.describe();
  EXPECT_THAT(r.out, HasSubstr("Cup1  Green"));
  EXPECT_THAT(r.out, ::testing::Not(HasSubstr("Bowl1")));
}

// #14 item 12: the --facts relation name was pasted into SQL run by sqlite3_exec, several statements
// at once, so a name could add statements (`WITH RECURSIVE ...` ran). It must be refused as bad input
// before any SQL is built from it, and the database must be unchanged.
TEST_F(QueryCliTest, AnSqlInjectionThroughAFactsRelationNameIsRefused) {
  std::string csv = std::string(CRAMQ_BINARY_DIR) + "/test-dbs/" + name_ + ".csv";
  std::ofstream(csv) << "Cup1,1\n";
  auto file_bytes = [&] {
    std::ifstream in(db(), std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string before = file_bytes();
  for (const std::string& name :
       {std::string("R_1 (ep, c0, c1); WITH RECURSIVE n(x) AS (SELECT 1 UNION ALL SELECT x + 1 FROM n) "
                    "SELECT count(*) FROM n; CREATE TEMP TABLE cramq_csv_X"),
        std::string("R; DROP TABLE tasks; --"), std::string("R\"x\""), std::string("Ré"), std::string("_R"),
        std::string("r")}) {
    ProcessResult r =
        run_cramq_shell("query " + db() + " --no-lib --facts '" + name + "=" + csv + "' -e '?- Task(t).'");
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.describe();
    EXPECT_THAT(r.err, HasSubstr("the relation name must be one Capitalized identifier")) << name;
  }
  EXPECT_EQ(file_bytes(), before);
}

TEST_F(QueryCliTest, InProcessRunCli) {
  std::ostringstream out, err;
  int code =
      cramq::cli::run_cli({"cramq", "query", db(), "--no-lib", "-e", "?- Occurs(PickUp(o), t)."}, out, err);
  EXPECT_EQ(code, 0) << err.str();
  EXPECT_THAT(out.str(), HasSubstr("ep-1     Cup1  20.000s"));
}

}  // namespace
}  // namespace cramq::datalog::testing

namespace cramq::datalog::testing {
namespace {

// #14 item 19: SQLite's limits are lowered around or reported at the rule, never a raw SQLite error.
// 600 rules for one predicate exceed SQLite's 500 terms of one compound SELECT: the union is nested,
// and the answers are those of the one rule that implies all the others.
TEST_F(QueryCliTest, SixHundredRulesForOnePredicateAnswerAsTheirUnion) {
  const std::string file = std::string(CRAMQ_BINARY_DIR) + "/test-dbs/" + name_ + "-many.dl";
  {
    std::ofstream out(file);
    for (int i = 0; i < 600; ++i) out << "P(t) :- TaskStart(t, s), s >= " << i << "ns.\n";
    out << "?- P(t).\n";
  }
  const ProcessResult many = run_cramq_shell("query " + db() + " --no-lib --format csv -f " + file);
  ASSERT_EQ(many.exit_code, 0) << many.describe().substr(0, 2000);
  const ProcessResult one = run_cramq_shell("query " + db() + " --no-lib --format csv -e '?- Task(t).'");
  ASSERT_EQ(one.exit_code, 0) << one.describe();
  EXPECT_EQ(many.out, one.out);  // every task starts at or after 0 ns
  EXPECT_GT(std::count(one.out.begin(), one.out.end(), '\n'), 2);
}

// Arithmetic deeper than SQLite's parser takes is E013 at the operator, exit 2: 20,000 chained `+` crashed
// cramq (a recursive pass overflowed the stack) and 90 were a raw `parser stack overflow`.
TEST_F(QueryCliTest, ArithmeticNestedTooDeeplyIsADiagnosticNotACrash) {
  auto sum = [](int terms) {
    std::string e = "1";
    for (int i = 1; i < terms; ++i) e += " + 1";
    return e;
  };
  const std::string file = std::string(CRAMQ_BINARY_DIR) + "/test-dbs/" + name_ + "-sum.dl";
  std::ofstream(file) << "?- x = " << sum(20000) << ".\n";
  const ProcessResult crash = run_cramq_shell("query " + db() + " --no-lib -f " + file);
  EXPECT_EQ(crash.exit_code, 2) << crash.describe().substr(0, 2000);
  EXPECT_THAT(crash.err, HasSubstr(":1:108: error[E013]: arithmetic nested too deeply"))
      << crash.err.substr(0, 500);
  // At the limit the answer is computed: 25 terms (24 operators), 12 nested divisions.
  const ProcessResult sum25 =
      run_cramq_shell("query " + db() + " --no-lib --format csv -e '?- x = " + sum(25) + ".'");
  EXPECT_EQ(sum25.exit_code, 0) << sum25.describe();
  EXPECT_THAT(sum25.out, HasSubstr(",25\n"));
  std::string divided = "4096";
  for (int i = 0; i < 12; ++i) divided = "(" + divided + " / 2)";
  const ProcessResult half =
      run_cramq_shell("query " + db() + " --no-lib --format csv -e '?- x = " + divided + ".'");
  EXPECT_EQ(half.exit_code, 0) << half.describe();
  EXPECT_THAT(half.out, HasSubstr(",1.0\n"));
  const ProcessResult deeper =
      run_cramq_shell("query " + db() + " --no-lib -e '?- x = (" + divided + " / 2).'");
  EXPECT_EQ(deeper.exit_code, 2) << deeper.describe();
  EXPECT_THAT(deeper.err, HasSubstr("error[E013]: arithmetic nested too deeply"));
}

// A goal pattern nested 40 deep needs more than 64 tables in one join: E071 at the rule, exit 2.
TEST_F(QueryCliTest, AJoinWiderThanSqliteAllowsIsADiagnosticAtItsRule) {
  std::string pattern = "x";
  for (int i = 0; i < 40; ++i) pattern = "A(" + pattern + ")";
  const ProcessResult r =
      run_cramq_shell("query " + db() + " --no-lib -e 'Deep(t) :- TaskGoal(t, " + pattern + "). Deep.'");
  EXPECT_EQ(r.exit_code, 2) << r.describe().substr(0, 2000);
  EXPECT_THAT(r.err, HasSubstr("<query>:1:1: error[E071]: this rule needs ")) << r.err.substr(0, 2000);
  EXPECT_THAT(r.err, HasSubstr("SQLite joins at most 64"));
  EXPECT_THAT(r.err, Not(HasSubstr("SQLite: at most 64 tables")));
}

}  // namespace
}  // namespace cramq::datalog::testing
