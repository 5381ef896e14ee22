// One timeline across episodes (#20 item 5): wall-clock literals in ISO 8601, WallClock(t, w) both
// ways, RunningAt(w), EpisodeStart/EpisodeEnd, their values printed as ISO 8601, and --facts columns
// of wall-clock times. On episodes recorded by `cramq record`, whose wall-clock start is
// 2026-01-01T00:00:00Z plus the seed in seconds: set-table-1 from 00:00:01Z to 00:01:43.8Z,
// set-table-2 from 00:00:02Z to 00:01:54.5Z, set-table-100 from 00:01:40Z; through the engine's API and
// through the CLI.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "common/cli_runner.h"
#include "common/temp_dir.h"
#include "cramq/datalog/engine.h"
#include "cramq/store/database.h"

namespace cramq::testing {
namespace {

using datalog::QueryEngine;
using datalog::ValueKind;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

class WallClockTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("cramq-wall-clock");
    const std::string logs = dir_->file("logs");
    ProcessResult r = run_cramq({"record", "--scenario", "set-table", "--seed", "1", "--episodes", "2",
                                 "--pose-rate", "10", "-o", logs});
    ASSERT_EQ(r.exit_code, 0) << r.describe();
    r = run_cramq({"record", "--scenario", "set-table", "--seed", "100", "--pose-rate", "10", "-o",
                   logs + "/set-table-100.cramlog"});
    ASSERT_EQ(r.exit_code, 0) << r.describe();
    r = run_cramq({"import", logs, "-d", db()});
    ASSERT_EQ(r.exit_code, 0) << r.describe();
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string db() { return dir_->file("episodes.db"); }

  void SetUp() override {
    auto database = store::Database::open(db(), store::OpenMode::kReadOnly);
    ASSERT_TRUE(database.is_ok()) << database.status().message();
    datalog::EngineOptions options;
    options.load_library = false;
    auto e = QueryEngine::open(std::move(*database), options);
    ASSERT_TRUE(e.is_ok()) << e.status().message();
    engine_ = std::move(*e);
  }

  datalog::QueryResult run(const std::string& program) {
    auto result = engine_->run(program, "<test>", datalog::RunOptions{});
    EXPECT_TRUE(result.is_ok()) << program << "\n" << result.status().message();
    return result ? std::move(*result) : datalog::QueryResult{};
  }
  // Each answer as "v1 | v2 | ..." (the episode first).
  std::vector<std::string> rows(const std::string& program) {
    std::vector<std::string> out;
    for (const auto& row : run(program).rows) {
      std::string line;
      for (const auto& v : row) line += (line.empty() ? "" : " | ") + v.text;
      out.push_back(line);
    }
    return out;
  }
  // The codes of the errors the program is refused with.
  std::vector<std::string> error_codes(const std::string& program) {
    std::vector<datalog::Diagnostic> diagnostics;
    auto result = engine_->run(program, "<test>", datalog::RunOptions{}, &diagnostics);
    EXPECT_FALSE(result.is_ok()) << program;
    std::vector<std::string> codes;
    for (const auto& d : diagnostics)
      if (d.severity == datalog::Diagnostic::Severity::kError) codes.push_back(d.code);
    return codes;
  }

  static TempDir* dir_;
  std::unique_ptr<QueryEngine> engine_;
};

TempDir* WallClockTest::dir_ = nullptr;

TEST_F(WallClockTest, WallClockMapsATimeToTheWallClockAndBack) {
  EXPECT_THAT(rows("?- EpisodeName(e, \"set-table-2\"), WallClock@e(30s, w)."),
              ElementsAre("- | set-table-2 | 2026-01-01T00:00:32Z"));
  EXPECT_THAT(rows("?- EpisodeName(e, \"set-table-2\"), WallClock@e(t, 2026-01-01T00:00:32.25Z)."),
              ElementsAre("- | set-table-2 | 30.250s"));
  // An offset is the same instant: 01:00:32.25 at +01:00 is 00:00:32.25 UTC.
  EXPECT_THAT(rows("?- EpisodeName(e, \"set-table-2\"), WallClock@e(t, 2026-01-01T01:00:32.25+01:00)."),
              ElementsAre("- | set-table-2 | 30.250s"));
  // With the rule's own episode: each top-level task started at its episode's wall-clock start.
  EXPECT_THAT(rows("?- TopLevel(task), TaskStart(task, s), WallClock(s, w)."),
              ElementsAre("set-table-1 | set-table | 0.000s | 2026-01-01T00:00:01Z",
                          "set-table-100 | set-table | 0.000s | 2026-01-01T00:01:40Z",
                          "set-table-2 | set-table | 0.000s | 2026-01-01T00:00:02Z"));
  // Both bound: a check, either way round.
  EXPECT_THAT(rows("?- TopLevel(task), TaskStart(task, s), WallClock(s, 2026-01-01T00:00:02Z)."),
              ElementsAre("set-table-2 | set-table | 0.000s"));
}

TEST_F(WallClockTest, WallClockValuesAreWallClockTimesAndPrintAsIso) {
  datalog::QueryResult r =
      run("?- TopLevel(task), TaskEnd(task, u), WallClock(u, w), d = w - 2026-01-01T00:00:00Z.");
  ASSERT_EQ(r.rows.size(), 3u);
  for (const auto& row : r.rows) {
    EXPECT_EQ(row[3].kind, ValueKind::kWallTime);
    EXPECT_EQ(row[3].text.size() > 20 && row[3].text.back() == 'Z', true) << row[3].text;
    EXPECT_EQ(row[4].kind, ValueKind::kTime);  // two wall-clock times differ by a time
    // ns since the epoch in the value: 2026-01-01T00:00:00Z is 1767225600 s.
    EXPECT_EQ(row[3].id - 1'767'225'600'000'000'000, row[4].id);
  }
}

TEST_F(WallClockTest, RunningAtFindsTheEpisodesRunningAtAWallClockTime) {
  EXPECT_THAT(rows("?- RunningAt(2026-01-01T00:00:30Z)."), ElementsAre("set-table-1", "set-table-2"));
  EXPECT_THAT(rows("?- RunningAt@e(2026-01-01T00:02:00Z), EpisodeName(e, n)."),
              ElementsAre("- | set-table-100 | set-table-100"));
  // Both ends belong to the episode: it runs from its start to its last event.
  EXPECT_THAT(rows("?- RunningAt(2026-01-01T00:00:01Z)."), ElementsAre("set-table-1"));
  EXPECT_THAT(rows("?- EpisodeName(e, \"set-table-1\"), EpisodeEnd(e, u), RunningAt@e(u)."),
              ElementsAre("- | set-table-1 | 2026-01-01T00:01:43.824674254Z"));
  EXPECT_THAT(rows("?- EpisodeName(e, \"set-table-1\"), EpisodeEnd(e, u), v = u + 1ns, RunningAt@e(v)."),
              IsEmpty());
  EXPECT_THAT(rows("?- RunningAt(2025-12-31T23:59:59Z)."), IsEmpty());
  // Negated: the episodes not running then.
  EXPECT_THAT(rows("?- Episode(e), not RunningAt@e(2026-01-01T00:00:30Z), EpisodeName(e, n)."),
              ElementsAre("- | set-table-100 | set-table-100"));
}

TEST_F(WallClockTest, EpisodeStartAndEndAreItsWallClockSpan) {
  EXPECT_THAT(
      rows("?- EpisodeStart(e, w), w < 2026-01-01T00:01:00Z."),
      ElementsAre("- | set-table-1 | 2026-01-01T00:00:01Z", "- | set-table-2 | 2026-01-01T00:00:02Z"));
  // The span is the episode's last event: no task ends after it.
  EXPECT_THAT(rows("?- EpisodeEnd(e, u), TaskEnd@e(task, t), WallClock@e(t, w), w > u."), IsEmpty());
  EXPECT_THAT(
      rows("?- EpisodeStart(e, w), EpisodeEnd(e, u), d = u - w, WallClock@e(d, u), d > 100s."),
      ElementsAre("- | set-table-1 | 2026-01-01T00:00:01Z | 2026-01-01T00:01:43.824674254Z | 102.825s",
                  "- | set-table-100 | 2026-01-01T00:01:40Z | 2026-01-01T00:03:20.529927337Z | 100.530s",
                  "- | set-table-2 | 2026-01-01T00:00:02Z | 2026-01-01T00:01:54.514034323Z | 112.514s"));
}

// The question of the issue: which tasks were running at a wall-clock time, in any episode.
TEST_F(WallClockTest, TasksRunningAtAWallClockTimeInAnyEpisode) {
  const std::string holds =
      "?- w = 2026-01-01T00:00:30Z, RunningAt(w), WallClock(t, w), Holds(TaskStatus(task, Active), t).";
  const std::string spans =
      "?- w = 2026-01-01T00:00:30Z, RunningAt(w), WallClock(t, w), TaskStart(task, s), TaskEnd(task, u), "
      "s <= t, t < u.";
  std::vector<std::string> active, started;
  for (const auto& row : run(holds).rows) active.push_back(row[0].text + " " + row[3].text);
  for (const auto& row : run(spans).rows) started.push_back(row[0].text + " " + row[3].text);
  EXPECT_EQ(active, started);
  EXPECT_THAT(active, ::testing::Contains("set-table-1 set-table"));
  EXPECT_THAT(active, ::testing::Contains("set-table-2 set-table"));
  for (const std::string& a : active) EXPECT_EQ(a.find("set-table-100"), std::string::npos) << a;
  // The times are each episode's own: 29 s into set-table-1, 28 s into set-table-2.
  EXPECT_THAT(rows("?- w = 2026-01-01T00:00:30Z, RunningAt(w), WallClock(t, w), TopLevel(task), "
                   "Holds(TaskStatus(task, Active), t)."),
              ElementsAre("set-table-1 | 2026-01-01T00:00:30Z | 29.000s | set-table",
                          "set-table-2 | 2026-01-01T00:00:30Z | 28.000s | set-table"));
}

TEST_F(WallClockTest, MixingTimesAndWallClockTimesIsATypeError) {
  EXPECT_THAT(error_codes("?- TaskStart(x, s), s > 2026-01-01T00:00:30Z."), ElementsAre("E051"));
  EXPECT_THAT(error_codes("?- TaskStart(x, 2026-01-01T00:00:30Z)."), ElementsAre("E050"));
  EXPECT_THAT(error_codes("?- RunningAt(30s)."), ElementsAre("E050"));
  EXPECT_THAT(error_codes("?- TaskStart(x, s), WallClock(s, w), w > 100."), ElementsAre("E054"));
  EXPECT_THAT(error_codes("?- TaskStart(x, s), WallClock(s, w), v = w + w."), ElementsAre("E051"));
  EXPECT_THAT(error_codes("?- TaskStart(x, s), WallClock(s, w), v = s - w."), ElementsAre("E051"));
  EXPECT_THAT(error_codes("?- WallClock(t, w)."), ElementsAre("E040"));
  EXPECT_THAT(error_codes("?- WallClock(_, w)."), ElementsAre("E040"));
  EXPECT_THAT(error_codes("?- RunningAt(w)."), ElementsAre("E040"));
}

TEST_F(WallClockTest, MalformedLiteralsAreReportedAtTheirField) {
  ProcessResult r = run_cramq({"query", db(), "-e", "?- RunningAt(2026-02-30T14:03:07Z)."});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_THAT(r.err, HasSubstr("<query>:1:22: error[E002]: bad wall-clock time `2026-02-30T14:03:07Z`: "
                               "2026-02-30 is not a date (that month has 28 days)\n"
                               "  ?- RunningAt(2026-02-30T14:03:07Z).\n"
                               "                       ^~\n"));
  r = run_cramq({"query", db(), "-e", "?- RunningAt(2026-12-17T14:03:07)."});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_THAT(
      r.err,
      HasSubstr("`2026-12-17T14:03:07`: no time zone: end it with `Z` (UTC) or an offset such as `+01:00`"));
  EXPECT_THAT(r.err, ::testing::Not(HasSubstr("E010")));  // one error, not a cascade
}

TEST_F(WallClockTest, CliPrintsWallClockTimesAsIsoInEveryFormat) {
  const std::string q = "?- EpisodeName(e, \"set-table-2\"), WallClock@e(30.25s, w).";
  ProcessResult r = run_cramq({"query", db(), "--format", "csv", "-e", q});
  EXPECT_EQ(r.exit_code, 0) << r.describe();
  EXPECT_EQ(r.out, "episode,e,w\n-,set-table-2,2026-01-01T00:00:32.25Z\n");
  r = run_cramq({"query", db(), "--format", "jsonl", "-e", q});
  EXPECT_EQ(r.out, "{\"episode\":\"-\",\"e\":\"set-table-2\",\"w\":\"2026-01-01T00:00:32.25Z\"}\n");
  r = run_cramq({"query", db(), "-e", q});
  EXPECT_THAT(r.out, HasSubstr("-        set-table-2  2026-01-01T00:00:32.25Z"));
}

TEST_F(WallClockTest, FactsCsvColumnsOfIsoLiteralsAreWallClockTimes) {
  TempDir dir("cramq-wall-facts");
  const std::string csv = dir.file("at.csv");
  std::ofstream(csv)
      << "name,at\n\"set-table-1\",2026-01-01T00:00:31Z\n\"set-table-2\",2026-01-01T01:00:32+01:00\n";
  ProcessResult r = run_cramq({"query", db(), "--no-lib", "--format", "csv", "--facts", "At=" + csv, "-e",
                               "?- At(name, w), EpisodeName(e, name), WallClock@e(t, w), TopLevel@e(task), "
                               "Holds@e(TaskStatus(task, Active), t)."});
  EXPECT_EQ(r.exit_code, 0) << r.describe();
  EXPECT_EQ(r.out,
            "episode,name,w,e,t,task\n"
            "-,set-table-1,2026-01-01T00:00:31Z,set-table-1,30000000000,set-table\n"
            "-,set-table-2,2026-01-01T00:00:32Z,set-table-2,30000000000,set-table\n");
  // A malformed one: the file, the line and the column of what is wrong.
  std::ofstream(csv) << "\"set-table-1\",2026-01-01T00:00:31Z\n\"set-table-2\", 2026-13-01T00:00:32Z\n";
  r = run_cramq({"query", db(), "--no-lib", "--facts", "At=" + csv, "-e", "?- At(n, w)."});
  EXPECT_EQ(r.exit_code, 2) << r.describe();
  EXPECT_THAT(r.err, HasSubstr("at.csv:2:21: field `2026-13-01T00:00:32Z`: bad wall-clock time "
                               "`2026-13-01T00:00:32Z`: month 13 does not exist"));
}

}  // namespace
}  // namespace cramq::testing
