#include "cramq/report/episode.h"

#include <gtest/gtest.h>

#include "fetch_episodes.h"

namespace cramq::report {
namespace {

using testing::FixtureDb;

TEST(Episode, LoadsTheTaskTreeInStartOrderWithDepthsAndFailures) {
  FixtureDb db;
  const auto e = testing::add_fetch_episode(db, "fetch", testing::FetchVariant::kGraspRecovers);
  auto data = load_episode(db.database(), e);
  ASSERT_TRUE(data.is_ok()) << data.status().to_string();
  ASSERT_EQ(data->roots.size(), 1u);
  const TaskRow& main = data->tasks[data->roots[0]];
  EXPECT_EQ(main.name, "Main");
  EXPECT_EQ(main.goal, "");
  ASSERT_EQ(main.children.size(), 7u);  // the failed attempt and the re-perceive are siblings
  const TaskRow& first_pickup = data->tasks[main.children[2]];
  EXPECT_EQ(first_pickup.goal, "Achieve(ObjectInHand(Cup1))");
  EXPECT_EQ(first_pickup.outcome, "Failed");
  EXPECT_EQ(first_pickup.depth, 1);
  ASSERT_EQ(first_pickup.failures.size(), 1u);
  EXPECT_EQ(data->failures[first_pickup.failures[0]].failure_class, "ManipulationFailed");
}

TEST(Episode, OccasionsAtEndAreThoseStillHolding) {
  FixtureDb db;
  const auto e = testing::add_fetch_episode(db, "fetch", testing::FetchVariant::kClean);
  auto data = load_episode(db.database(), e);
  ASSERT_TRUE(data.is_ok());
  EXPECT_EQ(data->occasions_at_end(), (std::vector<std::string>{"Loc(Cup1, Counter)", "Loc(Robot, Counter)",
                                                                "ObjectPlacedAt(Cup1, Counter)"}));
}

TEST(Episode, RobotPathIsDownsampledKeepingFirstAndLast) {
  FixtureDb db;
  const auto e = db.episode("poses", 10 * kNanosPerSecond);
  for (int i = 0; i < 1000; ++i) db.pose(e, "Robot", i * 10 * kNanosPerMilli, i * 0.01, 0.5);
  db.pose(e, "Cup1", 0, 9, 9);
  LoadOptions options;
  options.robot_path = true;
  options.max_path_points = 100;
  auto data = load_episode(db.database(), e, options);
  ASSERT_TRUE(data.is_ok());
  ASSERT_EQ(data->robot_path.size(), 100u);
  EXPECT_EQ(data->robot_path.front().t, 0);
  EXPECT_DOUBLE_EQ(data->robot_path.back().x, 9.99);
  for (const PathPoint& p : data->robot_path) EXPECT_DOUBLE_EQ(p.y, 0.5);  // never the Cup1 frame
}

TEST(Episode, FindsEpisodesByUuidPrefixAndName) {
  FixtureDb db;
  db.episode("alpha", 1, "11111111-2222-4333-8444-555555555555");
  db.episode("beta", 1, "aaaaaaaa-2222-4333-8444-555555555555");
  db.episode("beta", 1, "bbbbbbbb-2222-4333-8444-555555555555");
  EXPECT_EQ(find_episode(db.database(), "alpha")->uuid, "11111111-2222-4333-8444-555555555555");
  EXPECT_EQ(find_episode(db.database(), "aaaa")->name, "beta");
  EXPECT_EQ(find_episode(db.database(), "bbbbbbbb-2222-4333-8444-555555555555")->uuid.front(), 'b');
  auto ambiguous = find_episode(db.database(), "beta");
  ASSERT_FALSE(ambiguous.is_ok());
  EXPECT_EQ(ambiguous.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(ambiguous.status().message().find("aaaaaaaa-"), std::string::npos);
  EXPECT_EQ(find_episode(db.database(), "gamma").status().code(), StatusCode::kNotFound);
}

// store::Database::open refuses a file without cramq's tables; a connection without them handed in
// by its owner is a caller's mistake, reported as an error (not a crash).
TEST(Episode, ListingOnAConnectionWithoutTheSchemaIsAnError) {
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(":memory:", &raw), SQLITE_OK);
  {
    auto db = store::Database::borrow(raw, ":memory:");
    auto list = list_episodes(*db);
    EXPECT_EQ(list.status().code(), StatusCode::kInternal);
  }
  sqlite3_close(raw);
}

}  // namespace
}  // namespace cramq::report
