// One test per damage case of issue 2: flipped bits in a chunk header, payload and CRC; truncation at
// every byte offset; garbage between chunks; missing chunks; empty file; wrong magic; newer versions;
// unknown record types; events whose definitions were lost.
#include <algorithm>
#include <random>

#include "bytes.h"
#include "cramq/log/format.h"
#include "crc32c.h"
#include "log_test_util.h"
#include "small_log.h"

namespace cramq::log::testing {
namespace {

void expect_chunk_dropped(const SmallLog& log, std::vector<std::uint8_t> damaged, std::size_t chunk) {
  RecordingReporter reporter;
  ReadAll got = read_bytes_log(std::move(damaged), &reporter);
  ASSERT_TRUE(got.status.is_ok()) << got.status.to_string();
  EXPECT_EQ(got.stats.integrity, Integrity::kDamaged);
  ASSERT_EQ(reporter.corruptions(), 1);
  EXPECT_EQ(reporter.reports[0].offset, log.chunk_offsets[chunk]);
  EXPECT_EQ(reporter.reports[0].bytes, log.chunk_offsets[chunk + 1] - log.chunk_offsets[chunk]);
  EXPECT_EQ(got.events, without_chunk(log, chunk));
  EXPECT_TRUE(got.stats.has_summary);
}

TEST(LogDamage, Crc32cMatchesTheStandardCheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(detail::crc32c(s, 9), 0xE3069283u);
  EXPECT_EQ(detail::crc32c_extend_portable(0, s, 9), 0xE3069283u);
  std::vector<std::uint8_t> data(1000);
  std::mt19937 rng(3);
  for (auto& b : data) b = static_cast<std::uint8_t>(rng());
  for (std::size_t n : {0, 1, 7, 8, 9, 63, 1000}) {
    EXPECT_EQ(detail::crc32c(data.data(), n), detail::crc32c_extend_portable(0, data.data(), n));
    EXPECT_EQ(detail::crc32c_extend(detail::crc32c(data.data(), n / 2), data.data() + n / 2, n - n / 2),
              detail::crc32c(data.data(), n));
  }
}

TEST(LogDamage, FlippedBitInChunkHeaderDropsOnlyThatChunk) {
  TempDir dir;
  SmallLog log = make_small_log(dir);
  auto damaged = log.bytes;
  damaged[log.chunk_offsets[1] + format::kChunkRecordCountOffset] ^= 0x04;
  expect_chunk_dropped(log, damaged, 1);
}

TEST(LogDamage, FlippedBitInChunkLengthIsNotTrusted) {
  TempDir dir;
  SmallLog log = make_small_log(dir);
  auto damaged = log.bytes;
  damaged[log.chunk_offsets[1] + format::kChunkStoredLengthOffset + 2] ^= 0x10;  // claims +1 MiB
  expect_chunk_dropped(log, damaged, 1);
}

TEST(LogDamage, FlippedBitInSyncMarkerDropsOnlyThatChunk) {
  TempDir dir;
  SmallLog log = make_small_log(dir);
  auto damaged = log.bytes;
  damaged[log.chunk_offsets[1] + 3] ^= 0x01;
  expect_chunk_dropped(log, damaged, 1);
}

TEST(LogDamage, FlippedBitInChunkPayloadDropsOnlyThatChunk) {
  TempDir dir;
  SmallLog log = make_small_log(dir);
  auto damaged = log.bytes;
  damaged[log.chunk_offsets[1] + format::kChunkHeaderSize + 2] ^= 0x80;
  expect_chunk_dropped(log, damaged, 1);
}

TEST(LogDamage, FlippedBitInPayloadCrcDropsOnlyThatChunk) {
  TempDir dir;
  SmallLog log = make_small_log(dir);
  auto damaged = log.bytes;
  damaged[log.chunk_offsets[2] + format::kChunkPayloadCrcOffset] ^= 0x01;
  expect_chunk_dropped(log, damaged, 2);
}

TEST(LogDamage, FlippedBitInHeaderCrcDropsOnlyThatChunk) {
  TempDir dir;
  SmallLog log = make_small_log(dir);
  auto damaged = log.bytes;
  damaged[log.chunk_offsets[0] + format::kChunkHeaderCrcOffset + 3] ^= 0x40;
  RecordingReporter reporter;
  ReadAll got = read_bytes_log(damaged, &reporter);
  // Chunk 0 also held the definitions: the later events that use them are dropped and counted.
  EXPECT_EQ(got.stats.integrity, Integrity::kDamaged);
  ASSERT_EQ(reporter.corruptions(), 1);
  EXPECT_EQ(reporter.reports[0].offset, log.chunk_offsets[0]);
  EXPECT_TRUE(got.events.empty());
  EXPECT_EQ(got.stats.events_dropped, 9u);
}

TEST(LogDamage, TruncationAtEveryByteOffsetSalvagesEveryCompleteChunk) {
  TempDir dir;
  SmallLog log = make_small_log(dir, Compression::kNone, {2, 1, 2});
  const std::uint64_t header_end = log.chunk_offsets[0];
  for (std::size_t n = 0; n < log.bytes.size(); ++n) {
    SCOPED_TRACE("truncated to " + std::to_string(n) + " bytes");
    std::vector<std::uint8_t> cut(log.bytes.begin(), log.bytes.begin() + static_cast<std::ptrdiff_t>(n));
    RecordingReporter reporter;
    ReadAll got = read_bytes_log(cut, &reporter);
    if (n < header_end) {
      ASSERT_FALSE(got.status.is_ok());
      EXPECT_EQ(got.status.code(), StatusCode::kCorruption);
      continue;
    }
    ASSERT_TRUE(got.status.is_ok()) << got.status.to_string();
    EXPECT_EQ(got.stats.integrity, Integrity::kTruncated);
    EXPECT_EQ(reporter.corruptions(), 0);
    ASSERT_EQ(reporter.truncations(), 1);
    std::size_t complete = 0;
    for (std::size_t c = 0; c < log.events_per_chunk.size(); ++c) {
      if (log.chunk_offsets[c + 1] <= n) complete += static_cast<std::size_t>(log.events_per_chunk[c]);
    }
    std::vector<std::string> prefix(log.expected.begin(),
                                    log.expected.begin() + static_cast<std::ptrdiff_t>(complete));
    EXPECT_EQ(got.events, prefix);
  }
}

TEST(LogDamage, TornTailIsReportedWithItsOffset) {
  TempDir dir;
  SmallLog log = make_small_log(dir);
  std::uint64_t cut_at = log.chunk_offsets[2] + 20;
  std::vector<std::uint8_t> cut(log.bytes.begin(), log.bytes.begin() + static_cast<std::ptrdiff_t>(cut_at));
  RecordingReporter reporter;
  ReadAll got = read_bytes_log(cut, &reporter);
  ASSERT_EQ(reporter.truncations(), 1);
  EXPECT_EQ(reporter.reports[0].offset, log.chunk_offsets[2]);
  EXPECT_NE(reporter.reports[0].reason.find("inside a chunk header"), std::string::npos);
  EXPECT_EQ(got.stats.chunks_read, 2u);
}

TEST(LogDamage, GarbageBetweenChunksIsSkippedAndReported) {
  TempDir dir;
  SmallLog log = make_small_log(dir);
  auto damaged = log.bytes;
  std::vector<std::uint8_t> garbage(100);
  std::mt19937 rng(7);
  for (auto& b : garbage) b = static_cast<std::uint8_t>(rng());
  garbage[10] = format::kChunkSync[0];  // a false start of a sync marker
  damaged.insert(damaged.begin() + static_cast<std::ptrdiff_t>(log.chunk_offsets[1]), garbage.begin(),
                 garbage.end());
  RecordingReporter reporter;
  ReadAll got = read_bytes_log(damaged, &reporter);
  EXPECT_EQ(got.events, log.expected);
  ASSERT_EQ(reporter.corruptions(), 1);
  EXPECT_EQ(reporter.reports[0].offset, log.chunk_offsets[1]);
  EXPECT_EQ(reporter.reports[0].bytes, garbage.size());
  EXPECT_EQ(got.stats.integrity, Integrity::kDamaged);
  EXPECT_EQ(got.stats.bytes_dropped, garbage.size());
}

TEST(LogDamage, ChunkCutOutCleanlyIsReportedAsMissing) {
  TempDir dir;
  SmallLog log = make_small_log(dir);
  RecordingReporter reporter;
  ReadAll got = read_bytes_log(without_chunk_bytes(log, 1, 2), &reporter);
  EXPECT_EQ(got.events, without_chunk(log, 1));
  ASSERT_EQ(reporter.corruptions(), 1);
  // #14 item 6: the warning says what was expected ("jumps from 1 to 2" before).
  EXPECT_NE(reporter.reports[0].reason.find("chunk sequence: expected 1, found 2: chunks are missing"),
            std::string::npos)
      << reporter.reports[0].reason;
  EXPECT_EQ(got.stats.integrity, Integrity::kDamaged);
}

TEST(LogDamage, GarbageAfterTheEndIsDamage) {
  TempDir dir;
  SmallLog log = make_small_log(dir);
  auto damaged = log.bytes;
  damaged.insert(damaged.end(), 33, 0xAB);
  RecordingReporter reporter;
  ReadAll got = read_bytes_log(damaged, &reporter);
  EXPECT_EQ(got.events, log.expected);
  ASSERT_EQ(reporter.corruptions(), 1);
  EXPECT_EQ(reporter.reports[0].offset, log.bytes.size());
  EXPECT_EQ(reporter.reports[0].bytes, 33u);
}

TEST(LogDamage, EmptyFileIsNotALog) {
  TempDir dir;
  std::string path = dir.file("empty.cramlog");
  write_bytes(path, {});
  auto r = Reader::open(path);
  ASSERT_FALSE(r.is_ok());
  EXPECT_EQ(r.status().code(), StatusCode::kCorruption);
  EXPECT_NE(r.status().message().find("empty"), std::string::npos);
}

TEST(LogDamage, MissingFileIsNotFound) {
  auto r = Reader::open("/nonexistent/x.cramlog");
  ASSERT_FALSE(r.is_ok());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
}

TEST(LogDamage, WrongMagicIsNotALog) {
  TempDir dir;
  SmallLog log = make_small_log(dir);
  auto damaged = log.bytes;
  damaged[1] = 'X';
  auto r = Reader::open_bytes(damaged);
  ASSERT_FALSE(r.is_ok());
  EXPECT_EQ(r.status().code(), StatusCode::kCorruption);
  EXPECT_NE(r.status().message().find("bad magic"), std::string::npos);
}

TEST(LogDamage, DamagedHeaderIsReported) {
  TempDir dir;
  SmallLog log = make_small_log(dir);
  auto damaged = log.bytes;
  damaged[format::kHeaderUuidOffset] ^= 1;
  auto r = Reader::open_bytes(damaged);
  ASSERT_FALSE(r.is_ok());
  EXPECT_NE(r.status().message().find("header CRC"), std::string::npos);
}

void set_version_and_fix_crc(std::vector<std::uint8_t>& b, std::uint16_t major, std::uint16_t minor) {
  detail::store_u16(&b[format::kHeaderMajorOffset], major);
  detail::store_u16(&b[format::kHeaderMinorOffset], minor);
  std::uint32_t meta = detail::load_u32(&b[format::kHeaderMetadataLengthOffset]);
  std::size_t end = format::kHeaderFixedSize + meta;
  detail::store_u32(&b[end], detail::crc32c(b.data(), end));
}

TEST(LogDamage, NewerMajorVersionIsRefusedSayingSo) {
  TempDir dir;
  SmallLog log = make_small_log(dir);
  auto b = log.bytes;
  set_version_and_fix_crc(b, format::kMajorVersion + 1, 0);
  auto r = Reader::open_bytes(b);
  ASSERT_FALSE(r.is_ok());
  EXPECT_EQ(r.status().code(), StatusCode::kNotSupported);
  EXPECT_NE(r.status().message().find("newer"), std::string::npos);
}

TEST(LogDamage, NewerMinorVersionIsRead) {
  TempDir dir;
  SmallLog log = make_small_log(dir);
  auto b = log.bytes;
  set_version_and_fix_crc(b, format::kMajorVersion, format::kMinorVersion + 3);
  RecordingReporter reporter;
  ReadAll got = read_bytes_log(b, &reporter);
  EXPECT_EQ(got.events, log.expected);
  EXPECT_TRUE(reporter.reports.empty());
}

TEST(LogDamage, UnknownRecordTypeIsSkipped) {
  TempDir dir;
  SmallLog log = make_small_log(dir, Compression::kNone);
  // Insert a record of type 99 (a newer minor version's) at the start of the last record chunk, then
  // fix lengths, the record count and both CRCs as a writer of that version would have written them
  // (the last one, so that the summary's chunk index stays right).
  std::vector<std::uint8_t> b = log.bytes;
  const std::size_t c = log.chunk_offsets[2];
  const std::uint8_t unknown[] = {99, 3, 'x', 'y', 'z'};
  b.insert(b.begin() + static_cast<std::ptrdiff_t>(c + format::kChunkHeaderSize), std::begin(unknown),
           std::end(unknown));
  std::uint32_t len = detail::load_u32(&b[c + format::kChunkStoredLengthOffset]) + sizeof unknown;
  detail::store_u32(&b[c + format::kChunkStoredLengthOffset], len);
  detail::store_u32(&b[c + format::kChunkUncompressedLengthOffset], len);
  detail::store_u32(&b[c + format::kChunkRecordCountOffset],
                    detail::load_u32(&b[c + format::kChunkRecordCountOffset]) + 1);
  detail::store_u32(&b[c + format::kChunkPayloadCrcOffset],
                    detail::crc32c(&b[c + format::kChunkHeaderSize], len));
  detail::store_u32(&b[c + format::kChunkHeaderCrcOffset],
                    detail::crc32c(&b[c], format::kChunkHeaderCrcOffset));
  // The trailer points at the summary, which moved.
  std::size_t trailer = b.size() - format::kTrailerSize;
  detail::store_u64(&b[trailer], detail::load_u64(&b[trailer]) + sizeof unknown);
  RecordingReporter reporter;
  ReadAll got = read_bytes_log(b, &reporter);
  EXPECT_EQ(got.events, log.expected);
  EXPECT_EQ(got.stats.unknown_records, 1u);
  EXPECT_TRUE(reporter.reports.empty());
  EXPECT_EQ(got.stats.integrity, Integrity::kComplete);
}

}  // namespace
}  // namespace cramq::log::testing
