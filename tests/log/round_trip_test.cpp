// Round trips through the Writer and the Reader: every event type, randomised streams of many sizes,
// both compressions, several producer threads, the header and the interning tables.
#include <algorithm>
#include <map>
#include <thread>

#include "cramq/log/format.h"
#include "event_script.h"
#include "log_test_util.h"

namespace cramq::log::testing {
namespace {

TEST(LogRoundTrip, EveryEventTypeRoundTrips) {
  TempDir dir;
  std::string path = dir.file("all.cramlog");
  auto w = Writer::open(test_options(path), {});
  ASSERT_TRUE(w.is_ok()) << w.status().to_string();
  EventScript script(**w, 1);
  script.every_type();
  ASSERT_TRUE((*w)->close().is_ok());
  ReadAll got = read_all(path);
  ASSERT_TRUE(got.status.is_ok()) << got.status.to_string();
  EXPECT_EQ(got.events, script.expected());
  EXPECT_EQ(got.stats.integrity, Integrity::kComplete);
  EXPECT_TRUE(got.stats.has_summary);
  EXPECT_EQ(got.stats.events, script.expected().size());
  EXPECT_EQ(got.stats.events_dropped, 0u);
}

TEST(LogRoundTrip, HeaderCarriesUuidWallClockAndMetadata) {
  TempDir dir;
  std::string path = dir.file("h.cramlog");
  EpisodeInfo info;
  for (std::size_t i = 0; i < info.uuid.size(); ++i) info.uuid[i] = static_cast<std::uint8_t>(i * 17);
  info.wall_clock_start_ns = 1'700'000'000'123'456'789;
  info.metadata_json = R"({"name":"demo","scenario":"set-table"})";
  auto w = Writer::open(test_options(path), info);
  ASSERT_TRUE(w.is_ok());
  EXPECT_EQ((*w)->uuid(), info.uuid);
  ASSERT_TRUE((*w)->close().is_ok());
  auto r = Reader::open(path);
  ASSERT_TRUE(r.is_ok()) << r.status().to_string();
  EXPECT_EQ((*r)->header().uuid, info.uuid);
  EXPECT_EQ((*r)->header().wall_clock_start_ns, info.wall_clock_start_ns);
  EXPECT_EQ((*r)->header().metadata_json, info.metadata_json);
  EXPECT_EQ((*r)->header().format_major, format::kMajorVersion);
  EXPECT_EQ(uuid_to_string(info.uuid), "00112233-4455-6677-8899-aabbccddeeff");
}

TEST(LogRoundTrip, RandomUuidIsVersion4WhenNoneGiven) {
  TempDir dir;
  auto a = Writer::open(test_options(dir.file("a.cramlog")), {});
  auto b = Writer::open(test_options(dir.file("b.cramlog")), {});
  ASSERT_TRUE(a.is_ok() && b.is_ok());
  EXPECT_NE((*a)->uuid(), (*b)->uuid());
  EXPECT_EQ((*a)->uuid()[6] >> 4, 4);
}

TEST(LogRoundTrip, MetadataThatIsNotAJsonObjectIsRejected) {
  TempDir dir;
  EpisodeInfo info;
  info.metadata_json = "[1, 2";
  auto w = Writer::open(test_options(dir.file("m.cramlog")), info);
  ASSERT_FALSE(w.is_ok());
  EXPECT_EQ(w.status().code(), StatusCode::kInvalidArgument);
}

TEST(LogRoundTrip, UnwritablePathIsAnIOError) {
  auto w = Writer::open(test_options("/nonexistent-dir/x.cramlog"), {});
  ASSERT_FALSE(w.is_ok());
  EXPECT_EQ(w.status().code(), StatusCode::kIOError);
  EXPECT_NE(w.status().message().find("/nonexistent-dir/x.cramlog"), std::string::npos);
}

TEST(LogRoundTrip, TermsAreInternedOnceAndReadBackAsTheSameTerm) {
  TempDir dir;
  std::string path = dir.file("t.cramlog");
  auto w = Writer::open(test_options(path), {});
  ASSERT_TRUE(w.is_ok());
  Pose p;
  p.position = {0.1, 0.2, 0.3};
  Term goal =
      Term::compound("Achieve", {Term::compound("Loc", {Term::atom("Robot"), Term::pose(p)}),
                                 Term::integer(3), Term::real(-0.0), Term::string("s"), Term::designator(9)});
  TermId a = (*w)->term(goal);
  TermId b = (*w)->term(goal);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, kNoTerm);
  EXPECT_EQ((*w)->atom("Robot"), (*w)->atom("Robot"));
  EXPECT_NE((*w)->real(0.0), (*w)->real(-0.0));
  (*w)->event(a, 5);
  ASSERT_TRUE((*w)->close().is_ok());
  auto r = Reader::open(path);
  ASSERT_TRUE(r.is_ok());
  Record rec;
  int term_defs = 0;
  while (*(*r)->next(rec)) term_defs += std::holds_alternative<TermDef>(rec) ? 1 : 0;
  EXPECT_EQ((*r)->term(a), goal);
  EXPECT_EQ((*r)->term(a).to_string(), goal.to_string());
  // Achieve, Loc, Robot, Pose, 3, -0.0, "s", Desig#9, 0.0 — each once.
  EXPECT_EQ(term_defs, 9);
}

TEST(LogRoundTrip, CompoundWithUndefinedArgumentIsRefused) {
  TempDir dir;
  auto w = Writer::open(test_options(dir.file("c.cramlog")), {});
  ASSERT_TRUE(w.is_ok());
  TermId bogus[] = {12345};
  EXPECT_EQ((*w)->compound("F", bogus), kNoTerm);
}

struct SizeCase {
  int events;
  Compression compression;
  std::size_t chunk_bytes;
};

class LogRoundTripSizes : public ::testing::TestWithParam<SizeCase> {};

TEST_P(LogRoundTripSizes, RandomisedStreamRoundTrips) {
  const SizeCase c = GetParam();
  TempDir dir;
  std::string path = dir.file("r.cramlog");
  WriterOptions o = test_options(path);
  o.compression = c.compression;
  o.chunk_bytes = c.chunk_bytes;
  auto w = Writer::open(o, {});
  ASSERT_TRUE(w.is_ok());
  EventScript script(**w, static_cast<std::uint64_t>(c.events) * 31 + c.chunk_bytes);
  for (int i = 0; i < c.events; ++i) {
    script.random_event();
    if (i % 997 == 0) {
      ASSERT_TRUE((*w)->flush().is_ok());
    }
  }
  script.trajectory(c.events / 4);
  ASSERT_TRUE((*w)->close().is_ok());
  EXPECT_EQ((*w)->stats().events, script.expected().size());
  RecordingReporter reporter;
  ReadAll got = read_all(path, &reporter);
  ASSERT_TRUE(got.status.is_ok());
  EXPECT_TRUE(reporter.reports.empty());
  EXPECT_EQ(got.stats.integrity, Integrity::kComplete);
  ASSERT_EQ(got.events.size(), script.expected().size());
  EXPECT_EQ(got.events, script.expected());
  if (c.events >= 5000) {
    EXPECT_GT(got.stats.chunks_read, 1u);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Sizes, LogRoundTripSizes,
    ::testing::Values(SizeCase{0, Compression::kZstd, 1 << 20}, SizeCase{1, Compression::kZstd, 1 << 20},
                      SizeCase{2, Compression::kNone, 1 << 20}, SizeCase{17, Compression::kZstd, 4096},
                      SizeCase{300, Compression::kNone, 4096}, SizeCase{5000, Compression::kZstd, 4096},
                      SizeCase{5000, Compression::kNone, 8192},
                      SizeCase{40000, Compression::kZstd, 1 << 16}));

TEST(LogRoundTrip, SeveralProducerThreadsKeepEachThreadsOrder) {
  TempDir dir;
  std::string path = dir.file("mt.cramlog");
  WriterOptions o = test_options(path);
  o.thread_buffer_bytes = 1;  // the minimum: forces back-pressure
  o.chunk_bytes = 8192;
  auto w = Writer::open(o, {});
  ASSERT_TRUE(w.is_ok());
  Writer& writer = **w;
  constexpr int kThreads = 4;
  constexpr int kPerThread = 19998;  // a multiple of 3
  SymbolId frame = writer.symbol("Robot");
  std::vector<std::thread> threads;
  for (int k = 0; k < kThreads; ++k) {
    threads.emplace_back([&, k] {
      TermId mine = writer.atom("Thread" + std::to_string(k));
      for (int i = 0; i < kPerThread; ++i) {
        // The task id carries (thread, sequence) so the reader can check order and completeness.
        if (i % 3 == 0) {
          writer.task_status(static_cast<TaskId>(k) * 1'000'000 + i, TaskStatus::kActive, i);
        } else if (i % 3 == 1) {
          writer.event(mine, i);
        } else {
          writer.pose(frame, i, Eigen::Vector3d(k, i, 0), Eigen::Quaterniond::Identity());
        }
      }
    });
  }
  for (auto& t : threads) t.join();
  ASSERT_TRUE(writer.close().is_ok());
  auto r = Reader::open(path);
  ASSERT_TRUE(r.is_ok());
  Record rec;
  std::map<int, int> next_status, next_pose;
  std::map<std::string, int> events;
  std::uint64_t n = 0;
  while (*(*r)->next(rec)) {
    if (auto* s = std::get_if<TaskStatusChange>(&rec)) {
      int k = static_cast<int>(s->task / 1'000'000), i = static_cast<int>(s->task % 1'000'000);
      EXPECT_EQ(i, next_status[k]);
      next_status[k] = i + 3;
      ++n;
    } else if (auto* e = std::get_if<EventOccurred>(&rec)) {
      ++events[(*r)->term(e->event).name()];
      ++n;
    } else if (auto* p = std::get_if<PoseSample>(&rec)) {
      int k = static_cast<int>(p->pose.position.x()), i = static_cast<int>(p->pose.position.y());
      EXPECT_EQ(p->t, i);
      EXPECT_EQ(i, next_pose.count(k) ? next_pose[k] : 2);
      next_pose[k] = i + 3;
      ++n;
    }
  }
  EXPECT_EQ(n, static_cast<std::uint64_t>(kThreads) * kPerThread);
  for (int k = 0; k < kThreads; ++k) EXPECT_EQ(events["Thread" + std::to_string(k)], kPerThread / 3);
  EXPECT_EQ((*r)->stats().integrity, Integrity::kComplete);
}

TEST(LogRoundTrip, FlushMakesEventsVisibleToAReaderBeforeClose) {
  TempDir dir;
  std::string path = dir.file("f.cramlog");
  WriterOptions o = test_options(path);
  o.flush_interval = std::chrono::milliseconds(60'000);  // only flush() writes
  auto w = Writer::open(o, {});
  ASSERT_TRUE(w.is_ok());
  TermId e = (*w)->atom("PickUp");
  for (int i = 0; i < 10; ++i) (*w)->event(e, i);
  ASSERT_TRUE((*w)->flush().is_ok());
  RecordingReporter reporter;
  ReadAll got = read_all(path, &reporter);
  EXPECT_EQ(got.events.size(), 10u);
  EXPECT_EQ(got.stats.integrity, Integrity::kTruncated);  // no summary yet
  ASSERT_TRUE((*w)->close().is_ok());
  EXPECT_TRUE((*w)->close().is_ok());  // idempotent
  EXPECT_EQ(read_all(path).stats.integrity, Integrity::kComplete);
}

TEST(LogRoundTrip, EventsAfterCloseAreDiscarded) {
  TempDir dir;
  std::string path = dir.file("ac.cramlog");
  auto w = Writer::open(test_options(path), {});
  ASSERT_TRUE(w.is_ok());
  TermId e = (*w)->atom("PickUp");
  (*w)->event(e, 1);
  ASSERT_TRUE((*w)->close().is_ok());
  (*w)->event(e, 2);
  EXPECT_EQ(read_all(path).events.size(), 1u);
}

TEST(LogRoundTrip, NullSinkCountsButWritesNothing) {
  WriterOptions o;
  o.null_sink = true;
  auto w = Writer::open(o, {});
  ASSERT_TRUE(w.is_ok());
  TermId e = (*w)->atom("PickUp");
  for (int i = 0; i < 1000; ++i) (*w)->event(e, i);
  ASSERT_TRUE((*w)->close().is_ok());
  EXPECT_EQ((*w)->stats().events, 1000u);
  EXPECT_GT((*w)->stats().bytes_written, 0u);
}

TEST(LogRoundTrip, ZstdMakesARepetitiveLogSmaller) {
  TempDir dir;
  auto size_with = [&](Compression c) {
    std::string path = dir.file(c == Compression::kZstd ? "z.cramlog" : "n.cramlog");
    WriterOptions o = test_options(path);
    o.compression = c;
    auto w = Writer::open(o, {});
    EventScript script(**w, 5);
    script.trajectory(20000);
    EXPECT_TRUE((*w)->close().is_ok());
    EXPECT_EQ(read_all(path).events, script.expected());
    return std::filesystem::file_size(path);
  };
  EXPECT_LT(size_with(Compression::kZstd) * 4, size_with(Compression::kNone) * 3);
}

}  // namespace
}  // namespace cramq::log::testing
