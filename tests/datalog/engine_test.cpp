// The QueryEngine API: rule loading, includes, CSV facts, predicate listing, pass dumps, timeouts and
// the read-only connection.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sqlite3.h>

#include <filesystem>
#include <fstream>

#include "kitchen_db.h"

namespace cramq::datalog::testing {
namespace {

// True when two neighbouring rows are out of the printed order.
bool row_order_broken(const std::vector<std::vector<Value>>& rows) {
  for (std::size_t i = 1; i < rows.size(); ++i) {
    for (std::size_t c = 0; c < rows[i].size(); ++c) {
      const Value& a = rows[i - 1][c];
      const Value& b = rows[i][c];
      bool numeric = (a.kind == ValueKind::kTime || a.kind == ValueKind::kNumber) && a.kind == b.kind;
      if (numeric ? a.number == b.number : a.text == b.text) continue;
      if (numeric ? a.number > b.number : a.text > b.text) return true;
      break;
    }
  }
  return false;
}

using ::testing::ElementsAre;
using ::testing::HasSubstr;

class EngineTest : public ::testing::Test {
 protected:
  void SetUp() override {
    name_ = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    {
      FixtureDb db(fixture_db_path(name_));
      kitchen_ = build_kitchen(db);
    }
  }
  std::string path() const { return std::string(CRAMQ_BINARY_DIR) + "/test-dbs/" + name_ + ".db"; }
  std::string rules_dir() const { return std::string(CRAMQ_SOURCE_DIR) + "/tests/datalog/rules"; }
  // An engine on the kitchen database with `csv_text`, written to `file` in the build tree, as the
  // user relation `predicate` (what `cramq query --facts predicate=file` loads).
  std::unique_ptr<QueryEngine> engine_with_facts(const std::string& predicate, const std::string& file,
                                                 const std::string& csv_text) {
    const std::string csv = std::string(CRAMQ_BINARY_DIR) + "/test-dbs/" + file;
    std::ofstream(csv) << csv_text;
    EngineOptions options;
    options.facts = {FactsFile{predicate, csv}};
    return open_engine(path(), options);
  }
  std::string name_;
  Kitchen kitchen_;
};

TEST_F(EngineTest, AnOlderSchemaVersionIsRefusedWithWhatToDo) {
  {
    FixtureDb db(fixture_db_path(name_ + "_v1"));
    db.exec("PRAGMA user_version = 1");
  }
  auto engine =
      open_engine_at(std::string(CRAMQ_BINARY_DIR) + "/test-dbs/" + name_ + "_v1.db", EngineOptions{});
  ASSERT_FALSE(engine);
  EXPECT_EQ(engine.status().code(), StatusCode::kNotSupported);
  EXPECT_THAT(engine.status().message(), HasSubstr("database schema version 1 is older than this cramq (" +
                                                   std::to_string(store::kSchemaVersion) +
                                                   ") and cannot be upgraded; "
                                                   "re-import the logs into a new file"));
}

TEST_F(EngineTest, IncludeLoadsARuleFileFromTheLibraryDirectory) {
  EngineOptions options;
  options.library_dirs = {rules_dir()};
  auto engine = open_engine(path(), options);
  EXPECT_THAT(answers(*engine, "include \"kitchen_rules\". ?- FailedGrasp(t)."),
              ElementsAre("ep-1 | Task#" + std::to_string(kitchen_.grasp_bowl),
                          "ep-2 | Task#" + std::to_string(kitchen_.grasp_cup2)));
}

TEST_F(EngineTest, LibraryDirectoryRulesAreLoadedByDefault) {
  EngineOptions options;
  options.library_dirs = {rules_dir()};
  options.load_library = true;
  auto engine = open_engine_at(path(), options);
  ASSERT_TRUE(engine.is_ok()) << engine.status().message();
  EXPECT_THAT(answers(**engine, "FailedGrasp."), ::testing::SizeIs(2));
  auto preds = (*engine)->predicates();
  ASSERT_TRUE(preds.is_ok());
  bool found = false;
  for (const PredicateInfo& p : *preds) {
    if (p.name == "FailedGrasp") {
      found = true;
      EXPECT_EQ(p.arity, 1);
      EXPECT_FALSE(p.builtin);
      EXPECT_EQ(p.doc, "Grasp tasks that ended in failure.");
      EXPECT_THAT(p.file, HasSubstr("kitchen_rules.dl"));
      EXPECT_EQ(p.line, 2);
    }
  }
  EXPECT_TRUE(found);
}

TEST_F(EngineTest, LoadRulesKeepsRulesForLaterRunsAndRejectsBrokenOnes) {
  auto engine = open_engine(path());
  ASSERT_TRUE(
      engine->load_rules("Slow(t) :- TaskStart(t, s), TaskEnd(t, e), e - s > 30s.", "<repl>").is_ok());
  EXPECT_THAT(answers(*engine, "?- Slow(t), TopLevel(t)."), ::testing::SizeIs(2));
  std::vector<Diagnostic> diags;
  Status bad = engine->load_rules("Broken(t) :- Tsk(t).", "<repl>", &diags);
  EXPECT_FALSE(bad.is_ok());
  ASSERT_EQ(diags.size(), 1u);
  EXPECT_EQ(diags[0].code, "E030");
  EXPECT_EQ(diags[0].line, 1);
  EXPECT_EQ(diags[0].col, 14);
  EXPECT_THAT(diags[0].notes, ElementsAre("did you mean `Task`?"));
  // The broken text was not kept: the next run still compiles.
  EXPECT_THAT(answers(*engine, "?- Slow(t), TopLevel(t)."), ::testing::SizeIs(2));
  EXPECT_FALSE(engine->load_rules("?- Task(t).", "<repl>").is_ok());
}

// A query that only renames a relation reads it without DISTINCT when the relation cannot hold
// duplicates; CSV rows and facts can, and are still answered once each.
TEST_F(EngineTest, RepeatedCsvRowsAndFactsAreAnsweredOnce) {
  auto engine = engine_with_facts("Weight", "repeated.csv", "Cup1,250\nCup1,250\nBowl1,400\n");
  ASSERT_NE(engine, nullptr);
  EXPECT_THAT(answers(*engine, "Weight(o, g)."), ElementsAre("- | Bowl1 | 400", "- | Cup1 | 250"));
  EXPECT_THAT(answers(*engine, "P(1). P(1). P(2). P(x)."), ElementsAre("- | 1", "- | 2"));
  EXPECT_THAT(answers(*engine, "P(1). P(1). Q(x) :- P(x). Q(x) :- P(x), x > 0. Q(x)."), ElementsAre("- | 1"));
}

// vm_steps counts the work of the run's statements: more rows read, more steps, and the same query the
// same steps.
TEST_F(EngineTest, ARunCountsTheVirtualMachineStepsOfItsStatements) {
  auto engine = open_engine(path());
  ASSERT_NE(engine, nullptr);
  auto one = engine->run("?- TaskName(t, Grasp), TaskOutcome(t, Done).", "q", {});
  auto all = engine->run("?- Task(t), TaskName(t, n).", "q", {});
  ASSERT_TRUE(one && all);
  EXPECT_GT(one->vm_steps, 0);
  EXPECT_GT(all->vm_steps, one->vm_steps);
  auto again = engine->run("?- Task(t), TaskName(t, n).", "q", {});
  ASSERT_TRUE(again);
  EXPECT_EQ(again->vm_steps, all->vm_steps);  // the same work, whatever the machine's load
}

// `cramq check` times each (rule, episode) on its own (#15 item 4): a per-episode run evaluates the
// query once per episode and measures each evaluation. The answers are those of the one whole run;
// the episode with more tasks does more work, counted in VM steps, which the machine's load does not
// change.
TEST_F(EngineTest, APerEpisodeRunEvaluatesAndMeasuresEachEpisodeOnItsOwn) {
  auto engine = open_engine(path());
  ASSERT_NE(engine, nullptr);
  RunOptions per_episode;
  per_episode.per_episode = true;
  const std::string program =
      "Below(a, b) :- Subtask(a, b). Below(a, c) :- Below(a, b), Subtask(b, c).\n"
      "?- Task(t), TaskName(t, n), not Below(t, t).";
  auto whole = engine->run(program, "q", {});
  auto each = engine->run(program, "q", per_episode);
  ASSERT_TRUE(whole && each) << (whole ? each.status().message() : whole.status().message());
  EXPECT_TRUE(whole->episode_runs.empty());
  EXPECT_EQ(answers(*engine, program, per_episode), answers(*engine, program));
  ASSERT_EQ(each->episode_runs.size(), 2u);
  const EpisodeRun& ep1 = each->episode_runs[0];
  const EpisodeRun& ep2 = each->episode_runs[1];
  EXPECT_EQ(ep1.episode, kitchen_.ep1);
  EXPECT_EQ(ep2.episode, kitchen_.ep2);
  std::size_t rows1 = 0;
  for (const auto& row : whole->rows) rows1 += row[0].id == kitchen_.ep1 ? 1 : 0;
  EXPECT_EQ(ep1.rows, rows1);
  EXPECT_EQ(ep2.rows, whole->rows.size() - rows1);
  EXPECT_GT(ep1.rows, ep2.rows);
  EXPECT_GT(ep1.vm_steps, ep2.vm_steps);
  EXPECT_GT(ep2.vm_steps, 0);
  EXPECT_GE(ep1.seconds, 0.0);
  EXPECT_GE(ep2.seconds, 0.0);
  EXPECT_GE(each->shared_seconds, 0.0);
  EXPECT_FALSE(each->evaluated_whole);
  // A query that is not narrowed to one episode is evaluated once, with the same answers.
  RunOptions not_narrowed = per_episode;
  not_narrowed.max_dry_run_work = 1;
  auto once = engine->run(program, "q", not_narrowed);
  ASSERT_TRUE(once);
  EXPECT_TRUE(once->evaluated_whole);
  EXPECT_TRUE(once->episode_runs.empty());
  EXPECT_EQ(answers(*engine, program, not_narrowed), answers(*engine, program));
  // A limit counts the answers of all episodes together.
  per_episode.limit = 1;
  auto limited = engine->run(program, "q", per_episode);
  ASSERT_TRUE(limited);
  EXPECT_EQ(limited->rows.size(), 1u);
  EXPECT_TRUE(limited->truncated);
}

// A query compiles only the library rules it reaches (QueryEngine::open checked them all); through
// them it reaches rules of the library it does not name, and its errors are those of the whole
// program: "did you mean" names library predicates it does not reach.
TEST_F(EngineTest, AQueryCompilesTheLibraryRulesItReachesAndReportsErrorsWithAllOfThem) {
  const std::string dir = std::string(CRAMQ_BINARY_DIR) + "/test-dbs/pruned-library";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/lib.dl") << "% Grasps.\nGraspTask(t) :- TaskName(t, Grasp).\n"
                                    "FailedGraspTask(t) :- GraspTask(t), TaskOutcome(t, Failed).\n"
                                    "NavigationTask(t) :- TaskName(t, Navigate).\n";
  EngineOptions options;
  options.library_dirs = {dir};
  options.load_library = true;
  auto engine = open_engine_at(path(), options);
  ASSERT_TRUE(engine.is_ok()) << engine.status().message();
  EXPECT_THAT(answers(**engine, "?- FailedGraspTask(t)."),
              ElementsAre("ep-1 | Task#" + std::to_string(kitchen_.grasp_bowl),
                          "ep-2 | Task#" + std::to_string(kitchen_.grasp_cup2)));
  auto misspelt = (*engine)->run("?- FailedGraspTask(t), NavigationTsk(t).", "q", {});
  ASSERT_FALSE(misspelt.is_ok());
  EXPECT_THAT(misspelt.status().message(), HasSubstr("did you mean `NavigationTask`?"));
  auto wrong_arity = (*engine)->run("?- NavigationTask(t, x).", "q", {});
  ASSERT_FALSE(wrong_arity.is_ok());
  EXPECT_THAT(wrong_arity.status().message(), HasSubstr("NavigationTask"));
}

// A run reads in one transaction and ends it: the next run sees what was written in between (an
// import into the same file), and CSV facts loaded by a run stay for the next.
TEST_F(EngineTest, EachRunSeesTheDatabaseAsItIsWhenTheRunStarts) {
  auto engine = engine_with_facts("Weight", "between_runs.csv", "Cup1,250\n");
  ASSERT_NE(engine, nullptr);
  EXPECT_THAT(answers(*engine, "?- Episode(e), EpisodeName(e, n)."), ::testing::SizeIs(2));
  EXPECT_THAT(answers(*engine, "?- Weight(o, g)."), ElementsAre("- | Cup1 | 250"));
  {
    sqlite3* writer = nullptr;
    ASSERT_EQ(sqlite3_open(path().c_str(), &writer), SQLITE_OK);
    EXPECT_EQ(
        sqlite3_exec(writer,
                     "INSERT INTO episodes (uuid, name, wall_start_ns, duration_ns, integrity, imported_at) "
                     "VALUES ('between-runs', 'ep-3', 0, 0, 'complete', 'now')",
                     nullptr, nullptr, nullptr),
        SQLITE_OK)
        << sqlite3_errmsg(writer);
    sqlite3_close(writer);
  }
  EXPECT_THAT(answers(*engine, "?- Episode(e), EpisodeName(e, n)."), ::testing::SizeIs(3));
  EXPECT_THAT(answers(*engine, "?- Weight(o, g)."), ElementsAre("- | Cup1 | 250"));
}

TEST_F(EngineTest, CsvFactsAreARelation) {
  auto engine = engine_with_facts("Weight", "weights.csv",
                                  "object,grams\nCup1,250\nBowl1,400\n\"odd, name\",1\nLoc(Cup1, Table),7\n");
  ASSERT_NE(engine, nullptr);
  EXPECT_THAT(answers(*engine, "?- Weight(o, g), g > 300."), ElementsAre("- | Bowl1 | 400"));
  EXPECT_THAT(answers(*engine, "?- Weight(o, g), Holds(ObjectInHand(o), 30s)."),
              ElementsAre("ep-1 | Cup1 | 250"));
  EXPECT_THAT(answers(*engine, "?- Weight(Loc(x, y), g)."), ElementsAre("- | Cup1 | Table | 7"));
}

// A column of quoted strings is a string column and a column of time literals a time column, so that
// a CSV of (episode name, time) pairs can drive EpisodeName and Holds: the race's Q4.
TEST_F(EngineTest, CsvColumnsAreTypedByTheirValues) {
  auto engine =
      engine_with_facts("QueryTime", "query_times.csv",
                        "name,t\n\"ep-1\",15s\n\"ep-1\",40000ms\n\"ep-2\",1s\n\"no-such-episode\",1s\n");
  ASSERT_NE(engine, nullptr);
  EXPECT_THAT(answers(*engine,
                      "RobotAt@e(t, p) :- QueryTime(n, t), EpisodeName(e, n), Holds@e(Loc(Robot, p), t)."
                      "?- RobotAt(t, p)."),
              ElementsAre("ep-1 | 15.000s | Counter",  // the Loc(Robot, Counter) occasion, 10-30 s
                          "ep-1 | 15.000s | Pose(0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0)",
                          "ep-1 | 40.000s | Pose(1.0, 2.0, 0.0, 1.0, 0.0, 0.0, 0.0)",
                          "ep-2 | 1.000s | Pose(9.0, 9.0, 0.0, 1.0, 0.0, 0.0, 0.0)"));
  // The time column takes time arithmetic and comparisons; the string column prints as text.
  EXPECT_THAT(answers(*engine, "?- QueryTime(n, t), t + 5s > 20s."), ElementsAre("- | ep-1 | 40.000s"));
  // A string value meets a string term by its text.
  EXPECT_THAT(answers(*engine, "?- QueryTime(n, _), n = \"ep-2\"."), ElementsAre("- | ep-2"));
}

TEST_F(EngineTest, InlineFactColumnsAreTypedLikeCsvColumns) {
  auto engine = open_engine(path());
  EXPECT_THAT(answers(*engine,
                      "At(\"ep-2\", 1s). At(\"ep-1\", 30s)."
                      "?- At(n, t), EpisodeName(e, n), Holds@e(Loc(Robot, p), t)."),
              ElementsAre("- | ep-1 | 30.000s | ep-1 | Pose(1.0, 2.0, 0.0, 1.0, 0.0, 0.0, 0.0)",
                          "- | ep-2 | 1.000s | ep-2 | Pose(9.0, 9.0, 0.0, 1.0, 0.0, 0.0, 0.0)"));
  // A column mixing atoms and numbers stays a term column.
  EXPECT_THAT(answers(*engine, "W(Cup1, 3). W(Bowl1, Heavy). ?- W(o, w), w = 3."),
              ElementsAre("- | Cup1 | 3"));
}

// A fact, or a rule without trace atoms, in a predicate whose other rules are tied to episodes holds
// in every episode.
TEST_F(EngineTest, FactsOfAnEpisodeTiedPredicateHoldInEveryEpisode) {
  auto engine = open_engine(path());
  EXPECT_THAT(answers(*engine,
                      "Watched(Cup1). Watched(o) :- TaskGoal(t, Achieve(ObjectInHand(o))), "
                      "TaskOutcome(t, Failed). ?- Watched(o)."),
              ElementsAre("ep-1 | Bowl1", "ep-1 | Cup1", "ep-2 | Cup1"));
  EXPECT_THAT(answers(*engine, "Late(e) :- TaskEnd(t, e), e > 50s. Late(e) :- e = 99s. ?- Late(e), e > 90s."),
              ElementsAre("ep-1 | 99.000s", "ep-1 | 100.000s", "ep-2 | 99.000s"));
  // Also in a recursive predicate.
  EXPECT_THAT(answers(*engine, "Reach(Counter). Reach(x) :- Reach(y), Holds(Loc(x, y), 20s). ?- Reach(x)."),
              ElementsAre("ep-1 | Counter", "ep-1 | Robot", "ep-2 | Counter"));
}

// --explain shows the plans of the iteration driver's statements too, not only the final SELECT.
TEST_F(EngineTest, ExplainShowsEveryStatementOfTheIterationDriver) {
  auto engine = open_engine(path());
  const std::string program =
      "Even(Z). Odd(y) :- Even(x), S(x, y). Even(y) :- Odd(x), S(x, y). S(Z, A). S(A, B). S(B, C). "
      "?- Even(x).";
  Result<std::string> plan = engine->explain(program, "<test>", {});
  ASSERT_TRUE(plan.is_ok()) << plan.status().message();
  EXPECT_THAT(*plan, HasSubstr("(each round), statement"));
  EXPECT_THAT(*plan, HasSubstr("INSERT INTO temp.cramq_n_Even_1 ..."));
  EXPECT_THAT(*plan, HasSubstr("EXCEPT"));  // a round's plan: the new rows minus the known ones
  EXPECT_THAT(*plan, HasSubstr("-- query\nSCAN temp.cramq_r_q_Query_1"));
  // A program without the driver: just the query's plan, no headers.
  Result<std::string> simple = engine->explain("?- TopLevel(t).", "<test>", {});
  ASSERT_TRUE(simple.is_ok());
  EXPECT_THAT(*simple, ::testing::Not(HasSubstr("--")));
  EXPECT_THAT(answers(*engine, program), ElementsAre("- | B", "- | Z"));  // Z, A, B, C alternate
}

TEST_F(EngineTest, BadCsvFieldIsReportedWithLineAndColumn) {
  std::string csv = std::string(CRAMQ_BINARY_DIR) + "/test-dbs/bad.csv";
  std::ofstream(csv) << "Cup1,1\nCup2,x y\n";
  EngineOptions options;
  options.facts = {FactsFile{"W", csv}};
  options.load_library = false;
  auto engine = open_engine_at(path(), options);
  ASSERT_FALSE(engine.is_ok());
  EXPECT_THAT(engine.status().message(), HasSubstr("bad.csv:2:8: field `x y`"));
}

TEST_F(EngineTest, DumpAfterEveryPassAndUnknownPass) {
  auto engine = open_engine(path());
  for (const std::string& pass : QueryEngine::pass_names()) {
    auto dump = engine->dump_after(pass, "?- TaskOutcome(t, Failed).", "<q>", RunOptions{});
    ASSERT_TRUE(dump.is_ok()) << pass << ": " << dump.status().message();
    EXPECT_FALSE(dump->empty()) << pass;
  }
  EXPECT_THAT(*engine->dump_after("parse", "?- TaskOutcome(t, Failed).", "<q>", RunOptions{}),
              HasSubstr("?- TaskOutcome(t, Failed)."));
  EXPECT_THAT(*engine->dump_after("check", "?- TaskOutcome(t, Failed).", "<q>", RunOptions{}),
              HasSubstr("$Query/1 episodic (task)"));
  // #13 item 1: the plan pass shows each rule's chosen order and its estimated rows.
  EXPECT_THAT(*engine->dump_after("plan", "?- Task(t), TaskOutcome(t, Failed).", "<q>", RunOptions{}),
              HasSubstr("% order: 2 1   % estimated rows:"));
  auto bad = engine->dump_after("optimize", "?- Task(t).", "<q>", RunOptions{});
  EXPECT_FALSE(bad.is_ok());
  EXPECT_THAT(bad.status().message(), HasSubstr("lex, parse, resolve, check, plan, lower"));
}

TEST_F(EngineTest, ConstantsAreBoundParametersNotSqlText) {
  auto engine = open_engine(path());
  auto sql = engine->compile_sql("?- TaskName(t, Grasp), EpisodeName(e, \"x'); DROP TABLE tasks; --\").",
                                 "<q>", RunOptions{});
  ASSERT_TRUE(sql.is_ok()) << sql.status().message();
  std::string statement = sql->substr(0, sql->find("-- parameters:"));
  EXPECT_THAT(statement, ::testing::Not(HasSubstr("DROP")));
  EXPECT_THAT(statement, ::testing::Not(HasSubstr("Grasp")));
  EXPECT_THAT(answers(*engine, "?- TaskName(t, Grasp), EpisodeName(e, \"x'); DROP TABLE tasks; --\")."),
              ElementsAre());
  EXPECT_THAT(answers(*engine, "?- Task(t)."), ::testing::SizeIs(7));
}

TEST_F(EngineTest, RunawayRecursionStopsAtTheTimeout) {
  std::string program;
  for (int i = 0; i < 3000; ++i)
    program += "E(N" + std::to_string(i) + ", N" + std::to_string(i + 1) + ").\n";
  program += "P(x, y) :- E(x, y). P(x, z) :- P(x, y), P(y, z). ?- P(x, y).";
  EngineOptions options;
  options.timeout_seconds = 0.2;
  auto engine = open_engine(path(), options);
  auto result = engine->run(program, "<q>", RunOptions{});
  ASSERT_FALSE(result.is_ok());
  EXPECT_EQ(result.status().code(), StatusCode::kTimeout);
  EXPECT_THAT(result.status().message(), HasSubstr("timed out after 0.2 s"));
  // The engine is usable afterwards: temp tables were dropped.
  EXPECT_THAT(answers(*engine, "?- TopLevel(t)."), ::testing::SizeIs(2));
}

TEST_F(EngineTest, TheDatabaseIsOpenedReadOnly) {
  auto before = std::filesystem::last_write_time(path());
  auto engine = open_engine(path());
  EXPECT_THAT(
      answers(*engine, "E(A, B). E(B, C). P(x, y) :- E(x, y). P(x, z) :- P(x, y), P(y, z). ?- P(A, y)."),
      ElementsAre("- | B", "- | C"));
  EXPECT_EQ(std::filesystem::last_write_time(path()), before);
}

TEST_F(EngineTest, OpenReportsMissingAndForeignFiles) {
  auto missing = open_engine_at(path() + ".nope", EngineOptions{});
  ASSERT_FALSE(missing.is_ok());
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
  std::string other = std::string(CRAMQ_BINARY_DIR) + "/test-dbs/not-cramq.txt";
  std::ofstream(other) << "hello";
  auto foreign = open_engine_at(other, EngineOptions{});
  ASSERT_FALSE(foreign.is_ok());
  EXPECT_EQ(foreign.status().code(), StatusCode::kInvalidArgument);
}

TEST_F(EngineTest, LimitTruncatesSortedRows) {
  auto engine = open_engine(path());
  RunOptions options;
  options.limit = 2;
  auto r = engine->run("?- TaskStart(t, s).", "<q>", options);
  ASSERT_TRUE(r.is_ok());
  EXPECT_EQ(r->rows.size(), 2u);
  EXPECT_TRUE(r->truncated);
  EXPECT_FALSE(row_order_broken(r->rows));
  EXPECT_EQ(r->columns, (std::vector<std::string>{"episode", "t", "s"}));
  EXPECT_EQ(r->rows[0][1].kind, ValueKind::kTask);
  EXPECT_EQ(r->rows[0][2].kind, ValueKind::kTime);
  // Exactly as many rows as the limit is not truncated.
  auto all = engine->run("?- TaskStart(t, s).", "<q>", RunOptions{});
  ASSERT_TRUE(all.is_ok());
  options.limit = all->rows.size();
  auto exact = engine->run("?- TaskStart(t, s).", "<q>", options);
  ASSERT_TRUE(exact.is_ok());
  EXPECT_FALSE(exact->truncated);
  EXPECT_EQ(exact->rows.size(), all->rows.size());
}

// #13 item 4: a limit stops the statement after the rows it prints. A cross product of every task with
// every task of its episode does far more work to the end than to its first three rows; the limited run
// is also the same on every run (the first rows SQLite produces, sorted).
TEST_F(EngineTest, LimitStopsTheQueryAfterThePrintedRows) {
  auto engine = open_engine(path());
  const std::string q = "?- Task(a), Task(b), Task(c).";
  auto all = engine->run(q, "<q>", RunOptions{});
  ASSERT_TRUE(all.is_ok()) << all.status().message();
  ASSERT_GT(all->rows.size(), 100u);
  RunOptions options;
  options.limit = 3;
  auto limited = engine->run(q, "<q>", options);
  ASSERT_TRUE(limited.is_ok());
  ASSERT_EQ(limited->rows.size(), 3u);
  EXPECT_TRUE(limited->truncated);
  EXPECT_LT(limited->vm_steps * 20, all->vm_steps);
  auto again = engine->run(q, "<q>", options);
  ASSERT_TRUE(again.is_ok());
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t c = 0; c < 4; ++c) EXPECT_EQ(again->rows[i][c].text, limited->rows[i][c].text);
  // Each printed row is an answer of the unlimited run.
  for (const auto& row : limited->rows) {
    bool found = false;
    for (const auto& other : all->rows)
      found = found || (other[1].id == row[1].id && other[2].id == row[2].id && other[3].id == row[3].id);
    EXPECT_TRUE(found);
  }
}

// #13 item 4: a program that never ends reaches the memory ceiling and stops with kResourceExhausted;
// the engine is usable afterwards, and the ceiling does not outlive the run.
TEST_F(EngineTest, AProgramThatNeverEndsStopsAtTheMemoryCeiling) {
  EngineOptions eo;
  eo.memory_limit_bytes = std::int64_t{16} << 20;
  auto engine = open_engine(path(), eo);
  const sqlite3_int64 before = sqlite3_hard_heap_limit64(-1);
  auto r = engine->run("N(0). N(x) :- N(y), x = y + 1. ?- N(x).", "<q>", RunOptions{});
  ASSERT_FALSE(r.is_ok());
  EXPECT_EQ(r.status().code(), StatusCode::kResourceExhausted);
  EXPECT_EQ(r.status().message(),
            "query stopped at the memory ceiling of 16 MiB (raise it with --memory-limit, or print fewer "
            "rows with --limit)");
  EXPECT_EQ(sqlite3_hard_heap_limit64(-1), before);
  auto next = engine->run("?- TaskName(t, Navigate).", "<q>", RunOptions{});
  ASSERT_TRUE(next.is_ok()) << next.status().message();
  EXPECT_EQ(next->rows.size(), 1u);
}

// #13 item 3: with many intervals of one occasion per episode (sqlite_stat1 says so), Holds with the
// term known seeks the one interval that can hold instead of reading every earlier one. The answers
// are those of the join (the database without statistics), at a point, During and Throughout, and
// the work is a fraction of it.
TEST(HoldsSeekTest, ManyIntervalsPerOccasionAreOneSeek) {
  const std::string base = std::string(CRAMQ_BINARY_DIR) + "/test-dbs/holds_seek";
  for (const char* suffix : {"_plain", "_analysed"}) {
    FixtureDb db(fixture_db_path(std::string("holds_seek") + suffix));
    const std::int64_t ep = db.episode("ep-1", 3000 * kSec);
    for (int k = 0; k < 4; ++k) {
      const std::int64_t in_hand = db.compound("ObjectInHand", {db.atom("Cup" + std::to_string(k))});
      // 300 intervals [10 i + k, 10 i + k + 5) s; tasks during [10 i + 3, 10 i + 5) s, every 7th i.
      for (int i = 0; i < 300; ++i) {
        const TimeNs begin = (10 * i + k) * kSec;
        db.occasion(ep, in_hand, begin, begin + 5 * kSec);
      }
    }
    for (int i = 0; i < 300; i += 7)
      db.task(ep, 0, "Look", 0, (10 * i + 3) * kSec, (10 * i + 5) * kSec, "Done");
    if (std::string(suffix) == "_analysed") db.exec("ANALYZE");
  }
  auto plain = open_engine(base + "_plain.db");
  auto analysed = open_engine(base + "_analysed.db");
  for (const char* q : {"?- TaskStart(t, s), Holds(ObjectInHand(o), s).",
                        "?- TaskStart(t, s), TaskEnd(t, e), Holds(ObjectInHand(o), During(s, e)).",
                        "?- TaskStart(t, s), TaskEnd(t, e), Holds(ObjectInHand(o), Throughout(s, e)).",
                        "?- TaskStart(t, s), Holds(ObjectInHand(o), Throughout(s, s)).",
                        "?- TaskEnd(t, e), Holds(ObjectInHand(o), During(e, e))."}) {
    auto joined = plain->run(q, "<q>", RunOptions{});
    auto sought = analysed->run(q, "<q>", RunOptions{});
    ASSERT_TRUE(joined.is_ok()) << joined.status().message();
    ASSERT_TRUE(sought.is_ok()) << sought.status().message();
    ASSERT_GT(joined->rows.size(), 0u) << q;
    ASSERT_EQ(joined->rows.size(), sought->rows.size()) << q;
    for (std::size_t i = 0; i < joined->rows.size(); ++i)
      for (std::size_t c = 0; c < joined->rows[i].size(); ++c)
        EXPECT_EQ(joined->rows[i][c].text, sought->rows[i][c].text) << q;
    EXPECT_LT(sought->vm_steps * 3, joined->vm_steps) << q;
  }
  // A reversed range holds nothing, sought or joined (docs/query-language.md).
  for (const char* q : {"?- TaskStart(t, s), TaskEnd(t, e), Holds(ObjectInHand(o), Throughout(e, s)).",
                        "?- TaskStart(t, s), TaskEnd(t, e), Holds(ObjectInHand(o), During(e, s))."}) {
    for (auto* engine : {plain.get(), analysed.get()}) {
      auto r = engine->run(q, "<q>", RunOptions{});
      ASSERT_TRUE(r.is_ok()) << r.status().message();
      EXPECT_EQ(r->rows.size(), 0u) << q;
    }
  }
  auto sql = analysed->compile_sql("?- TaskStart(t, s), Holds(ObjectInHand(o), s).", "<q>", RunOptions{});
  ASSERT_TRUE(sql.is_ok());
  EXPECT_THAT(*sql, HasSubstr("ORDER BY oc"));
}

}  // namespace
}  // namespace cramq::datalog::testing
