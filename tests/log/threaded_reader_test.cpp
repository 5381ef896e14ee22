// ReaderOptions::decode_thread (#20 item 2): the threaded Reader yields the same records, reports
// the same damage in the same order and ends with the same stats as the plain one, on intact and
// damaged files of many batches.
#include <variant>

#include "cramq/log/format.h"
#include "event_script.h"
#include "log_test_util.h"

namespace cramq::log::testing {
namespace {

struct Seen {
  std::vector<std::string> records;  // describe() of events; the Term text of definitions
  std::vector<Report> reports;
  ReadStats stats;
  Status status;
};

Seen read_with(const std::string& path, bool decode_thread) {
  Seen seen;
  RecordingReporter reporter;
  ReaderOptions options;
  options.decode_thread = decode_thread;
  auto reader = Reader::open(path, &reporter, options);
  if (!reader.is_ok()) {
    seen.status = reader.status();
    return seen;
  }
  Record record;
  for (;;) {
    Result<bool> more = (*reader)->next(record);
    if (!more.is_ok()) {
      seen.status = more.status();
      break;
    }
    if (!*more) break;
    std::string d = describe(record);
    // Definitions: what the tables say about them right after they were yielded.
    if (const auto* t = std::get_if<TermDef>(&record)) d = "term " + (*reader)->term(t->id).to_string();
    if (const auto* s = std::get_if<SymbolDef>(&record))
      d = "symbol " + std::string((*reader)->symbol(s->id));
    seen.records.push_back(std::move(d));
  }
  seen.reports = reporter.reports;
  seen.stats = (*reader)->stats();
  return seen;
}

void expect_same(const std::string& path) {
  const Seen plain = read_with(path, false);
  const Seen threaded = read_with(path, true);
  EXPECT_EQ(plain.status.to_string(), threaded.status.to_string());
  EXPECT_EQ(plain.records, threaded.records);
  ASSERT_EQ(plain.reports.size(), threaded.reports.size());
  for (std::size_t i = 0; i < plain.reports.size(); ++i) {
    EXPECT_EQ(plain.reports[i].truncation, threaded.reports[i].truncation);
    EXPECT_EQ(plain.reports[i].offset, threaded.reports[i].offset);
    EXPECT_EQ(plain.reports[i].bytes, threaded.reports[i].bytes);
    EXPECT_EQ(plain.reports[i].reason, threaded.reports[i].reason);
  }
  const ReadStats& a = plain.stats;
  const ReadStats& b = threaded.stats;
  EXPECT_EQ(a.integrity, b.integrity);
  EXPECT_EQ(a.chunks_read, b.chunks_read);
  EXPECT_EQ(a.chunks_dropped, b.chunks_dropped);
  EXPECT_EQ(a.bytes_dropped, b.bytes_dropped);
  EXPECT_EQ(a.records, b.records);
  EXPECT_EQ(a.events, b.events);
  EXPECT_EQ(a.events_dropped, b.events_dropped);
  EXPECT_EQ(a.bytes_uncompressed, b.bytes_uncompressed);
  EXPECT_EQ(a.has_summary, b.has_summary);
  EXPECT_EQ(a.first_time, b.first_time);
  EXPECT_EQ(a.last_time, b.last_time);
}

// Many batches (2,048 records each) and many small chunks.
std::string big_log(const TempDir& dir) {
  const std::string path = dir.file("big.cramlog");
  WriterOptions o = test_options(path);
  o.chunk_bytes = format::kMinChunkBytes;
  auto w = Writer::open(o, EpisodeInfo{});
  EventScript script(**w, 5);
  for (int i = 0; i < 12000; ++i) {
    if (i % 100 == 0)
      (*w)->term(Term::compound("Step", {Term::integer(i), Term::atom("a" + std::to_string(i))}));
    script.random_event();
  }
  script.trajectory(3000);
  EXPECT_TRUE((*w)->close().is_ok());
  return path;
}

TEST(ThreadedReader, IntactLogReadsTheSame) {  // #20 item 2
  TempDir dir;
  const std::string path = big_log(dir);
  expect_same(path);
  EXPECT_GT(read_with(path, true).records.size(), 15000u);
}

TEST(ThreadedReader, DamagedTruncatedAndGarbledLogsReadTheSame) {  // #20 item 2
  TempDir dir;
  const std::vector<std::uint8_t> bytes = read_bytes(big_log(dir));
  std::vector<std::vector<std::uint8_t>> variants;
  for (double at : {0.2, 0.5, 0.8}) {
    auto flipped = bytes;
    flipped[static_cast<std::size_t>(static_cast<double>(bytes.size()) * at)] ^= 0x10;
    variants.push_back(flipped);
  }
  variants.emplace_back(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(bytes.size() * 2 / 3));
  auto garbled = bytes;
  garbled.insert(garbled.begin() + static_cast<std::ptrdiff_t>(bytes.size() / 3), 777, 0xAB);
  variants.push_back(garbled);
  for (std::size_t i = 0; i < variants.size(); ++i) {
    SCOPED_TRACE(i);
    const std::string path = dir.file("variant" + std::to_string(i) + ".cramlog");
    write_bytes(path, variants[i]);
    expect_same(path);
    EXPECT_NE(read_with(path, true).stats.integrity, Integrity::kComplete);
  }
}

TEST(ThreadedReader, NotALogFailsAtOpenAsThePlainReaderDoes) {  // #20 item 2
  TempDir dir;
  const std::string path = dir.file("text.cramlog");
  write_bytes(path, {'h', 'e', 'l', 'l', 'o'});
  Seen threaded = read_with(path, true);
  EXPECT_EQ(threaded.status.to_string(), read_with(path, false).status.to_string());
  EXPECT_FALSE(threaded.status.is_ok());
}

TEST(ThreadedReader, DestroyedBeforeTheEndStopsItsThread) {  // #20 item 2
  TempDir dir;
  const std::string path = big_log(dir);
  ReaderOptions options;
  options.decode_thread = true;
  auto reader = Reader::open(path, nullptr, options);
  ASSERT_TRUE(reader.is_ok());
  Record record;
  ASSERT_TRUE(*(*reader)->next(record));
  (*reader).reset();  // destroyed with the producer blocked on a full queue
}

}  // namespace
}  // namespace cramq::log::testing
