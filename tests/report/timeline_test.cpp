// The SVG of `cramq timeline` checked with xmllint (Debian libxml2-utils): well-formed XML, one bar
// per task with its outcome's colour, failure marks, occasion bars and the robot path.
#include "cramq/report/timeline.h"

#include <cstdio>
#include <filesystem>
#include <fstream>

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
    auto data = load_episode(db_.handle(), episode_, load);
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
  EpisodeData data = *load_episode(db.handle(), e);
  const std::string svg = render_timeline_svg(data);
  EXPECT_NE(svg.find("a&lt;b &amp; &quot;c&quot;"), std::string::npos);
  EXPECT_EQ(svg.find("a<b"), std::string::npos);
}

}  // namespace
}  // namespace cramq::report
