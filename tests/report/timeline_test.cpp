// The SVG of `cramq timeline` checked with xmllint (Debian libxml2-utils): well-formed XML, one bar
// per task with its outcome's colour, failure marks, occasion bars and the robot path.
#include "cramq/report/timeline.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include <gtest/gtest.h>

#include "common/cli_runner.h"
#include "fetch_episodes.h"

namespace cramq::report {
namespace {

using testing::FixtureDb;

class TimelineSvg : public ::testing::Test {
 protected:
  void SetUp() override {
    episode_ = testing::add_fetch_episode(db_, "fetch", testing::FetchVariant::kGraspRecovers);
    for (int i = 0; i <= 2100; ++i)
      db_.pose(episode_, "Robot", i * 10 * kNanosPerMilli, 0.001 * i, 0.0005 * i);
    LoadOptions load;
    load.robot_path = true;
    auto data = load_episode(db_.database(), episode_, load);
    ASSERT_TRUE(data.is_ok()) << data.status().to_string();
    data_ = std::move(*data);
    path_ = (std::filesystem::temp_directory_path() /
             ("cramq-timeline-" + std::to_string(::getpid()) + "-" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".svg"))
                .string();
    std::ofstream(path_) << render_timeline_svg(data_);
  }
  void TearDown() override { std::filesystem::remove(path_); }

  std::string xpath(const std::string& expression) {
    const cramq::testing::ProcessResult run =
        cramq::testing::run_shell("xmllint --xpath \"" + expression + "\" " + path_ + " 2>&1");
    EXPECT_EQ(run.exit_code, 0) << expression << ": " << run.describe();
    std::string result = run.out;
    while (!result.empty() && result.back() == '\n') result.pop_back();
    return result;
  }

  FixtureDb db_;
  std::int64_t episode_ = 0;
  EpisodeData data_;
  std::string path_;
};

TEST_F(TimelineSvg, IsWellFormedXml) {
  const cramq::testing::ProcessResult run = cramq::testing::run_shell("xmllint --noout " + path_ + " 2>&1");
  EXPECT_EQ(run.exit_code, 0) << run.describe();
  EXPECT_EQ(run.out, "");
}

TEST_F(TimelineSvg, HasOneBarPerTaskInItsOutcomeColour) {
  ASSERT_EQ(data_.tasks.size(), 8u);
  EXPECT_EQ(xpath("count(//*[local-name()='rect'][@class='task'])"), "8");
  for (const TaskRow& t : data_.tasks) {
    const std::string id = std::to_string(t.id);
    EXPECT_EQ(xpath("string(//*[@data-task='" + id + "']/@fill)"), outcome_colour(t.outcome)) << t.name;
    EXPECT_EQ(xpath("string(//*[@data-task='" + id + "']/@data-outcome)"), t.outcome) << t.name;
  }
  EXPECT_EQ(xpath("count(//*[@class='task'][@data-outcome='Failed'])"), "1");
}

TEST_F(TimelineSvg, MarksEachFailureWithItsClass) {
  EXPECT_EQ(xpath("count(//*[@class='failure'])"), "1");
  EXPECT_EQ(xpath("string(//*[@class='failure']/@data-class)"), "ManipulationFailed");
}

TEST_F(TimelineSvg, DrawsOccasionIntervalsAndTheDownsampledRobotPath) {
  EXPECT_EQ(xpath("count(//*[local-name()='rect'][@class='occasion'])"),
            std::to_string(data_.occasions.size()));
  EXPECT_EQ(xpath("count(//*[local-name()='polyline'][@class='robot-path'])"), "1");
  ASSERT_EQ(data_.robot_path.size(), 1000u);  // 2101 samples drawn as 1000
}

TEST(TimelineColours, OutcomesHaveDistinctColours) {
  EXPECT_STRNE(outcome_colour("Done"), outcome_colour("Failed"));
  EXPECT_STRNE(outcome_colour("Failed"), outcome_colour("Evaporated"));
  EXPECT_STREQ(outcome_colour(""), outcome_colour("Active"));
}

TEST(TimelineSvgEscaping, TermsWithMarkupCharactersStayWellFormed) {
  FixtureDb db;
  const auto e = db.episode("a<b & \"c\"", 2 * kNanosPerSecond);
  db.task(e, 0, "Main", 0, 0, kOpenEnd, "");
  EpisodeData data = *load_episode(db.database(), e);
  const std::string svg = render_timeline_svg(data);
  EXPECT_NE(svg.find("a&lt;b &amp; &quot;c&quot;"), std::string::npos);
  EXPECT_EQ(svg.find("a<b"), std::string::npos);
}

// #16 item 6: what the HTML page draws for failures, read from the task tree.
TEST(TimelineFailureRoutes, AFailedAttemptFollowedByASuccessfulOneIsRecoveredByThatRetry) {
  FixtureDb db;
  const auto e = testing::add_fetch_episode(db, "fetch", testing::FetchVariant::kGraspRecovers);
  EpisodeData data = *load_episode(db.database(), e);
  const std::vector<FailureRoute> routes = failure_routes(data);
  ASSERT_EQ(routes.size(), 1u);
  const FailureRoute& r = routes[0];
  EXPECT_EQ(r.fate, FailureFate::kRecovered);
  ASSERT_EQ(r.route.size(), 1u);
  EXPECT_EQ(data.tasks[r.route[0]].outcome, "Failed");
  ASSERT_NE(r.retry, kNoTask);
  EXPECT_EQ(data.tasks[r.retry].name, "PickUp");
  EXPECT_EQ(data.tasks[r.retry].outcome, "Done");
  EXPECT_GT(data.tasks[r.retry].t_start, data.tasks[r.route[0]].t_start);
  ASSERT_NE(r.handler, kNoTask);
  EXPECT_EQ(data.tasks[r.handler].name, "Main");
}

TEST(TimelineFailureRoutes, FailuresThatFailTheTopLevelTaskAreFatalWithTheirWayUp) {
  FixtureDb db;
  const auto e = testing::add_fetch_episode(db, "fetch", testing::FetchVariant::kGraspGivesUp);
  EpisodeData data = *load_episode(db.database(), e);
  const std::vector<FailureRoute> routes = failure_routes(data);
  ASSERT_EQ(routes.size(), 3u);
  // The first two grasps are retried, but the last attempt fails too: nothing recovers any of them.
  for (const FailureRoute& r : routes) {
    EXPECT_EQ(r.fate, FailureFate::kFatal);
    ASSERT_EQ(r.route.size(), 2u);
    EXPECT_EQ(data.tasks[r.route[0]].name, "PickUp");
    EXPECT_EQ(data.tasks[r.route[1]].name, "Main");
    EXPECT_EQ(r.retry, kNoTask);
  }
}

TEST(TimelineFailureRoutes, ATaskThatNeverEndedLeavesItsFailureUnresolved) {
  FixtureDb db;
  const auto e = db.episode("crashed", 5 * kNanosPerSecond);
  const auto main = db.task(e, 0, "Main", 0, 0, kOpenEnd, "");
  const auto grasp = db.task(e, main, "PickUp", 0, kNanosPerSecond, 2 * kNanosPerSecond, "Failed");
  db.failure(e, grasp, "ManipulationFailed", 2 * kNanosPerSecond);
  EpisodeData data = *load_episode(db.database(), e);
  const std::vector<FailureRoute> routes = failure_routes(data);
  ASSERT_EQ(routes.size(), 1u);
  EXPECT_EQ(routes[0].fate, FailureFate::kUnresolved);
  EXPECT_EQ(routes[0].route.size(), 2u);
  // The unfinished top-level task starts open, showing the failed grasp.
  const std::vector<bool> open = initially_open(data);
  EXPECT_TRUE(open[0]);
}

TEST(TimelineFolding, SuccessfulBranchesStartFoldedAndFailedOnesOpen) {
  FixtureDb db;
  const auto e = db.episode("fold", 10 * kNanosPerSecond);
  const auto main = db.task(e, 0, "Main", 0, 0, 10 * kNanosPerSecond, "Done");
  const auto good = db.task(e, main, "Navigate", 0, 0, 4 * kNanosPerSecond, "Done");
  db.task(e, good, "MoveBase", 0, 0, 4 * kNanosPerSecond, "Done");
  const auto bad = db.task(e, main, "Grasp", 0, 5 * kNanosPerSecond, 9 * kNanosPerSecond, "Done");
  const auto attempt = db.task(e, bad, "CloseGripper", 0, 5 * kNanosPerSecond, 6 * kNanosPerSecond, "Failed");
  db.failure(e, attempt, "ManipulationFailed", 6 * kNanosPerSecond);
  EpisodeData data = *load_episode(db.database(), e);
  const std::vector<bool> open = initially_open(data);
  std::map<std::string, bool> by_name;
  for (std::size_t i = 0; i < data.tasks.size(); ++i) by_name[data.tasks[i].name] = open[i];
  EXPECT_TRUE(by_name["Main"]);
  EXPECT_FALSE(by_name["Navigate"]);
  EXPECT_TRUE(by_name["Grasp"]);
  // A finding's evidence task opens its branch too.
  std::int64_t move_base = 0;
  for (const TaskRow& t : data.tasks) move_base = t.name == "MoveBase" ? t.id : move_base;
  const std::vector<bool> highlighted = initially_open(data, {move_base});
  for (std::size_t i = 0; i < data.tasks.size(); ++i) {
    if (data.tasks[i].name == "Navigate") {
      EXPECT_TRUE(highlighted[i]);
    }
  }
}

TEST(TimelinePlaces, PlacesAreNamedWhereTheRobotWasWhileItsLocationHeld) {
  FixtureDb db;
  const auto e = db.episode("places", 10 * kNanosPerSecond);
  for (int i = 0; i <= 100; ++i) db.pose(e, "Robot", i * 100 * kNanosPerMilli, i < 50 ? 1.0 : 3.0, 2.0);
  db.occasion(e, db.term("Loc(Robot, Table)"), 0, 4 * kNanosPerSecond);
  db.occasion(e, db.term("Loc(Robot, Counter)"), 6 * kNanosPerSecond);
  LoadOptions load;
  load.robot_path = true;
  EpisodeData data = *load_episode(db.database(), e, load);
  const std::vector<PathPlace> places = path_places(data);
  ASSERT_EQ(places.size(), 2u);
  EXPECT_EQ(places[0].name, "Counter");
  EXPECT_DOUBLE_EQ(places[0].x, 3.0);
  EXPECT_EQ(places[1].name, "Table");
  EXPECT_DOUBLE_EQ(places[1].x, 1.0);
}

}  // namespace
}  // namespace cramq::report

namespace cramq::report {
namespace {

// #15 item 3: a bar's anchor is its task's path, and a finding's link to it is a URL fragment: the `#`
// of a retry's path (and `%`, spaces, quotes) percent-encoded, the rest as written.
TEST(TimelineAnchors, BarsAreAnchoredByPathAndFindingsLinkWithAnEncodedFragment) {
  EpisodeData e;
  e.info.name = "ep";
  e.info.duration = 10 * kNanosPerSecond;
  TaskRow top;
  top.id = 7;
  top.name = "set-table";
  top.t_end = 10 * kNanosPerSecond;
  top.outcome = "Done";
  top.path = "set-table";
  top.children = {1};
  TaskRow retry = top;
  retry.id = 9;
  retry.parent = 7;
  retry.name = "fetch";
  retry.children = {};
  retry.depth = 1;
  retry.path = "set-table/fetch#2 \"50%\"";
  e.tasks = {top, retry};
  e.roots = {0};
  TimelineFinding finding;
  finding.text = "Slow(fetch)";
  finding.tasks = {9};
  const std::vector<TimelineCheck> checks = {TimelineCheck{"Slow", {finding}}};
  const std::string page = render_timeline_html(e, checks);
  EXPECT_NE(page.find("id=\"task:set-table\""), std::string::npos);
  EXPECT_NE(page.find("id=\"task:set-table/fetch#2 &quot;50%&quot;\""), std::string::npos);
  EXPECT_NE(page.find("href=\"#task:set-table/fetch%232%20%2250%25%22\""), std::string::npos)
      << page.substr(0, 400);
}

}  // namespace
}  // namespace cramq::report
