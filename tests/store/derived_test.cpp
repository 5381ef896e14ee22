// The in-memory derivations of the importer (src/store/derived.h), on their own.
#include "derived.h"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>
#include <string>
#include <tuple>

namespace cramq::store {
namespace {

std::vector<std::tuple<std::int64_t, TimeNs, TimeNs>> flat(const std::vector<Interval>& intervals) {
  std::vector<std::tuple<std::int64_t, TimeNs, TimeNs>> out;
  for (const Interval& i : intervals) out.emplace_back(i.value, i.begin, i.end);
  return out;
}

TEST(ValueIntervals, EachChangeHoldsUntilTheNextAndTheLastStaysOpen) {
  auto got = flat(value_intervals({{10, 1}, {20, 2}, {35, 3}}));
  std::vector<std::tuple<std::int64_t, TimeNs, TimeNs>> want = {{1, 10, 20}, {2, 20, 35}, {3, 35, kOpenEnd}};
  EXPECT_EQ(got, want);
}

TEST(ValueIntervals, OutOfOrderChangesAreOrderedByTime) {
  auto got = flat(value_intervals({{35, 3}, {10, 1}, {20, 2}}));
  std::vector<std::tuple<std::int64_t, TimeNs, TimeNs>> want = {{1, 10, 20}, {2, 20, 35}, {3, 35, kOpenEnd}};
  EXPECT_EQ(got, want);
}

TEST(ValueIntervals, SameInstantLastInFileOrderWins) {
  auto got = flat(value_intervals({{10, 1}, {10, 2}, {20, 3}}));
  std::vector<std::tuple<std::int64_t, TimeNs, TimeNs>> want = {{2, 10, 20}, {3, 20, kOpenEnd}};
  EXPECT_EQ(got, want);
}

TEST(ValueIntervals, RepeatedValueIsMergedIntoOneInterval) {
  auto got = flat(value_intervals({{10, 1}, {20, 1}, {30, 2}}));
  std::vector<std::tuple<std::int64_t, TimeNs, TimeNs>> want = {{1, 10, 30}, {2, 30, kOpenEnd}};
  EXPECT_EQ(got, want);
}

TEST(EdgeIntervals, BeginEndPairsBecomeIntervalsAndUnendedStaysOpen) {
  EdgeIntervals r = edge_intervals({{5, true}, {9, false}, {12, true}});
  std::vector<std::tuple<std::int64_t, TimeNs, TimeNs>> want = {{0, 5, 9}, {0, 12, kOpenEnd}};
  EXPECT_EQ(flat(r.intervals), want);
  EXPECT_EQ(r.ends_without_begin, 0u);
}

TEST(EdgeIntervals, EndWithoutBeginIsCountedAndIgnored) {
  EdgeIntervals r = edge_intervals({{3, false}, {5, true}, {9, false}, {10, false}});
  std::vector<std::tuple<std::int64_t, TimeNs, TimeNs>> want = {{0, 5, 9}};
  EXPECT_EQ(flat(r.intervals), want);
  EXPECT_EQ(r.ends_without_begin, 2u);
}

TEST(EdgeIntervals, RepeatedBeginKeepsTheFirstAndIsCounted) {
  EdgeIntervals r = edge_intervals({{5, true}, {7, true}, {9, false}});
  std::vector<std::tuple<std::int64_t, TimeNs, TimeNs>> want = {{0, 5, 9}};
  EXPECT_EQ(flat(r.intervals), want);
  EXPECT_EQ(r.repeated_begins, 1u);
}

TEST(EdgeIntervals, EmptyIntervalsAreDroppedAndTouchingOnesMerged) {
  EdgeIntervals r = edge_intervals({{5, true}, {5, false}, {8, true}, {9, false}, {9, true}, {12, false}});
  std::vector<std::tuple<std::int64_t, TimeNs, TimeNs>> want = {{0, 8, 12}};
  EXPECT_EQ(flat(r.intervals), want);
}

// The closure against a straightforward recomputation, on random forests of many shapes.
TEST(TaskClosure, MatchesAncestorWalkOnRandomTrees) {
  std::mt19937 rng(42);
  for (int round = 0; round < 200; ++round) {
    const std::size_t n = 1 + rng() % 60;
    std::vector<std::int64_t> parents(n, -1);
    // Parents are arbitrary earlier or later tasks, as long as the graph stays a forest: build a random
    // permutation order and pick each task's parent among tasks earlier in that order.
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    std::shuffle(order.begin(), order.end(), rng);
    for (std::size_t k = 1; k < n; ++k) {
      if (rng() % 5 == 0) continue;  // another root
      parents[order[k]] = static_cast<std::int64_t>(order[rng() % k]);
    }
    std::set<std::tuple<std::size_t, std::size_t, std::int64_t>> want;
    for (std::size_t d = 0; d < n; ++d) {
      std::int64_t depth = 0;
      for (std::int64_t a = parents[d]; a >= 0; a = parents[static_cast<std::size_t>(a)]) {
        want.emplace(static_cast<std::size_t>(a), d, ++depth);
      }
    }
    std::uint64_t cycles = 1;
    std::set<std::tuple<std::size_t, std::size_t, std::int64_t>> got;
    for (const ClosureRow& row : task_closure(parents, &cycles)) {
      EXPECT_TRUE(got.emplace(row.ancestor, row.descendant, row.depth).second) << "duplicate row";
    }
    EXPECT_EQ(cycles, 0u);
    EXPECT_EQ(got, want) << "round " << round;
  }
}

TEST(TaskClosure, ParentCycleIsCutAndCounted) {
  std::uint64_t cycles = 0;
  std::vector<ClosureRow> rows = task_closure({1, 0, -1}, &cycles);
  EXPECT_GT(cycles, 0u);
  std::set<std::pair<std::size_t, std::size_t>> pairs;
  for (const ClosureRow& row : rows) EXPECT_TRUE(pairs.emplace(row.ancestor, row.descendant).second);
}

// #15 item 3: a task's path is its names from the top, same-named siblings numbered in start order.
TEST(TaskPaths, NamesFromTheTopWithSameNamedSiblingsNumberedByStart) {
  //            0 set-table, 1 transport (t=30), 2 transport (t=10), 3 fetch under 1, 4 grasp under 3,
  //            5 fetch under 1 (t=5, before 3), 6 a second top-level set-table
  const std::vector<std::int64_t> parents = {-1, 0, 0, 1, 3, 1, -1};
  const std::vector<std::string> names = {"set-table", "transport", "transport", "fetch",
                                          "grasp",     "fetch",     "set-table"};
  const std::vector<TimeNs> starts = {0, 30, 10, 40, 50, 5, 100};
  const std::vector<std::string> paths = task_paths(parents, names, starts);
  EXPECT_EQ(paths,
            (std::vector<std::string>{"set-table", "set-table/transport#2", "set-table/transport",
                                      "set-table/transport#2/fetch#2", "set-table/transport#2/fetch#2/grasp",
                                      "set-table/transport#2/fetch", "set-table#2"}));
}

TEST(TaskPaths, SeparatorsInNamesAreEscapedSoPathsStayUnique) {
  const std::vector<std::string> paths = task_paths({-1, 0, 0, 0}, {"a/b", "c#2", "c", "c"}, {0, 1, 2, 3});
  EXPECT_EQ(paths, (std::vector<std::string>{"a\\/b", "a\\/b/c\\#2", "a\\/b/c", "a\\/b/c#2"}));
  EXPECT_EQ(std::set<std::string>(paths.begin(), paths.end()).size(), paths.size());
}

TEST(TaskPaths, ParentCyclesAndDanglingParentsStillGetUniquePaths) {
  // 0 -> 1 -> 0 is a cycle; 2's parent is out of range; 3 hangs below the cycle.
  const std::vector<std::string> paths = task_paths({1, 0, 7, 1}, {"x", "y", "z", "w"}, {0, 1, 2, 3});
  ASSERT_EQ(paths.size(), 4u);
  for (const std::string& p : paths) EXPECT_FALSE(p.empty());
  EXPECT_EQ(std::set<std::string>(paths.begin(), paths.end()).size(), paths.size());
  EXPECT_EQ(paths[2], "z");
}

TEST(DesignatorChains, UnequatedDesignatorIsItsOwnNewestFromCreation) {
  Chains c = designator_chains({100}, {});
  ASSERT_EQ(c.pairs.size(), 1u);
  EXPECT_EQ(c.pairs[0].t_from, 100);
  ASSERT_EQ(c.newest.size(), 1u);
  EXPECT_EQ(c.newest[0].newest, 0u);
  EXPECT_EQ(c.newest[0].begin, 100);
  EXPECT_EQ(c.newest[0].end, kOpenEnd);
}

TEST(DesignatorChains, EquateMakesTheNewerTheNewestOfTheWholeChain) {
  // d0 created at 0, d1 at 10, d2 at 20; d1 equated to d0 at 15, d2 to d1 at 30.
  Chains c = designator_chains({0, 10, 20}, {{2, 1, 30}, {1, 0, 15}});
  std::map<std::pair<std::size_t, std::size_t>, TimeNs> pairs;
  for (const ChainPair& p : c.pairs) pairs[{p.designator, p.member}] = p.t_from;
  EXPECT_EQ(pairs.size(), 9u);  // one chain of three: all ordered pairs, reflexive included
  EXPECT_EQ((pairs[{0, 1}]), 15);
  EXPECT_EQ((pairs[{1, 0}]), 15);
  EXPECT_EQ((pairs[{0, 2}]), 30);
  EXPECT_EQ((pairs[{2, 1}]), 30);
  EXPECT_EQ((pairs[{2, 2}]), 20);

  std::set<std::tuple<std::size_t, std::size_t, TimeNs, TimeNs>> newest;
  for (const NewestRow& r : c.newest) newest.emplace(r.designator, r.newest, r.begin, r.end);
  std::set<std::tuple<std::size_t, std::size_t, TimeNs, TimeNs>> want = {
      {0, 0, 0, 15},  {0, 1, 15, 30},       {0, 2, 30, kOpenEnd},
      {1, 1, 10, 30}, {1, 2, 30, kOpenEnd}, {2, 2, 20, kOpenEnd}};
  EXPECT_EQ(newest, want);
}

TEST(DesignatorChains, EquateStampedBeforeCreationStartsAtCreation) {
  Chains c = designator_chains({50, 0}, {{1, 0, 10}});
  std::set<std::tuple<std::size_t, std::size_t, TimeNs, TimeNs>> newest;
  for (const NewestRow& r : c.newest) newest.emplace(r.designator, r.newest, r.begin, r.end);
  std::set<std::tuple<std::size_t, std::size_t, TimeNs, TimeNs>> want = {{0, 1, 50, kOpenEnd},
                                                                         {1, 1, 0, kOpenEnd}};
  EXPECT_EQ(newest, want);
}

}  // namespace
}  // namespace cramq::store
