// Regression tests of the log side of issue 14: each names its item.
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "bytes.h"
#include "cramq/log/format.h"
#include "cramq/log/inspect.h"
#include "cramq/log/jsonl.h"
#include "crc32c.h"
#include "log_test_util.h"
#include "small_log.h"

namespace cramq::log::testing {
namespace {

bool has_reason(const RecordingReporter& r, const std::string& text) {
  for (const Report& report : r.reports) {
    if (report.reason.find(text) != std::string::npos) return true;
  }
  return false;
}

std::string reasons(const RecordingReporter& r) {
  std::string out;
  for (const Report& report : r.reports) out += report.reason + "\n";
  return out;
}

void fix_chunk_header_crc(std::vector<std::uint8_t>& b, std::size_t c) {
  detail::store_u32(&b[c + format::kChunkHeaderCrcOffset],
                    detail::crc32c(&b[c], format::kChunkHeaderCrcOffset));
}

// A verifying record chunk (uncompressed) around `payload`.
std::vector<std::uint8_t> raw_chunk(const std::vector<std::uint8_t>& payload, std::uint64_t sequence,
                                    std::uint32_t records) {
  std::vector<std::uint8_t> c(format::kChunkHeaderSize);
  std::copy(format::kChunkSync.begin(), format::kChunkSync.end(), c.begin());
  c[format::kChunkTypeOffset] = static_cast<std::uint8_t>(format::ChunkType::kRecords);
  detail::store_u32(&c[format::kChunkStoredLengthOffset], static_cast<std::uint32_t>(payload.size()));
  detail::store_u32(&c[format::kChunkUncompressedLengthOffset], static_cast<std::uint32_t>(payload.size()));
  detail::store_u32(&c[format::kChunkRecordCountOffset], records);
  detail::store_u64(&c[format::kChunkSequenceOffset], sequence);
  detail::store_u32(&c[format::kChunkPayloadCrcOffset], detail::crc32c(payload.data(), payload.size()));
  fix_chunk_header_crc(c, 0);
  c.insert(c.end(), payload.begin(), payload.end());
  return c;
}

void add_record(std::vector<std::uint8_t>& payload, format::RecordType type,
                const std::vector<std::uint8_t>& body) {
  detail::ByteWriter w(payload);
  w.varint(static_cast<std::uint8_t>(type));
  w.varint(body.size());
  w.bytes(body.data(), body.size());
}

// A file header with `metadata`, its CRC right.
std::vector<std::uint8_t> raw_header(const std::string& metadata) {
  const std::size_t end = format::kHeaderFixedSize + metadata.size();
  std::vector<std::uint8_t> h(end + format::kHeaderCrcSize);
  std::copy(format::kFileMagic.begin(), format::kFileMagic.end(), h.begin());
  detail::store_u16(&h[format::kHeaderMajorOffset], format::kMajorVersion);
  detail::store_u32(&h[format::kHeaderMetadataLengthOffset], static_cast<std::uint32_t>(metadata.size()));
  if (!metadata.empty()) std::memcpy(&h[format::kHeaderFixedSize], metadata.data(), metadata.size());
  detail::store_u32(&h[end], detail::crc32c(h.data(), end));
  return h;
}

std::string nested(std::size_t depth) {
  return std::string(depth, '[') + std::string(depth, ']');
}

// ---- item 1 ----

TEST(LogReliability, DeepMetadataIsRefusedByWriterReaderAndConvert) {  // #14 item 1
  TempDir dir;
  const std::string deep = "{\"a\":" + nested(200'000) + "}";
  auto w = Writer::open(test_options(dir.file("w.cramlog")), {{}, 0, deep});
  ASSERT_FALSE(w.is_ok());
  EXPECT_NE(w.status().message().find("nested too deeply"), std::string::npos) << w.status().to_string();

  auto r = Reader::open_bytes(raw_header(deep), nullptr, "deep.cramlog");
  ASSERT_FALSE(r.is_ok());
  EXPECT_EQ(r.status().code(), StatusCode::kCorruption);
  EXPECT_NE(r.status().message().find("deep.cramlog: byte 44: metadata nested too deeply"), std::string::npos)
      << r.status().to_string();
  // 64 levels are fine.
  EXPECT_TRUE(Reader::open_bytes(raw_header("{\"a\":" + nested(63) + "}")).is_ok());

  std::istringstream in("{\"type\":\"header\",\"metadata\":" + deep + "}\n");
  auto c = convert_jsonl(in, "deep.jsonl", dir.file("out.cramlog"), {});
  ASSERT_FALSE(c.is_ok());
  EXPECT_EQ(c.status().message(), "deep.jsonl:1: metadata nested too deeply (more than 64 levels)");
  std::istringstream in2("{\"type\":\"header\",\"metadata\":{\"a\":" + nested(100) + "}}\n");
  c = convert_jsonl(in2, "deep.jsonl", dir.file("out.cramlog"), {});
  ASSERT_FALSE(c.is_ok());
  EXPECT_EQ(c.status().message(), "deep.jsonl:1: metadata nested too deeply (more than 64 levels)");
  EXPECT_FALSE(::access(dir.file("out.cramlog").c_str(), F_OK) == 0);
}

// ---- item 3 ----

TEST(LogReliability, WriterRejectsNanPoseAndKeepsTheRest) {  // #14 item 3
  TempDir dir;
  const std::string path = dir.file("nan.cramlog");
  auto w = Writer::open(test_options(path), {});
  ASSERT_TRUE(w.is_ok());
  SymbolId robot = (*w)->symbol("Robot");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  (*w)->pose(robot, 1, {1, 2, 3}, Eigen::Quaterniond::Identity());
  (*w)->pose(robot, 2, {nan, 2, 3}, Eigen::Quaterniond::Identity());
  (*w)->pose(robot, 3, {1, 2, 3}, Eigen::Quaterniond(std::numeric_limits<double>::infinity(), 0, 0, 0));
  (*w)->pose(robot, 4, {4, 5, 6}, Eigen::Quaterniond::Identity());
  EXPECT_EQ((*w)->pose_term(Pose{{nan, 0, 0}, Eigen::Quaterniond::Identity()}), kNoTerm);
  ASSERT_TRUE((*w)->close().is_ok());
  EXPECT_EQ((*w)->stats().values_rejected, 3u);
  RecordingReporter reporter;
  ReadAll got = read_all(path, &reporter);
  ASSERT_EQ(got.events.size(), 2u);
  EXPECT_EQ(got.stats.integrity, Integrity::kComplete) << reasons(reporter);
}

TEST(LogReliability, ConvertRejectsNanPoseWithItsLine) {  // #14 item 3
  TempDir dir;
  std::istringstream in(
      "{\"type\":\"pose\",\"t\":1,\"frame\":\"Robot\",\"pose\":[1.0,2.0,3.0,1.0,0.0,0.0,0.0]}\n"
      "{\"type\":\"pose\",\"t\":2,\"frame\":\"Robot\",\"pose\":[{\"float\":\"nan\"},2.0,3.0,1.0,0.0,0.0,0.0]}"
      "\n");
  auto c = convert_jsonl(in, "nan.jsonl", dir.file("out.cramlog"), {});
  ASSERT_FALSE(c.is_ok());
  EXPECT_EQ(c.status().message(),
            "nan.jsonl:2:45: \"pose\": a component is NaN or infinite; a pose sample must be finite");
}

TEST(LogReliability, ReaderDropsANanPoseSampleAndCountsIt) {  // #14 item 3
  // A chunk that verifies but holds a pose whose x residual decodes to NaN (as a damaged residual
  // with a recomputed CRC would), between two good samples of another frame.
  std::vector<std::uint8_t> payload;
  std::vector<std::uint8_t> body;
  detail::ByteWriter b(body);
  b.varint(1);
  b.bytes("Robot", 5);
  add_record(payload, format::RecordType::kSymbolDef, body);
  auto pose_body = [](std::int64_t dt, double x) {
    std::vector<std::uint8_t> out;
    detail::ByteWriter p(out);
    p.svarint(dt);
    p.varint(1);
    for (double v : {x, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0})
      p.svarint(static_cast<std::int64_t>(detail::double_bits(v)));
    return out;
  };
  // Each sample is the first of its chunk (prediction 0), so the residual is the bit pattern.
  std::vector<std::uint8_t> file = raw_header("{}");
  add_record(payload, format::RecordType::kPoseSample, pose_body(10, 1.0));
  auto c0 = raw_chunk(payload, 0, 2);
  payload.clear();
  add_record(payload, format::RecordType::kPoseSample,
             pose_body(20, std::numeric_limits<double>::quiet_NaN()));
  auto c1 = raw_chunk(payload, 1, 1);
  payload.clear();
  add_record(payload, format::RecordType::kPoseSample, pose_body(30, 3.0));
  auto c2 = raw_chunk(payload, 2, 1);
  for (const auto* c : {&c0, &c1, &c2}) file.insert(file.end(), c->begin(), c->end());
  RecordingReporter reporter;
  ReadAll got = read_bytes_log(file, &reporter);
  ASSERT_TRUE(got.status.is_ok());
  EXPECT_EQ(got.events.size(), 2u);
  EXPECT_EQ(got.stats.values_rejected, 1u);
  EXPECT_EQ(got.stats.integrity, Integrity::kDamaged);
  EXPECT_TRUE(has_reason(reporter, "NaN or infinite")) << reasons(reporter);
}

// ---- item 4 ----

TEST(LogReliability, LogWithoutItsFirstChunkIsDamaged) {  // #14 item 4
  TempDir dir;
  SmallLog log = make_small_log(dir);
  RecordingReporter reporter;
  ReadAll got = read_bytes_log(without_chunk_bytes(log, 0, 1), &reporter);
  EXPECT_EQ(got.stats.integrity, Integrity::kDamaged);
  EXPECT_TRUE(has_reason(reporter, "chunk sequence: expected 0, found 1")) << reasons(reporter);
}

TEST(LogReliability, ForgedTrailerOffsetIsDamaged) {  // #14 item 4
  TempDir dir;
  SmallLog log = make_small_log(dir);
  for (std::uint64_t forged : {std::uint64_t{12345}, std::uint64_t{1} << 63}) {
    auto b = log.bytes;
    detail::store_u64(&b[b.size() - format::kTrailerSize], forged);
    RecordingReporter reporter;
    ReadAll got = read_bytes_log(b, &reporter);
    EXPECT_EQ(got.events, log.expected);
    EXPECT_EQ(got.stats.integrity, Integrity::kDamaged) << forged;
    EXPECT_TRUE(has_reason(reporter, "gives the summary offset " + std::to_string(forged)))
        << reasons(reporter);
  }
}

TEST(LogReliability, ForgedChunkRecordCountIsDamaged) {  // #14 item 4
  TempDir dir;
  SmallLog log = make_small_log(dir);
  auto b = log.bytes;
  const std::size_t c = log.chunk_offsets[1];
  detail::store_u32(&b[c + format::kChunkRecordCountOffset], 0xFFFFFFFFu);
  fix_chunk_header_crc(b, c);
  RecordingReporter reporter;
  ReadAll got = read_bytes_log(b, &reporter);
  EXPECT_EQ(got.events, log.expected);
  EXPECT_EQ(got.stats.integrity, Integrity::kDamaged);
  EXPECT_TRUE(has_reason(reporter, "its header says 4294967295 records")) << reasons(reporter);
}

TEST(LogReliability, SummaryIndexThatDoesNotMatchIsDamaged) {  // #14 item 4
  // Chunk 1 cut out and the later sequence numbers renumbered: only the summary can tell.
  TempDir dir;
  SmallLog log = make_small_log(dir);
  auto b = without_chunk_bytes(log, 1, 2);
  const std::uint64_t cut = log.chunk_offsets[2] - log.chunk_offsets[1];
  for (std::size_t k : {std::size_t{2}, std::size_t{3}}) {
    const std::size_t c = log.chunk_offsets[k] - cut;
    detail::store_u64(&b[c + format::kChunkSequenceOffset], k - 1);
    fix_chunk_header_crc(b, c);
  }
  detail::store_u64(&b[b.size() - format::kTrailerSize], log.chunk_offsets[3] - cut);
  RecordingReporter reporter;
  ReadAll got = read_bytes_log(b, &reporter);
  EXPECT_EQ(got.stats.integrity, Integrity::kDamaged);
  EXPECT_TRUE(has_reason(reporter, "does not match the file")) << reasons(reporter);
}

// ---- item 5 ----

TEST(LogReliability, ConcatenatedLogsAreNeverMixed) {  // #14 item 5
  TempDir dir;
  SmallLog a = make_small_log(dir, Compression::kZstd, {3, 4, 5});
  TempDir dir2;
  SmallLog b = make_small_log(dir2, Compression::kZstd, {2, 2});
  for (bool torn : {false, true}) {
    // `cat a b`, and a writer killed before its summary whose restart appended a new log.
    auto bytes = a.bytes;
    if (torn) bytes.resize(a.chunk_offsets[2]);
    bytes.insert(bytes.end(), b.bytes.begin(), b.bytes.end());
    RecordingReporter reporter;
    ReadAll got = read_bytes_log(bytes, &reporter);
    std::vector<std::string> expected = a.expected;
    if (torn) expected.resize(7);
    EXPECT_EQ(got.events, expected) << torn;
    EXPECT_EQ(got.stats.integrity, Integrity::kDamaged);
    EXPECT_TRUE(has_reason(reporter, "a second log (another file header) starts at byte " +
                                         std::to_string(torn ? a.chunk_offsets[2] : a.bytes.size())))
        << reasons(reporter);
  }
}

// ---- item 6 ----

TEST(LogReliability, RepeatedChunkIsReadOnce) {  // #14 item 6
  TempDir dir;
  SmallLog log = make_small_log(dir);
  auto b = log.bytes;
  std::vector<std::uint8_t> chunk1(b.begin() + static_cast<std::ptrdiff_t>(log.chunk_offsets[1]),
                                   b.begin() + static_cast<std::ptrdiff_t>(log.chunk_offsets[2]));
  b.insert(b.begin() + static_cast<std::ptrdiff_t>(log.chunk_offsets[2]), chunk1.begin(), chunk1.end());
  RecordingReporter reporter;
  ReadAll got = read_bytes_log(b, &reporter);
  EXPECT_EQ(got.events, log.expected);
  EXPECT_EQ(got.stats.integrity, Integrity::kDamaged);
  EXPECT_TRUE(has_reason(reporter, "chunk 1 at byte " + std::to_string(log.chunk_offsets[2]) +
                                       " repeats a chunk already read; dropped"))
      << reasons(reporter);
  EXPECT_FALSE(has_reason(reporter, "missing")) << reasons(reporter);
}

// ---- item 9 ----

TEST(LogReliability, LongNamesAreCutOnACharacterBoundary) {  // #14 item 9
  TempDir dir;
  const std::string path = dir.file("long.cramlog");
  auto w = Writer::open(test_options(path), {});
  ASSERT_TRUE(w.is_ok());
  const std::string name = std::string(format::kMaxSymbolBytes - 1, 'a') + "\xC3\xA9";  // é across the limit
  SymbolId s = (*w)->symbol(name);
  (*w)->annotation(s, name, 1);
  ASSERT_TRUE((*w)->close().is_ok());
  auto r = Reader::open(path);
  ASSERT_TRUE(r.is_ok());
  Record record;
  std::string annotation;
  while (*(*r)->next(record)) {
    if (auto* a = std::get_if<Annotation>(&record)) annotation = a->text;
  }
  EXPECT_EQ((*r)->symbol(s), name.substr(0, format::kMaxSymbolBytes - 1));
  EXPECT_EQ(annotation, name.substr(0, format::kMaxAnnotationBytes - 1));
}

// ---- item 14 ----

TEST(LogReliability, FifoIsRefusedWithoutBlocking) {  // #14 item 14
  TempDir dir;
  const std::string fifo = dir.file("pipe.cramlog");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  auto r = Reader::open(fifo);  // blocked forever in open() before the fix
  ASSERT_FALSE(r.is_ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(r.status().message(), fifo + ": not a log file: a FIFO, not a regular file");
  auto d = Reader::open(dir.path());
  ASSERT_FALSE(d.is_ok());
  EXPECT_EQ(d.status().code(), StatusCode::kInvalidArgument);
}

// ---- item 20 ----

TEST(LogReliability, ForgedHugeChunkBeforeIntactChunksIsDamageNotATornTail) {  // #14 item 20
  TempDir dir;
  SmallLog log = make_small_log(dir);
  auto b = log.bytes;
  const std::size_t c = log.chunk_offsets[1];
  // Chunk 1's header claims a 64 MiB payload (header CRC recomputed): its end is past EOF.
  detail::store_u32(&b[c + format::kChunkStoredLengthOffset], format::kMaxChunkPayload);
  fix_chunk_header_crc(b, c);
  RecordingReporter reporter;
  ReadAll got = read_bytes_log(b, &reporter);
  EXPECT_EQ(got.stats.integrity, Integrity::kDamaged);
  EXPECT_EQ(got.events, without_chunk(log, 1));
  EXPECT_TRUE(got.stats.has_summary);
  EXPECT_TRUE(has_reason(reporter, "past the end of the file, but intact data follows")) << reasons(reporter);
  EXPECT_EQ(reporter.truncations(), 0);
}

TEST(LogReliability, TornLastChunkIsStillATornTail) {  // #14 item 20 (the case that must not change)
  TempDir dir;
  SmallLog log = make_small_log(dir);
  auto b = log.bytes;
  b.resize(log.chunk_offsets[2] + format::kChunkHeaderSize + 3);
  RecordingReporter reporter;
  ReadAll got = read_bytes_log(b, &reporter);
  EXPECT_EQ(got.stats.integrity, Integrity::kTruncated) << reasons(reporter);
  EXPECT_EQ(reporter.corruptions(), 0);
}

// ---- item 21 ----

TEST(LogReliability, DurationOfExtremeTimesDoesNotOverflow) {  // #14 item 21
  LogInfo info;
  info.stats.events = 2;
  info.stats.first_time = std::numeric_limits<TimeNs>::min();
  info.stats.last_time = std::numeric_limits<TimeNs>::max();
  EXPECT_EQ(info.duration(), std::numeric_limits<std::uint64_t>::max());
  info.stats.first_time = -7;
  info.stats.last_time = 0;
  EXPECT_EQ(info.duration(), 7u);
}

std::string convert_error(const std::string& jsonl) {
  TempDir dir;
  std::istringstream in(jsonl);
  auto c = convert_jsonl(in, "in.jsonl", dir.file("out.cramlog"), {});
  return c.is_ok() ? "ok" : c.status().message();
}

TEST(LogReliability, ConvertRejectsIdZeroOverflowAndDuplicateKeys) {  // #14 item 21
  // Each is file:line:column, the column of the value (or of the repeated key), 1-based.
  EXPECT_EQ(convert_error(
                "{\"type\":\"task_begin\",\"t\":1,\"task\":0,\"parent\":0,\"name\":\"a\",\"goal\":null}\n"),
            "in.jsonl:1:35: \"task\" must not be 0 (0 means none)");
  EXPECT_EQ(convert_error("{\"type\":\"designator_equate\",\"t\":1,\"designator\":2,\"previous\":0}\n"),
            "in.jsonl:1:61: \"previous\" must not be 0 (0 means none)");
  // Out of range below and above are refused alike: below -2^63 (no field holds it) before parsing,
  // above 2^63-1 where the field is an int64 (a term integer, a time).
  EXPECT_EQ(convert_error("{\"type\":\"fluent\",\"t\":1,\"fluent\":\"f\",\"value\":-9223372036854775809}\n"),
            "in.jsonl:1:45: integer -9223372036854775809 is out of range");
  EXPECT_EQ(convert_error("{\"type\":\"fluent\",\"t\":1,\"fluent\":\"f\",\"value\":9223372036854775808}\n"),
            "in.jsonl:1:45: \"value\": integer 9223372036854775808 is out of range");
  EXPECT_EQ(convert_error("{\"type\":\"fluent\",\"t\":1,\"fluent\":\"f\",\"value\":18446744073709551616}\n"),
            "in.jsonl:1:45: integer 18446744073709551616 is out of range");
  EXPECT_EQ(convert_error("{\"type\":\"event\",\"t\":9223372036854775808,\"event\":\"E\"}\n"),
            "in.jsonl:1:21: \"t\": integer 9223372036854775808 is out of range");
  EXPECT_EQ(convert_error("{\"type\":\"event\",\"t\":-9223372036854775809,\"event\":\"E\"}\n"),
            "in.jsonl:1:21: integer -9223372036854775809 is out of range");
  EXPECT_EQ(convert_error("{\"type\":\"fluent\",\"t\":1,\"fluent\":\"f\",\"value\":-9223372036854775808}\n"),
            "ok");
  EXPECT_EQ(convert_error("{\"type\":\"fluent\",\"t\":1,\"fluent\":\"f\",\"value\":9223372036854775807}\n"),
            "ok");
  EXPECT_EQ(convert_error(
                "{\"type\":\"task_status\",\"t\":1,\"task\":18446744073709551615,\"status\":\"Active\"}\n"),
            "ok");
  // Long fractions and exponents are floats, not integers out of range.
  EXPECT_EQ(
      convert_error("{\"type\":\"fluent\",\"t\":1,\"fluent\":\"f\",\"value\":0.123456789012345678901234}\n"),
      "ok");
  EXPECT_EQ(
      convert_error("{\"type\":\"fluent\",\"t\":1,\"fluent\":\"f\",\"value\":1e-00000000000000000000030}\n"),
      "ok");
  EXPECT_EQ(convert_error("\n{\"type\":\"fluent\",\"t\":1,\"t\":2,\"fluent\":\"f\",\"value\":1}\n"),
            "in.jsonl:2:24: duplicate key \"t\"");
  EXPECT_EQ(
      convert_error("{\"type\":\"event\",\"t\":1,\"event\":{\"functor\":\"F\",\"args\":[],\"args\":[1]}}\n"),
      "in.jsonl:1:56: duplicate key \"args\"");
  // A key escaped differently is the same key; inside a list, the element's own object counts.
  EXPECT_EQ(convert_error("{\"type\":\"event\",\"t\":1,\"\\u0074\":2,\"event\":\"E\"}\n"),
            "in.jsonl:1:23: duplicate key \"t\"");
  EXPECT_EQ(
      convert_error("{\"type\":\"failure\",\"t\":1,\"failure\":1,\"task\":0,\"class\":\"C\",\"attributes\":"
                    "[{\"name\":\"a\",\"value\":1},{\"name\":\"b\",\"name\":\"c\",\"value\":2}]}\n"),
      "in.jsonl:1:107: duplicate key \"name\"");
  EXPECT_EQ(
      convert_error("{\"type\":\"failure\",\"t\":1,\"failure\":1,\"task\":0,\"class\":\"C\",\"attributes\":"
                    "[{\"name\":\"a\",\"value\":1},{\"name\":7,\"value\":2}]}\n"),
      "in.jsonl:1:103: \"attributes\"[1].\"name\" must be a string");
  EXPECT_EQ(convert_error("{\"type\":\"event\",\"t\":1,\"event\":\"E\",}\n"),
            "in.jsonl:1:35: not valid JSON");
}

}  // namespace
}  // namespace cramq::log::testing
