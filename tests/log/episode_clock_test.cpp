// #16 item 7: executors turn their own clocks into episode time with the writer's EpisodeClock.
#include "cramq/log/episode_clock.h"

#include <chrono>
#include <filesystem>
#include <limits>
#include <variant>
#include <vector>

#include <gtest/gtest.h>

#include "cramq/log/reader.h"
#include "cramq/log/writer.h"

namespace cramq::log {
namespace {

using std::chrono::nanoseconds;
using std::chrono::steady_clock;
using std::chrono::system_clock;

TEST(EpisodeClock, CountsEachClockFromItsOrigin) {
  const steady_clock::time_point start = steady_clock::now();
  const std::int64_t wall_start = 1'700'000'000'000'000'000;
  EpisodeClock clock(start, wall_start);
  EXPECT_EQ(clock.at(start), 0);
  EXPECT_EQ(clock.at(start + nanoseconds(1234)), 1234);
  EXPECT_EQ(clock.at(start - nanoseconds(10)), -10);
  EXPECT_EQ(clock.at(system_clock::time_point(nanoseconds(wall_start + 42))), 42);
  // Stamps count from the wall-clock start: {1700000000 s, 250 ms} is 250 ms into the episode.
  EXPECT_EQ(clock.at_stamp(1'700'000'000, 250'000'000), 250'000'000);
  EXPECT_GE(clock.now(), 0);
}

TEST(EpisodeClock, SimulatedTimeCountsFromTheOriginStamp) {
  EpisodeClock clock(steady_clock::now(), 1'700'000'000'000'000'000);
  clock.set_stamp_origin(12, 500'000'000);  // a simulator's clock starts near zero
  EXPECT_EQ(clock.at_stamp(12, 500'000'000), 0);
  EXPECT_EQ(clock.at_stamp(14, 0), 1'500'000'000);
  EXPECT_EQ(clock.at_stamp(12, 0), -500'000'000);
  EpisodeClock copy = clock;
  EXPECT_EQ(copy.at_stamp(14, 0), 1'500'000'000);
}

TEST(EpisodeClock, SaturatesAndNeverProducesTheOpenEnd) {
  EpisodeClock clock(steady_clock::now(), 0);
  const TimeNs latest = kOpenEnd - 1;
  EXPECT_EQ(clock.at_stamp(std::numeric_limits<std::int64_t>::max(), 999'999'999), latest);
  EXPECT_EQ(clock.at_stamp(std::numeric_limits<std::int64_t>::min(), 0), std::numeric_limits<TimeNs>::min());
  clock.set_stamp_origin(-9'000'000'000, 0);
  EXPECT_EQ(clock.at_stamp(9'000'000'000, 0), latest);  // the difference overflows
}

TEST(EpisodeClock, TheWritersClockStartsAtOpenAndAtTheEpisodesWallClockStart) {
  const auto path =
      std::filesystem::temp_directory_path() /
      ("episode_clock_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + ".cramlog");
  WriterOptions options;
  options.path = path.string();
  EpisodeInfo episode;
  episode.wall_clock_start_ns = 1'600'000'000'000'000'000;
  const steady_clock::time_point before = steady_clock::now();
  auto writer = Writer::open(options, episode);
  ASSERT_TRUE(writer) << writer.status().to_string();
  Writer& w = **writer;
  EXPECT_LE(w.clock().at(before), 0);
  EXPECT_EQ(w.clock().wall_origin_ns(), episode.wall_clock_start_ns);
  EXPECT_EQ(w.clock().at_stamp(1'600'000'001, 0), 1'000'000'000);
  const TaskId task = w.new_task_id();
  const TimeNs begun = w.clock().now();
  w.task_begin(task, kNoTask, w.symbol("fetch"), kNoTerm, begun);
  const TimeNs ended = w.clock().now();
  w.task_end(task, TaskStatus::kDone, kNoTerm, ended);
  ASSERT_TRUE(w.close());
  EXPECT_GE(begun, 0);
  EXPECT_GE(ended, begun);

  auto reader = Reader::open(path.string());
  ASSERT_TRUE(reader);
  Record record;
  std::vector<TimeNs> times;
  while (*(*reader)->next(record)) {
    if (auto* end = std::get_if<TaskEnd>(&record)) times.push_back(end->t);
  }
  ASSERT_EQ(times.size(), 1u);
  EXPECT_EQ(times[0], ended);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace cramq::log
