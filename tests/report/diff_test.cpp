#include "cramq/report/diff.h"

#include <algorithm>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "fetch_episodes.h"

namespace cramq::report {
namespace {

using testing::add_fetch_episode;
using testing::FetchVariant;
using testing::FixtureDb;

EpisodeDiff diff_variants(FetchVariant a, FetchVariant b, const DiffOptions& options = {}) {
  FixtureDb db;
  const auto ea = add_fetch_episode(db, "a", a);
  const auto eb = add_fetch_episode(db, "b", b);
  auto da = load_episode(db.database(), ea);
  auto dbb = load_episode(db.database(), eb);
  EXPECT_TRUE(da.is_ok()) << da.status().to_string();
  EXPECT_TRUE(dbb.is_ok()) << dbb.status().to_string();
  return diff_episodes(*da, *dbb, options);
}

// "category subject a->b detail" per difference, for readable failure messages.
std::vector<std::string> lines(const EpisodeDiff& d) {
  std::vector<std::string> out;
  for (const Difference& x : d.differences) {
    out.push_back(std::string(diff_category_name(x.category)) + " " + x.subject + " " + x.a + "->" + x.b +
                  (x.detail.empty() ? "" : " " + x.detail));
  }
  return out;
}

TEST(Diff, IdenticalEpisodesHaveNoDifferences) {
  const EpisodeDiff d = diff_variants(FetchVariant::kClean, FetchVariant::kClean);
  EXPECT_TRUE(d.differences.empty()) << ::testing::PrintToString(lines(d));
}

TEST(Diff, GraspThatFailsAndRecoversIsARetryNotAnAddedTask) {
  const EpisodeDiff d = diff_variants(FetchVariant::kClean, FetchVariant::kGraspRecovers);
  EXPECT_EQ(lines(d),
            (std::vector<std::string>{
                "failures /Main/PickUp[Achieve(ObjectInHand(Cup1))] 0->1 ManipulationFailed new",
                "retries /Main/PickUp[Achieve(ObjectInHand(Cup1))] 1 attempt->2 attempts recovery only "
                "in B: Perceive[Perceive(ObjectVisible(Cup1))]",
            }));
}

TEST(Diff, RecoveryInBothEpisodesIsAligned) {
  const EpisodeDiff d = diff_variants(FetchVariant::kGraspRecovers, FetchVariant::kGraspRecovers);
  EXPECT_TRUE(d.differences.empty()) << ::testing::PrintToString(lines(d));
}

TEST(Diff, GraspThatGivesUpReportsEachConsequenceOnce) {
  const EpisodeDiff d = diff_variants(FetchVariant::kClean, FetchVariant::kGraspGivesUp);
  EXPECT_EQ(lines(d), (std::vector<std::string>{
                          "missing /Main/Navigate[Achieve(Loc(Robot, Counter))] Done->",
                          "missing /Main/Place[Achieve(ObjectPlacedAt(Cup1, Counter))] Done->",
                          "outcome /Main Done->Failed",
                          "outcome /Main/PickUp[Achieve(ObjectInHand(Cup1))] Done->Failed",
                          "failures /Main/PickUp[Achieve(ObjectInHand(Cup1))] 0->3 ManipulationFailed new",
                          "retries /Main/PickUp[Achieve(ObjectInHand(Cup1))] 1 attempt->3 attempts",
                          "goals Achieve(Loc(Robot, Counter)) achieved->not attempted",
                          "goals Achieve(ObjectInHand(Cup1)) achieved->not achieved",
                          "goals Achieve(ObjectPlacedAt(Cup1, Counter)) achieved->not attempted",
                          "duration /Main 21.000s->9.000s -12.000s (-57%)",
                          "occasions Loc(Cup1, Counter) holds->does not hold",
                          "occasions Loc(Robot, Counter) holds->does not hold",
                          "occasions ObjectPlacedAt(Cup1, Counter) holds->does not hold",
                          "occasions Loc(Cup1, Table) does not hold->holds",
                          "occasions Loc(Robot, Table) does not hold->holds",
                      }));
  EXPECT_EQ(d.count(DiffCategory::kOutcome), 2u);
}

TEST(Diff, SameObjectTwiceShowsTheExtraIterationAsAddedTasks) {
  const EpisodeDiff d = diff_variants(FetchVariant::kClean, FetchVariant::kSameObjectTwice);
  EXPECT_EQ(lines(d), (std::vector<std::string>{
                          "added /Main/PickUp[Achieve(ObjectInHand(Cup1))]#2 ->Done",
                          "added /Main/Place[Achieve(ObjectPlacedAt(Cup1, Counter))]#2 ->Done",
                          "duration /Main 21.000s->36.000s +15.000s (+71%)",
                      }));
}

TEST(Diff, ASecondSuccessfulPerceiveIsAnExtraIterationNotARetry) {
  const EpisodeDiff d = diff_variants(FetchVariant::kClean, FetchVariant::kExtraPerceive);
  EXPECT_EQ(lines(d),
            (std::vector<std::string>{"added /Main/Perceive[Perceive(ObjectVisible(Cup1))]#2 ->Done"}));
}

TEST(Diff, SwappingTheEpisodesSwapsAddedAndMissing) {
  const EpisodeDiff d = diff_variants(FetchVariant::kSameObjectTwice, FetchVariant::kClean);
  EXPECT_EQ(d.count(DiffCategory::kMissing), 2u);
  EXPECT_EQ(d.count(DiffCategory::kAdded), 0u);
}

TEST(Diff, DurationThresholdsAreBothRequired) {
  DiffOptions strict;
  strict.duration_ratio = 0.9;  // 15 s on 21 s is 71%: below 90%
  EXPECT_EQ(diff_variants(FetchVariant::kClean, FetchVariant::kSameObjectTwice, strict)
                .count(DiffCategory::kDuration),
            0u);
  DiffOptions absolute;
  absolute.duration_min = 20 * kNanosPerSecond;
  EXPECT_EQ(diff_variants(FetchVariant::kClean, FetchVariant::kSameObjectTwice, absolute)
                .count(DiffCategory::kDuration),
            0u);
  DiffOptions loose;
  loose.duration_ratio = 0.01;
  loose.duration_min = 100 * kNanosPerMilli;
  // With tiny thresholds the 0.2 s shorter PickUp after the extra perceive counts.
  EXPECT_EQ(
      diff_variants(FetchVariant::kClean, FetchVariant::kExtraPerceive, loose).count(DiffCategory::kDuration),
      1u);
}

TEST(Diff, UnendedTaskHasNoDurationAndUnknownOutcome) {
  FixtureDb db;
  const auto ea = db.episode("a", 10 * kNanosPerSecond);
  db.task(ea, 0, "Main", 0, 0, 10 * kNanosPerSecond, "Done");
  const auto eb = db.episode("b", 3 * kNanosPerSecond);
  db.task(eb, 0, "Main", 0, 0, kOpenEnd, "");
  const EpisodeDiff d = diff_episodes(*load_episode(db.database(), ea), *load_episode(db.database(), eb));
  EXPECT_EQ(lines(d), (std::vector<std::string>{"outcome /Main Done->unknown"}));
}

TEST(DiffCategories, ParsesListsAllAndNone) {
  auto list = parse_diff_categories("outcome,failures");
  ASSERT_TRUE(list.is_ok());
  EXPECT_EQ(*list, (std::vector<DiffCategory>{DiffCategory::kOutcome, DiffCategory::kFailures}));
  EXPECT_EQ(parse_diff_categories("all")->size(), kDiffCategoryCount);
  EXPECT_TRUE(parse_diff_categories("none")->empty());
}

TEST(DiffCategories, UnknownCategoryNamesItsPosition) {
  auto list = parse_diff_categories("outcome,bogus");
  ASSERT_FALSE(list.is_ok());
  EXPECT_EQ(list.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(list.status().message().find("'bogus' at character 9"), std::string::npos)
      << list.status().message();
}

TEST(DiffBatch, PairsEpisodesByNameAndListsTheUnpaired) {
  FixtureDb a, b;
  add_fetch_episode(a, "seed1", FetchVariant::kClean);
  add_fetch_episode(a, "seed2", FetchVariant::kClean);
  add_fetch_episode(b, "seed1", FetchVariant::kGraspGivesUp);
  add_fetch_episode(b, "seed3", FetchVariant::kClean);
  auto diff = diff_databases(a.database(), b.database());
  ASSERT_TRUE(diff.is_ok()) << diff.status().to_string();
  ASSERT_EQ(diff->pairs.size(), 1u);
  EXPECT_EQ(diff->pairs[0].a.name, "seed1");
  EXPECT_EQ(diff->pairs[0].count(DiffCategory::kOutcome), 2u);
  ASSERT_EQ(diff->only_in_a.size(), 1u);
  EXPECT_EQ(diff->only_in_a[0].name, "seed2");
  ASSERT_EQ(diff->only_in_b.size(), 1u);
  EXPECT_EQ(diff->only_in_b[0].name, "seed3");
  EXPECT_EQ(diff->count(DiffCategory::kEpisodes), 2u);
  EXPECT_TRUE(has_differences(*diff, {DiffCategory::kEpisodes}));
  EXPECT_FALSE(has_differences(*diff, {DiffCategory::kAdded}));
  EXPECT_FALSE(has_differences(*diff, {}));
}

TEST(DiffBatch, SingleEpisodesArePairedWhateverTheirNames) {
  FixtureDb a, b;
  add_fetch_episode(a, "left", FetchVariant::kClean);
  add_fetch_episode(b, "right", FetchVariant::kClean);
  auto diff = diff_databases(a.database(), b.database());
  ASSERT_TRUE(diff.is_ok());
  EXPECT_EQ(diff->pairs.size(), 1u);
  EXPECT_TRUE(diff->pairs[0].differences.empty());
}

TEST(DiffFormat, JsonListsEveryDifferenceWithCounts) {
  FixtureDb a, b;
  add_fetch_episode(a, "s", FetchVariant::kClean);
  add_fetch_episode(b, "s", FetchVariant::kGraspRecovers);
  auto diff = diff_databases(a.database(), b.database());
  ASSERT_TRUE(diff.is_ok());
  const auto j = nlohmann::json::parse(format_diff_json(*diff));
  ASSERT_EQ(j["pairs"].size(), 1u);
  const auto& p = j["pairs"][0];
  EXPECT_EQ(p["a"]["name"], "s");
  ASSERT_EQ(p["differences"].size(), 2u);
  EXPECT_EQ(p["differences"][0]["category"], "failures");
  EXPECT_EQ(p["differences"][0]["subject"], "/Main/PickUp[Achieve(ObjectInHand(Cup1))]");
  EXPECT_EQ(p["counts"]["retries"], 1);
  EXPECT_EQ(j["counts"]["failures"], 1);
  EXPECT_EQ(j["counts"]["outcome"], 0);
}

TEST(DiffFormat, TextHasOneLinePerDifferenceAndASummary) {
  FixtureDb a, b;
  add_fetch_episode(a, "s", FetchVariant::kClean);
  add_fetch_episode(b, "s", FetchVariant::kSameObjectTwice);
  auto diff = diff_databases(a.database(), b.database());
  ASSERT_TRUE(diff.is_ok());
  const std::string text = format_diff_text(*diff);
  EXPECT_NE(text.find("added     /Main/PickUp[Achieve(ObjectInHand(Cup1))]#2"), std::string::npos) << text;
  EXPECT_NE(text.find("3 differences: 2 added, 1 duration"), std::string::npos) << text;
}

}  // namespace
}  // namespace cramq::report
