// ChunkBoundaries::kContent (#20 item 4): chunks end where the records say, so the same calls give the
// same bytes whatever the background thread's timing, and complete chunks still reach the file on
// the flush timer, before close().
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "cramq/log/format.h"
#include "event_script.h"
#include "log_test_util.h"

namespace cramq::log::testing {
namespace {

WriterOptions content_options(const std::string& path) {
  WriterOptions o;
  o.path = path;
  o.chunk_boundaries = ChunkBoundaries::kContent;
  o.chunk_bytes = format::kMinChunkBytes;
  o.flush_interval = std::chrono::milliseconds(1);
  return o;
}

EpisodeInfo fixed_episode() {
  EpisodeInfo info;
  info.uuid = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};
  info.wall_clock_start_ns = 1'800'000'000'000'000'000;
  info.metadata_json = R"({"name":"content-chunks"})";
  return info;
}

// Events with definitions interned along the way (so that where each definition lands matters);
// `pause` sleeps every few hundred events, letting the background thread run many cycles mid-stream.
void write_episode(Writer& w, bool pause) {
  std::srand(11);  // EventScript's random orientations come from std::rand (Eigen's UnitRandom)
  EventScript script(w, 11);
  SymbolId fluent = w.symbol("Holding");
  for (int i = 0; i < 3000; ++i) {
    if (i % 40 == 0) {
      TermId item = w.term(Term::compound("Item", {Term::integer(i)}));
      w.fluent(fluent, item, 1'000'000 * static_cast<TimeNs>(i));
    }
    script.random_event();
    if (pause && i % 250 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(3));
  }
  script.trajectory(2000);
}

std::vector<std::uint8_t> record(const std::string& path, WriterOptions options, bool pause) {
  auto w = Writer::open(options, fixed_episode());
  EXPECT_TRUE(w.is_ok()) << w.status().to_string();
  if (!w.is_ok()) return {};
  write_episode(**w, pause);
  EXPECT_TRUE((*w)->close().is_ok());
  return read_bytes(path);
}

TEST(ContentChunks, SameCallsGiveTheSameBytesWhateverTheTiming) {  // #20 item 4
  TempDir dir;
  const std::vector<std::uint8_t> quick =
      record(dir.file("quick.cramlog"), content_options(dir.file("quick.cramlog")), false);
  const std::vector<std::uint8_t> paused =
      record(dir.file("paused.cramlog"), content_options(dir.file("paused.cramlog")), true);
  WriterOptions small_buffer = content_options(dir.file("small.cramlog"));
  small_buffer.thread_buffer_bytes = 1;  // the minimum: half-full wake-ups all along
  const std::vector<std::uint8_t> small = record(dir.file("small.cramlog"), small_buffer, true);
  ASSERT_FALSE(quick.empty());
  EXPECT_TRUE(quick == paused) << quick.size() << " vs " << paused.size() << " bytes";
  EXPECT_TRUE(quick == small) << quick.size() << " vs " << small.size() << " bytes";

  ReadAll all = read_all(dir.file("paused.cramlog"));
  ASSERT_TRUE(all.status.is_ok());
  EXPECT_EQ(all.stats.integrity, Integrity::kComplete);
  EXPECT_GT(all.stats.chunks_read, 10u);
  EXPECT_EQ(all.events.size(), 3000u + 3000u / 40 + 2000u);
}

TEST(ContentChunks, CompleteChunksReachTheFileWithoutFlushOrClose) {  // #20 item 4
  TempDir dir;
  const std::string path = dir.file("open.cramlog");
  auto w = Writer::open(content_options(path), fixed_episode());
  ASSERT_TRUE(w.is_ok());
  EventScript script(**w, 3);
  script.trajectory(5000);  // well over one 4 KiB chunk of records
  ReadAll seen;
  for (int tries = 0; tries < 500; ++tries) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    seen = read_all(path);
    if (seen.stats.chunks_read >= 2) break;
  }
  ASSERT_TRUE(seen.status.is_ok());
  EXPECT_GE(seen.stats.chunks_read, 2u);
  EXPECT_EQ(seen.stats.integrity, Integrity::kTruncated);
  // What is on disk is a prefix of what was written, and the open chunk is not on disk yet.
  ASSERT_LT(seen.events.size(), script.expected().size());
  for (std::size_t i = 0; i < seen.events.size(); ++i) ASSERT_EQ(seen.events[i], script.expected()[i]) << i;
  ASSERT_TRUE((*w)->close().is_ok());
  ReadAll done = read_all(path);
  EXPECT_EQ(done.stats.integrity, Integrity::kComplete);
  EXPECT_EQ(done.events, script.expected());
}

}  // namespace
}  // namespace cramq::log::testing
