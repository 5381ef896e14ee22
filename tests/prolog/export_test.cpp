// cramq export --prolog on a real SQLite database of schema version 2, loaded back into SWI-Prolog.
#include "cramq/prolog/export.h"
#include "cramq/store/database.h"
#include "cramq/store/pose_samples.h"

#include <sqlite3.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "common/cli_runner.h"
#include "exit_codes.h"
#include "export_command.h"

namespace cramq::prolog {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool have_swipl() {
  return cramq::testing::run_shell("swipl --version >/dev/null 2>&1").exit_code == 0;
}

// A small episode written with plain SQL against src/store/schema.sql: one of each kind of fact, and the
// awkward values (a quote in a string, a never-ended task, an open interval, a float pose).
class PrologExport : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cramq_prolog_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    db_path_ = (dir_ / "episodes.db").string();
    ASSERT_EQ(sqlite3_open(db_path_.c_str(), &db_), SQLITE_OK);
    ASSERT_TRUE(cramq::store::attach_pose_samples(db_));
    exec(read_text(fs::path(CRAMQ_SOURCE_DIR) / "src/store/schema.sql"));
    exec("PRAGMA user_version = " + std::to_string(cramq::store::kSchemaVersion));
    exec(R"sql(
      INSERT INTO episodes (episode, uuid, name, scenario, wall_start_ns, duration_ns, integrity, imported_at)
        VALUES (1, '0a0b0c0d-0000-4000-8000-000000000001', 'set-table', 'set_table', 0, 9000, 'complete', 'now');
      INSERT INTO terms (term, kind, functor, arity, ival, fval, text, key) VALUES
        (1, 1, 'Robot', 0, NULL, NULL, 'Robot', x'01'),
        (2, 1, 'Cup1', 0, NULL, NULL, 'Cup1', x'02'),
        (3, 1, 'Table', 0, NULL, NULL, 'Table', x'03'),
        (4, 5, 'ObjectInHand', 1, NULL, NULL, 'ObjectInHand(Cup1)', x'04'),
        (5, 5, 'Achieve', 1, NULL, NULL, 'Achieve(ObjectInHand(Cup1))', x'05'),
        (6, 1, 'Done', 0, NULL, NULL, 'Done', x'06'),
        (7, 1, 'Failed', 0, NULL, NULL, 'Failed', x'07'),
        (8, 1, 'Green', 0, NULL, NULL, 'Green', x'08'),
        (9, 5, 'Color', 1, NULL, NULL, 'Color(Green)', x'09'),
        (10, 6, NULL, 0, 1, NULL, 'Desig#1', x'0a'),
        (11, 1, 'ObjectNotFound', 0, NULL, NULL, 'ObjectNotFound', x'0b'),
        (12, 4, 'it''s "x"', 0, NULL, NULL, '"it''s \"x\""', x'0c'),
        (13, 2, NULL, 0, 42, 42.0, '42', x'0d'),
        (14, 3, NULL, 0, NULL, 2.5, '2.5', x'0e'),
        (15, 7, NULL, 0, NULL, NULL, 'Pose(1.0, 2.0, 0.0, 1.0, 0.0, 0.0, 0.0)', x'0f'),
        (16, 5, 'PickUp', 1, NULL, NULL, 'PickUp(Cup1)', x'10'),
        (17, 1, 'Grasp', 0, NULL, NULL, 'Grasp', x'11'),
        (18, 5, 'Loc', 2, NULL, NULL, 'Loc(Robot, Table)', x'12'),
        (19, 5, 'Achieve', 1, NULL, NULL, 'Achieve(Loc(Robot, Table))', x'13'),
        (20, 1, 'Navigate', 0, NULL, NULL, 'Navigate', x'14'),
        (21, 1, 'Active', 0, NULL, NULL, 'Active', x'15'),
        (22, 1, 'SetTable', 0, NULL, NULL, 'SetTable', x'16'),
        (23, 1, 'reason', 0, NULL, NULL, 'reason', x'17');
      INSERT INTO term_args (term, pos, arg) VALUES (4, 0, 2), (5, 0, 4), (9, 0, 8), (16, 0, 2),
        (18, 0, 1), (18, 1, 3), (19, 0, 18);
      INSERT INTO term_poses VALUES (15, 1.0, 2.0, 0.0, 1.0, 0.0, 0.0, 0.0);
      INSERT INTO tasks (task, episode, log_id, parent, name, goal, t_start, t_end, outcome, result) VALUES
        (1, 1, 1, NULL, 22, NULL, 0, 9000, 7, NULL),
        (2, 1, 2, 1, 20, 19, 10, 2000, 6, 15),
        (3, 1, 3, 1, 17, 5, 2000, 5000, 7, NULL),
        (4, 1, 4, 3, 17, NULL, 2500, NULL, NULL, NULL);
      INSERT INTO task_closure VALUES (1, 2, 1), (1, 3, 1), (1, 4, 2), (3, 4, 1);
      INSERT INTO task_status VALUES (2, 21, 10, 2000), (2, 6, 2000, 9223372036854775807);
      INSERT INTO failures VALUES (1, 1, 1, 3, 11, 5000);
      INSERT INTO failure_attributes VALUES (1, 23, 12);
      INSERT INTO fluents VALUES (1, 8, 13, 0, 9223372036854775807);
      INSERT INTO designators VALUES (10, 1, 1, 'object', 0);
      INSERT INTO designator_properties VALUES (10, 9, 0, 9223372036854775807);
      INSERT INTO designator_newest VALUES (10, 10, 0, 9223372036854775807);
      INSERT INTO designator_chain VALUES (10, 10, 0);
      INSERT INTO designator_values VALUES (10, 1, 2, 1000, 9223372036854775807);
      INSERT INTO occasions VALUES (1, 18, 0, 2000), (1, 4, 3000, 9223372036854775807);
      INSERT INTO events VALUES (1, 16, 3000);
      INSERT INTO poses (episode, frame, t, t_end, x, y, z, qw, qx, qy, qz) VALUES
        (1, 1, 0, 10, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0),
        (1, 1, 10, 20, 0.5, 0.25, 0.0, 0.7071067811865476, 0.0, 0.0, 0.7071067811865476),
        (1, 1, 20, 9223372036854775807, 1.0, 0.5, 0.0, 1.0, 0.0, 0.0, 0.0);
    )sql");
  }
  void TearDown() override {
    database_.reset();
    sqlite3_close(db_);
    fs::remove_all(dir_);
  }
  void exec(const std::string& sql) {
    char* error = nullptr;
    ASSERT_EQ(sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error), SQLITE_OK) << (error ? error : "");
  }
  // Consults `facts` in SWI-Prolog and prints the solutions of `goal` (one `format` per solution).
  std::string swipl(const std::string& facts, const std::string& goal) {
    const std::string script = (dir_ / "goal.pl").string();
    std::ofstream(script) << ":- initialization(main, main).\nmain :- consult('" << facts << "'), " << goal
                          << ".\n";
    const cramq::testing::ProcessResult run = cramq::testing::run_shell("swipl " + script + " 2>&1");
    EXPECT_EQ(run.exit_code, 0) << run.out;
    return run.out;
  }

  // The database as the exporter gets it: opened read-only through store::Database (after the
  // fixture's writes, so that it sees them).
  store::Database& database() {
    if (!database_) {
      auto opened = store::Database::open(db_path_, store::OpenMode::kReadOnly);
      EXPECT_TRUE(opened) << opened.status().to_string();
      if (opened) database_ = std::move(*opened);
    }
    return *database_;
  }

  fs::path dir_;
  std::string db_path_;
  sqlite3* db_ = nullptr;
  std::unique_ptr<store::Database> database_;
};

TEST_F(PrologExport, CountsEveryFactOfEveryPredicate) {
  std::ostringstream out;
  Result<ExportStats> stats = export_facts(database(), out);
  ASSERT_TRUE(stats) << stats.status().to_string();
  EXPECT_EQ(stats->facts_per_predicate.at("task/2"), 4);
  EXPECT_EQ(stats->facts_per_predicate.at("task_goal/3"), 2);
  EXPECT_EQ(stats->facts_per_predicate.at("task_end/3"), 3);  // task 4 never ended
  EXPECT_EQ(stats->facts_per_predicate.at("subtask/3"), 3);
  EXPECT_EQ(stats->facts_per_predicate.at("top_level/2"), 1);
  EXPECT_EQ(stats->facts_per_predicate.at("task_outcome/3"), 3);
  EXPECT_EQ(stats->facts_per_predicate.at("pose/10"), 3);
  EXPECT_EQ(stats->facts_per_predicate.at("designator_equate/4"), 0);
  const std::string text = out.str();
  EXPECT_NE(text.find("task_goal(1, 3, 'Achieve'('ObjectInHand'('Cup1'))).\n"), std::string::npos) << text;
  EXPECT_NE(text.find("failure_attribute(1, 1, reason, \"it's \\\"x\\\"\").\n"), std::string::npos) << text;
  EXPECT_NE(text.find("designator_value(1, desig(10), 'Cup1', 1000, 9223372036854775807).\n"),
            std::string::npos);
  EXPECT_NE(text.find("task_result(1, 2, 'Pose'(1.0, 2.0, 0.0, 1.0, 0.0, 0.0, 0.0)).\n"), std::string::npos);
  EXPECT_NE(text.find(":- dynamic(designator_equate/4).\n"), std::string::npos);
}

TEST_F(PrologExport, TwoExportsOfOneDatabaseAreIdentical) {
  std::ostringstream a, b;
  ASSERT_TRUE(export_facts(database(), a));
  ASSERT_TRUE(export_facts(database(), b));
  EXPECT_EQ(a.str(), b.str());
}

TEST_F(PrologExport, SwiPrologLoadsTheFactsAndAnswersThePapersPatterns) {
  if (!have_swipl()) GTEST_SKIP() << "swipl not installed (tools/install-deps.sh installs swi-prolog-nox)";
  const std::string facts = (dir_ / "facts.pl").string();
  std::ostringstream out, err;
  cli::ExportOptions options;
  options.database = db_path_;
  options.prolog = true;
  options.output = facts;
  ASSERT_EQ(cli::run_export(options, out, err), cli::kExitOk) << err.str();
  EXPECT_NE(err.str().find("wrote"), std::string::npos);
  // Counts as Prolog sees them, and the structural match of a nested goal.
  EXPECT_EQ(swipl(facts,
                  "aggregate_all(count, task(_, _), N1), aggregate_all(count, pose(_,_,_,_,_,_,_,_,_,_), N2),"
                  "aggregate_all(count, designator_equate(_,_,_,_), N3), format('~w ~w ~w~n', [N1, N2, N3])"),
            "4 3 0\n");
  EXPECT_EQ(swipl(facts,
                  "forall((task_goal(E, T, 'Achieve'('ObjectInHand'(O))), subtask(E, P, T), top_level(E, P)),"
                  "format('~w ~w ~w~n', [T, O, P]))"),
            "3 Cup1 1\n");
  // Strings, floats, big integers and designators read back as the values they were.
  EXPECT_EQ(swipl(facts,
                  "failure_attribute(1, 1, reason, V), string(V), string_length(V, L),"
                  "designator_property(1, desig(10), 'Color'(C), _, End), End =:= 9223372036854775807,"
                  "pose(1, 'Robot', 10, X, _, _, Qw, _, _, _), float(X),"
                  "format('~w ~w ~w ~w~n', [L, C, X, Qw])"),
            "8 Green 0.5 0.7071067811865476\n");
}

TEST_F(PrologExport, WithoutPosesThePosePredicateIsEmptyButDeclared) {
  std::ostringstream out;
  ExportOptions options;
  options.include_poses = false;
  Result<ExportStats> stats = export_facts(database(), out, options);
  ASSERT_TRUE(stats);
  EXPECT_EQ(stats->facts_per_predicate.at("pose/10"), 0);
  EXPECT_EQ(out.str().find("pose(1,"), std::string::npos);
  EXPECT_NE(out.str().find(":- dynamic(pose/10).\n"), std::string::npos);
}

TEST_F(PrologExport, MissingDatabaseIsBadInputWithThePath) {
  std::ostringstream out, err;
  const std::string missing = (dir_ / "nope.db").string();
  cli::ExportOptions options;
  options.database = missing;
  options.prolog = true;
  EXPECT_EQ(cli::run_export(options, out, err), cli::kExitBadInput);
  const std::string message = err.str();
  EXPECT_NE(message.find(missing), std::string::npos) << message;
  EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 1);
}

// #16 item 1: Prolog is the only format, so --prolog may be left out.
TEST_F(PrologExport, WithoutTheFormatFlagPrologIsWritten) {
  std::ostringstream out, err;
  cli::ExportOptions options;
  options.database = db_path_;
  EXPECT_EQ(cli::run_export(options, out, err), cli::kExitOk) << err.str();
  EXPECT_NE(out.str().find("task(1, "), std::string::npos) << out.str().substr(0, 400);
}

TEST_F(PrologExport, NewerSchemaIsRefusedAndLeavesNoOutputFile) {
  exec("PRAGMA user_version = 7");
  const std::string facts = (dir_ / "facts.pl").string();
  std::ostringstream out, err;
  cli::ExportOptions options;
  options.database = db_path_;
  options.prolog = true;
  options.output = facts;
  EXPECT_EQ(cli::run_export(options, out, err), cli::kExitBadInput);
  EXPECT_NE(err.str().find("is newer than this cramq"), std::string::npos) << err.str();
  EXPECT_FALSE(fs::exists(facts));
  EXPECT_FALSE(fs::exists(facts + ".tmp"));
}

// #14 item 10: NaN and -0.0 were exported as 0.0 (SQLite keeps neither in a REAL column), an atom was
// cut at a NUL byte, and the header always said "schema version 1". SWI-Prolog must read back the
// values that were stored.
TEST_F(PrologExport, NanNegativeZeroAndNulBytesReadBackAsStored) {
  if (!have_swipl()) GTEST_SKIP() << "swipl not installed (tools/install-deps.sh installs swi-prolog-nox)";
  exec(R"sql(
    INSERT INTO terms (term, kind, functor, arity, ival, fval, text, key) VALUES
      (24, 3, NULL, 0, NULL, NULL, 'nan', x'03000000000000f87f'),
      (25, 3, NULL, 0, NULL, -0.0, '-0.0', x'030000000000000080'),
      (26, 1, 'Nul' || char(0) || 'Byte', 0, NULL, NULL, 'NulByte', x'1a');
    INSERT INTO fluents VALUES (1, 26, 24, 100, 200), (1, 26, 25, 200, 300);
  )sql");
  const std::string facts = (dir_ / "facts.pl").string();
  {
    std::ofstream file(facts, std::ios::binary);
    ASSERT_TRUE(export_facts(database(), file));
  }
  const std::string text = read_text(facts);
  EXPECT_NE(text.find("(database schema version " + std::to_string(store::kSchemaVersion) + ")"),
            std::string::npos);
  EXPECT_EQ(swipl(facts,
                  "forall((fluent_value(1, F, V, B, _), B >= 100), (atom_length(F, L), format('~w ~w ~w~n', "
                  "[B, L, V])))"),
            "100 8 1.5NaN\n200 8 -0.0\n");
}

TEST_F(PrologExport, DanglingTermReferenceIsCorruption) {
  exec("UPDATE tasks SET goal = 999 WHERE task = 2");
  std::ostringstream out;
  Result<ExportStats> stats = export_facts(database(), out);
  ASSERT_FALSE(stats);
  EXPECT_EQ(stats.status().code(), StatusCode::kCorruption);
  EXPECT_NE(stats.status().message().find("999"), std::string::npos);
}

}  // namespace
}  // namespace cramq::prolog
