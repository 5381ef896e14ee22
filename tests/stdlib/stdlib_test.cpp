// The standard library's rules (lib/*.dl, docs/stdlib.md) on the episodes their comments name: each is
// recorded with `cramq record`, imported with `cramq import`, and the rule's answers are checked against
// what the episode is known to contain (the injected bug, or counts computed with plain SQL).
#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "common/cli_runner.h"
#include "cramq/datalog/engine.h"

namespace cramq {
namespace {

namespace fs = std::filesystem;

fs::path* g_dir = nullptr;

// Runs a shell command that must succeed; its output is kept for the failure message.
void run(const std::string& command) {
  const cramq::testing::ProcessResult result = cramq::testing::run_shell(command);
  ASSERT_EQ(result.exit_code, 0) << command << "\n" << result.describe();
}

std::string cli() {
  return CRAMQ_CLI_PATH;
}
std::string path(const std::string& name) {
  return (*g_dir / name).string();
}

class Stdlib : public ::testing::Test {
 protected:
  // Episodes (episodes.db): set-table-1..6 as recorded by default, set-table-11-same-object-twice
  // (seed 11 with the bug), fetch-cup-1 (its search makes one `achieve` much slower than the others).
  // edited.db: set-table-1 with the perception of Plate1 cut out of the log, and set-table-1 with the
  // pick-up of Plate1 cut out (under another UUID), made with `cramq dump` / `cramq convert`.
  static void SetUpTestSuite() {
    g_dir = new fs::path(fs::temp_directory_path() / ("cramq_stdlib_test_" + std::to_string(::getpid())));
    fs::remove_all(*g_dir);
    fs::create_directories(*g_dir / "logs");
    run(cli() + " record --scenario set-table --seed 1 --episodes 6 -o " + path("logs"));
    run(cli() + " record --scenario set-table --seed 11 --bug same-object-twice -o " +
        path("logs/bug.cramlog"));
    run(cli() + " record --scenario fetch-cup --seed 1 -o " + path("logs/fetch-cup-1.cramlog"));
    run(cli() + " import -d " + path("episodes.db") + " " + path("logs"));
    const std::string dump = cli() + " dump " + path("logs/set-table-1.cramlog");
    run(dump + " | grep -v '\"ObjectPerceived\",\"args\":\\[\"Plate1\"' > " + path("blind.jsonl"));
    run(dump +
        " | grep -v '\"PickUp\",\"args\":\\[\"Plate1\"' | sed '1s/\"uuid\":\"[0-9a-f]/\"uuid\":\"f/' > " +
        path("nopick.jsonl"));
    run(cli() + " convert " + path("blind.jsonl") + " " + path("blind.cramlog"));
    run(cli() + " convert " + path("nopick.jsonl") + " " + path("nopick.cramlog"));
    run(cli() + " import -d " + path("edited.db") + " " + path("blind.cramlog") + " " +
        path("nopick.cramlog"));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*g_dir);
    delete g_dir;
  }

  static std::unique_ptr<datalog::QueryEngine> engine(const std::string& db = "episodes.db") {
    datalog::EngineOptions options;
    options.library_dirs = {std::string(CRAMQ_SOURCE_DIR) + "/lib"};
    auto database = store::Database::open(path(db), store::OpenMode::kReadOnly);
    EXPECT_TRUE(database) << database.status().to_string();
    if (!database) return nullptr;
    auto opened = datalog::QueryEngine::open(std::move(*database), options);
    EXPECT_TRUE(opened) << opened.status().to_string();
    return opened ? std::move(*opened) : nullptr;
  }
  // The rows of `query` as "episode|col1|col2..." strings.
  static std::multiset<std::string> rows(datalog::QueryEngine& e, const std::string& query) {
    std::vector<datalog::Diagnostic> diagnostics;
    auto result = e.run(query, "<test>", {}, &diagnostics);
    EXPECT_TRUE(result) << result.status().to_string();
    std::multiset<std::string> out;
    if (!result) return out;
    for (const auto& row : result->rows) {
      std::string line;
      for (std::size_t i = 0; i < row.size(); ++i) line += (i ? "|" : "") + row[i].text;
      out.insert(line);
    }
    return out;
  }
  static std::size_t count_for(const std::multiset<std::string>& rs, const std::string& episode) {
    std::size_t n = 0;
    for (const auto& r : rs) n += r.rfind(episode + "|", 0) == 0 ? 1 : 0;
    return n;
  }
  static long long sql(const std::string& query, const std::string& db = "episodes.db") {
    sqlite3* handle = nullptr;
    sqlite3_open_v2(path(db).c_str(), &handle, SQLITE_OPEN_READONLY, nullptr);
    sqlite3_stmt* stmt = nullptr;
    long long n = -1;
    if (sqlite3_prepare_v2(handle, query.c_str(), -1, &stmt, nullptr) == SQLITE_OK &&
        sqlite3_step(stmt) == SQLITE_ROW) {
      n = sqlite3_column_int64(stmt, 0);
    } else {
      ADD_FAILURE() << sqlite3_errmsg(handle) << "\n" << query;
    }
    sqlite3_finalize(stmt);
    sqlite3_close(handle);
    return n;
  }
};

TEST_F(Stdlib, LibraryLoadsAndMarksErrorChecksByName) {
  auto e = engine();
  ASSERT_TRUE(e);
  auto predicates = e->predicates();
  ASSERT_TRUE(predicates);
  std::set<std::string> errors, helpers;
  for (const auto& p : *predicates) {
    if (p.builtin) continue;
    EXPECT_FALSE(p.doc.empty()) << p.name << " has no documentation comment";
    (p.name.ends_with("Error") ? errors : helpers).insert(p.name);
  }
  for (const char* name : {"UnachievedGoalError", "ObjectManipulatedTwiceError", "GoalUndoneError",
                           "GraspWithoutPerceptionError"}) {
    EXPECT_TRUE(errors.count(name)) << name;
  }
  for (const char* name : {"NavigatedToGrasp", "Why", "RecoveredFailure", "FailureRoute",
                           "PerceivedNotGrasped", "SlowTask", "FailureRaised"}) {
    EXPECT_TRUE(helpers.count(name)) << name;
  }
}

TEST_F(Stdlib, UnachievedGoalErrorFiresOnTheSameObjectTwiceBugOnly) {
  auto e = engine();
  ASSERT_TRUE(e);
  auto found = rows(*e, "UnachievedGoalError(o).");
  ASSERT_EQ(count_for(found, "set-table-11-same-object-twice"), 1u) << ::testing::PrintToString(found);
  EXPECT_NE(found.begin()->find("Achieve(ObjectPlacedAt(Cup"), std::string::npos) << *found.begin();
  EXPECT_NE(found.begin()->find(", Table))"), std::string::npos) << *found.begin();
  for (int seed = 1; seed <= 6; ++seed) EXPECT_EQ(count_for(found, "set-table-" + std::to_string(seed)), 0u);
}

TEST_F(Stdlib, ObjectManipulatedTwiceErrorNamesTheCupOfTheBug) {
  auto e = engine();
  ASSERT_TRUE(e);
  auto found = rows(*e, "ObjectManipulatedTwiceError(obj, first, second).");
  ASSERT_EQ(count_for(found, "set-table-11-same-object-twice"), 1u) << ::testing::PrintToString(found);
  // The bug's episode only: nothing in the correct episodes.
  EXPECT_EQ(found.size(), 1u) << ::testing::PrintToString(found);
  EXPECT_EQ(found.begin()->rfind("set-table-11-same-object-twice|Cup", 0), 0u) << *found.begin();
}

TEST_F(Stdlib, GoalUndoneErrorFindsThePlacementTheBugUndid) {
  auto e = engine();
  ASSERT_TRUE(e);
  auto found = rows(*e, "GoalUndoneError(task, s).");
  ASSERT_EQ(count_for(found, "set-table-11-same-object-twice"), 1u) << ::testing::PrintToString(found);
  bool placement = false;
  for (const auto& r : found) placement |= r.find("ObjectPlacedAt(Cup") != std::string::npos;
  EXPECT_TRUE(placement) << ::testing::PrintToString(found);
  for (int seed = 1; seed <= 6; ++seed) EXPECT_EQ(count_for(found, "set-table-" + std::to_string(seed)), 0u);
}

TEST_F(Stdlib, GraspWithoutPerceptionErrorFiresWhenThePerceptionIsMissing) {
  auto edited = engine("edited.db");
  ASSERT_TRUE(edited);
  auto found = rows(*edited, "GraspWithoutPerceptionError(obj, t).");
  ASSERT_EQ(found.size(), 1u) << ::testing::PrintToString(found);
  EXPECT_NE(found.begin()->find("|Plate1|"), std::string::npos) << *found.begin();
  auto normal = engine();
  ASSERT_TRUE(normal);
  EXPECT_TRUE(rows(*normal, "GraspWithoutPerceptionError(obj, t).").empty());
}

TEST_F(Stdlib, RecoveredFailuresAreTheFailuresBelowATaskThatEndedDone) {
  const long long expected =
      sql("SELECT count(*) FROM failures f WHERE EXISTS (SELECT 1 FROM task_closure c JOIN tasks a ON a.task "
          "= c.ancestor "
          "JOIN terms o ON o.term = a.outcome WHERE c.descendant = f.task AND o.text = 'Done')");
  ASSERT_GT(expected, 0) << "the recorded episodes should contain recovered failures";
  auto e = engine();
  ASSERT_TRUE(e);
  // One row per failure: the nearest enclosing Done task.
  EXPECT_EQ(static_cast<long long>(rows(*e, "RecoveredFailure(e, cls, task).").size()), expected);
}

TEST_F(Stdlib, FailureRouteClimbsToTheTopLevelTask) {
  const long long failures = sql("SELECT count(*) FROM failures");
  const long long route_rows =
      sql("SELECT count(*) + (SELECT count(*) FROM failures) FROM failures f JOIN task_closure c ON "
          "c.descendant = f.task");
  ASSERT_GT(failures, 0);
  auto e = engine();
  ASSERT_TRUE(e);
  auto route = rows(*e, "FailureRouteTask(e, task, name).");
  EXPECT_EQ(static_cast<long long>(route.size()), route_rows);
  std::size_t top = 0;
  for (const auto& r : route) top += r.ends_with("|'set-table'") || r.ends_with("|'fetch-cup'") ? 1 : 0;
  EXPECT_EQ(static_cast<long long>(top), failures) << "every route ends at the top-level set-table task";
  EXPECT_EQ(static_cast<long long>(rows(*e, "FailureRaised(e, cls, task).").size()), failures);
}

TEST_F(Stdlib, PerceivedNotGraspedFindsTheObjectWhosePickUpIsMissing) {
  auto edited = engine("edited.db");
  ASSERT_TRUE(edited);
  auto found = rows(*edited, "PerceivedNotGrasped(obj).");
  ASSERT_EQ(found.size(), 1u) << ::testing::PrintToString(found);
  EXPECT_TRUE(found.begin()->ends_with("|Plate1")) << *found.begin();
}

TEST_F(Stdlib, PerceivedNotGraspedMatchesTheEventStream) {
  const long long expected = sql(
      "SELECT count(*) FROM (SELECT DISTINCT e.episode, a.arg FROM events e JOIN terms t ON t.term = e.term "
      "JOIN term_args a ON a.term = t.term AND a.pos = 0 WHERE t.functor = 'ObjectPerceived' AND NOT EXISTS ("
      "SELECT 1 FROM events p JOIN terms pt ON pt.term = p.term JOIN term_args pa ON pa.term = pt.term AND "
      "pa.pos = 0 "
      "WHERE p.episode = e.episode AND pt.functor = 'PickUp' AND pa.arg = a.arg))");
  auto e = engine();
  ASSERT_TRUE(e);
  EXPECT_EQ(static_cast<long long>(rows(*e, "PerceivedNotGrasped(obj).").size()), expected);
}

TEST_F(Stdlib, SlowTaskIsMoreThanThreeTimesTheMedianOfItsName) {
  // The median per name in SQL: the middle row by duration, or the mean of the two middle rows.
  const long long expected =
      sql("WITH d AS (SELECT task, name, t_end - t_start AS d FROM tasks WHERE t_end IS NOT NULL), "
          "r AS (SELECT name, d, row_number() OVER (PARTITION BY name ORDER BY d) AS i, "
          "             count(*) OVER (PARTITION BY name) AS n FROM d), "
          "m AS (SELECT name, avg(d) AS median FROM r WHERE i IN ((n + 1) / 2, (n + 2) / 2) GROUP BY name) "
          "SELECT count(*) FROM d JOIN m USING (name) WHERE d.d > 3 * m.median");
  ASSERT_GT(expected, 0) << "fetch-cup-1 has a slow achieve";
  auto e = engine();
  ASSERT_TRUE(e);
  EXPECT_EQ(static_cast<long long>(rows(*e, "SlowTask(task, name, d, median).").size()), expected);
}

TEST_F(Stdlib, NavigatedToGraspAgreesWithHandWrittenSql) {
  std::ifstream in(std::string(CRAMQ_SOURCE_DIR) + "/bench/race/sql/q1.sql");
  std::string q1((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!q1.empty() && (q1.back() == '\n' || q1.back() == ';')) q1.pop_back();
  const long long expected = sql("SELECT count(*) FROM (" + q1 + ")");
  ASSERT_GT(expected, 0);
  auto e = engine();
  ASSERT_TRUE(e);
  EXPECT_EQ(static_cast<long long>(rows(*e, "NavigatedToGrasp(nav, obj).").size()), expected);
}

TEST_F(Stdlib, WhyListsEverySupertaskWithItsGoal) {
  const long long expected =
      sql("SELECT count(*) FROM task_closure c JOIN tasks a ON a.task = c.ancestor WHERE a.goal IS NOT NULL");
  auto e = engine();
  ASSERT_TRUE(e);
  EXPECT_EQ(static_cast<long long>(rows(*e, "Why(task, super, goal).").size()), expected);
  // Why did the robot navigate? For each navigation of NavigatedToGrasp: to get the object in hand.
  const auto navs = rows(*e, "NavigatedToGrasp(nav, obj).");
  const auto why = rows(*e, "NavigatedToGrasp(nav, obj), Why(nav, super, Achieve(ObjectInHand(obj))).");
  EXPECT_EQ(why.size(), navs.size());
}

}  // namespace
}  // namespace cramq
