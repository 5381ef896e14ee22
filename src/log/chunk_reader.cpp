// The chunk reader (chunk_reader.h). The rule that makes damage handling safe: no number read from the
// file is used before the CRC that covers it verified; a length that has not verified is never used to
// seek or allocate. What is not a verifying chunk is damage, except at the very end of the file (a torn
// tail), and even a chunk header whose payload runs past the end is a torn tail only when nothing
// intact follows it.
#include "chunk_reader.h"

#include <zstd.h>

#include <algorithm>
#include <cstring>
#include <unordered_set>

#include "bytes.h"
#include "crc32c.h"
#include "json_scan.h"
#include "record_codec.h"

namespace cramq::log::detail {
namespace {

constexpr std::size_t kScanBlock = 64u << 10;

std::string at(std::uint64_t offset) {
  return "byte " + std::to_string(offset);
}

}  // namespace

enum class ChunkReader::Check {
  kOk,
  kTruncatedHeader,
  kTruncatedPayload,
  kBadSync,
  kBadHeaderCrc,
  kBadLength,
  kBadPayloadCrc
};

namespace {

const char* check_reason(int c) {
  static const char* const kReasons[] = {"ok",
                                         "file ends inside a chunk header",
                                         "file ends inside a chunk",
                                         "no chunk sync marker",
                                         "chunk header CRC mismatch",
                                         "chunk length out of range",
                                         "chunk payload CRC mismatch"};
  return kReasons[c];
}

}  // namespace

// What a scan forward from damage found first.
struct ChunkReader::Found {
  enum Kind { kNothing, kChunk, kTruncated, kLog } kind = kNothing;
  std::uint64_t offset = 0;
  ChunkHeader header;  // kChunk: its payload is in stored_
  Check check = Check::kOk;
};

void DamageLog::corruption(std::uint64_t offset, std::uint64_t bytes, const std::string& reason) {
  stats_.integrity = Integrity::kDamaged;
  stats_.bytes_dropped += bytes;
  if (reporter_ != nullptr) reporter_->corruption(offset, bytes, reason);
}

void DamageLog::truncated(std::uint64_t offset, const std::string& reason) {
  truncated_ = true;
  if (stats_.integrity == Integrity::kComplete) stats_.integrity = Integrity::kTruncated;
  if (reporter_ != nullptr) reporter_->truncated(offset, reason);
}

Status read_file_header(ByteSource& source, const std::string& name, EpisodeHeader& header,
                        std::uint64_t& end) {
  const std::uint64_t size = source.size();
  auto not_log = [&](const std::string& why) {
    return Status::corruption(name + ": not a cramq log: " + why);
  };
  if (size == 0) return not_log("empty file");
  std::uint8_t fixed[format::kHeaderFixedSize];
  auto have = static_cast<std::size_t>(std::min<std::uint64_t>(size, sizeof fixed));
  CRAMQ_RETURN_IF_ERROR(source.read(0, fixed, have));
  std::size_t magic_have = std::min(have, format::kFileMagic.size());
  if (!std::equal(fixed, fixed + magic_have, format::kFileMagic.begin())) return not_log("bad magic");
  if (have < sizeof fixed) return not_log("file ends inside the header (" + std::to_string(size) + " bytes)");
  header.format_major = load_u16(fixed + format::kHeaderMajorOffset);
  header.format_minor = load_u16(fixed + format::kHeaderMinorOffset);
  if (header.format_major > format::kMajorVersion) {
    return Status::not_supported(name + ": log format version " + std::to_string(header.format_major) + "." +
                                 std::to_string(header.format_minor) + " is newer than this reader (" +
                                 std::to_string(format::kMajorVersion) + "." +
                                 std::to_string(format::kMinorVersion) + "); upgrade cramq");
  }
  if (header.format_major == 0) return not_log("format version 0");
  std::copy(fixed + format::kHeaderUuidOffset, fixed + format::kHeaderUuidOffset + 16, header.uuid.begin());
  header.wall_clock_start_ns = static_cast<std::int64_t>(load_u64(fixed + format::kHeaderWallClockOffset));
  std::uint32_t meta_len = load_u32(fixed + format::kHeaderMetadataLengthOffset);
  if (meta_len > format::kMaxMetadataBytes) {
    return Status::corruption(name + ": " + at(format::kHeaderMetadataLengthOffset) +
                              ": header metadata length " + std::to_string(meta_len) + " is out of range");
  }
  std::uint64_t header_end = format::kHeaderFixedSize + meta_len + format::kHeaderCrcSize;
  if (header_end > size) {
    return Status::corruption(name + ": file ends inside the header (" + std::to_string(size) + " of " +
                              std::to_string(header_end) + " bytes)");
  }
  std::vector<std::uint8_t> rest(meta_len + format::kHeaderCrcSize);
  CRAMQ_RETURN_IF_ERROR(source.read(format::kHeaderFixedSize, rest.data(), rest.size()));
  std::uint32_t crc = crc32c(fixed, sizeof fixed);
  crc = crc32c_extend(crc, rest.data(), meta_len);
  if (crc != load_u32(rest.data() + meta_len)) {
    return Status::corruption(name + ": " + at(format::kHeaderFixedSize + meta_len) +
                              ": header CRC mismatch");
  }
  header.metadata_json.assign(reinterpret_cast<const char*>(rest.data()), meta_len);
  // #14 item 1: every tool that shows the metadata walks its tree recursively.
  if (json_depth(header.metadata_json, kMaxMetadataDepth) > kMaxMetadataDepth) {
    return Status::corruption(name + ": " + at(format::kHeaderFixedSize) +
                              ": metadata nested too deeply (more than " + std::to_string(kMaxMetadataDepth) +
                              " levels)");
  }
  end = header_end;
  return Status::ok();
}

ChunkReader::ChunkReader(ByteSource& source, std::uint64_t first_chunk, ReadStats& stats, DamageLog& damage)
    : source_(source),
      stats_(stats),
      damage_(damage),
      pos_(first_chunk),
      type_counts_(format::kLastKnownType + 1) {}

ChunkReader::~ChunkReader() {
  if (dctx_ != nullptr) ZSTD_freeDCtx(dctx_);
}

Result<bool> ChunkReader::next(Chunk& chunk) {
  while (!done_) {
    bool got = false;
    Status s = advance(chunk, got);
    if (!s.is_ok()) {
      done_ = true;
      return s;
    }
    if (got) return true;
  }
  return false;
}

Status ChunkReader::advance(Chunk& chunk, bool& got) {
  const std::uint64_t size = source_.size();
  if (pos_ >= size) return finish();
  if (header_at(pos_)) {
    second_log(pos_);
    return finish();
  }
  ChunkHeader h;
  Check c = check_chunk(pos_, h);
  if (c == Check::kOk) return use_chunk(h, chunk, got);
  std::string tail = std::string(check_reason(static_cast<int>(c))) + " (chunk at " + at(pos_) +
                     ", file has " + std::to_string(size) + " bytes)";
  if (c == Check::kTruncatedHeader) {
    std::uint8_t buf[format::kChunkSync.size()];
    auto k = static_cast<std::size_t>(std::min<std::uint64_t>(size - pos_, sizeof buf));
    CRAMQ_RETURN_IF_ERROR(source_.read(pos_, buf, k));
    if (std::equal(buf, buf + k, format::kChunkSync.begin())) {
      damage_.truncated(pos_, tail);
      pos_ = size;
      return finish();
    }
  }
  // Not a chunk: what follows decides whether this is a torn tail or damage (#14 item 20: a header
  // whose length runs past the end is a torn tail only when nothing intact follows it).
  auto found = scan(pos_ + 1);
  if (!found) return found.status();
  const std::uint64_t from = pos_;
  if (c == Check::kTruncatedPayload && found->kind != Found::kChunk && found->kind != Found::kLog) {
    damage_.truncated(from, tail);
    pos_ = size;
    return finish();
  }
  std::string reason = c == Check::kTruncatedPayload
                           ? "chunk at " + at(from) + " claims " + std::to_string(h.stored) +
                                 " payload bytes, past the end of the file, but intact data follows"
                           : std::string(check_reason(static_cast<int>(c))) + " at " + at(from);
  switch (found->kind) {
    case Found::kChunk:
      damage_.corruption(from, found->offset - from, reason);
      resynced_ = true;
      return use_chunk(found->header, chunk, got);
    case Found::kLog:
      damage_.corruption(from, found->offset - from, reason);
      second_log(found->offset);
      return finish();
    case Found::kTruncated:
      damage_.corruption(from, found->offset - from, reason);
      damage_.truncated(found->offset, std::string(check_reason(static_cast<int>(found->check))) +
                                           " (chunk at " + at(found->offset) + ")");
      break;
    case Found::kNothing:
      damage_.corruption(from, size - from, reason + "; no intact chunk after it");
      break;
  }
  pos_ = size;
  return finish();
}

Status ChunkReader::finish() {
  done_ = true;
  if (!stats_.has_summary && !damage_.truncation_reported()) {
    damage_.truncated(source_.size(), "no summary at the end of the file (the writer did not close the log)");
  }
  return Status::ok();
}

// #14 item 5: `cat a.cramlog b.cramlog`, or a restarted writer appending to the same path. The second
// log's ids mean other things (its own symbol and term tables), so its records are never mixed into
// this episode; docs/log-format.md says how to read it on its own.
void ChunkReader::second_log(std::uint64_t offset) {
  const std::uint64_t size = source_.size();
  damage_.corruption(offset, size - offset,
                     "a second log (another file header) starts at " + at(offset) +
                         "; it is not part of this episode and was skipped (cut the file there to read it)");
  pos_ = size;
}

ChunkReader::Check ChunkReader::check_chunk(std::uint64_t offset, ChunkHeader& h) {
  const std::uint64_t size = source_.size();
  std::uint8_t b[format::kChunkHeaderSize];
  if (size - offset < sizeof b) return Check::kTruncatedHeader;
  if (!source_.read(offset, b, sizeof b).is_ok()) return Check::kTruncatedHeader;
  if (!std::equal(format::kChunkSync.begin(), format::kChunkSync.end(), b)) return Check::kBadSync;
  if (crc32c(b, format::kChunkHeaderCrcOffset) != load_u32(b + format::kChunkHeaderCrcOffset)) {
    return Check::kBadHeaderCrc;
  }
  h.offset = offset;
  h.type = b[format::kChunkTypeOffset];
  h.compression = b[format::kChunkCompressionOffset];
  h.stored = load_u32(b + format::kChunkStoredLengthOffset);
  h.uncompressed = load_u32(b + format::kChunkUncompressedLengthOffset);
  h.records = load_u32(b + format::kChunkRecordCountOffset);
  h.sequence = load_u64(b + format::kChunkSequenceOffset);
  h.payload_crc = load_u32(b + format::kChunkPayloadCrcOffset);
  if (h.stored > format::kMaxChunkPayload || h.uncompressed > format::kMaxChunkPayload)
    return Check::kBadLength;
  if (size - offset - sizeof b < h.stored) return Check::kTruncatedPayload;
  stored_.resize(h.stored);
  if (!source_.read(offset + sizeof b, stored_.data(), h.stored).is_ok()) return Check::kTruncatedPayload;
  if (crc32c(stored_.data(), stored_.size()) != h.payload_crc) return Check::kBadPayloadCrc;
  return Check::kOk;
}

// A file header that verifies (magic, length in range, CRC) at `offset`.
bool ChunkReader::header_at(std::uint64_t offset) {
  const std::uint64_t size = source_.size();
  std::uint8_t fixed[format::kHeaderFixedSize];
  if (size - offset < sizeof fixed + format::kHeaderCrcSize) return false;
  if (!source_.read(offset, fixed, format::kFileMagic.size()).is_ok()) return false;
  if (!std::equal(format::kFileMagic.begin(), format::kFileMagic.end(), fixed)) return false;
  if (!source_.read(offset, fixed, sizeof fixed).is_ok()) return false;
  std::uint32_t meta_len = load_u32(fixed + format::kHeaderMetadataLengthOffset);
  if (meta_len > format::kMaxMetadataBytes ||
      size - offset - sizeof fixed - format::kHeaderCrcSize < meta_len) {
    return false;
  }
  std::vector<std::uint8_t> rest(meta_len + format::kHeaderCrcSize);
  if (!source_.read(offset + sizeof fixed, rest.data(), rest.size()).is_ok()) return false;
  std::uint32_t crc = crc32c_extend(crc32c(fixed, sizeof fixed), rest.data(), meta_len);
  return crc == load_u32(rest.data() + meta_len);
}

// Scans forward from `from` byte by byte for a verifying chunk or file header.
Result<ChunkReader::Found> ChunkReader::scan(std::uint64_t from) {
  const std::uint64_t size = source_.size();
  const std::size_t marker = format::kChunkSync.size();
  static_assert(format::kChunkSync.size() == format::kFileMagic.size());
  std::vector<std::uint8_t> block;
  std::uint64_t pos = from;
  while (pos < size) {
    auto n = static_cast<std::size_t>(std::min<std::uint64_t>(kScanBlock + marker - 1, size - pos));
    block.resize(n);
    CRAMQ_RETURN_IF_ERROR(source_.read(pos, block.data(), n));
    for (std::size_t i = 0; i < n; ++i) {
      const bool sync = block[i] == format::kChunkSync[0];
      const bool magic = block[i] == format::kFileMagic[0];
      if (!sync && !magic) continue;
      std::size_t k = std::min(marker, n - i);
      const auto* start = block.data() + i;
      Found f;
      f.offset = pos + i;
      if (magic && k == marker && std::equal(start, start + k, format::kFileMagic.begin())) {
        if (header_at(f.offset)) {
          f.kind = Found::kLog;
          return f;
        }
        continue;
      }
      if (!sync || !std::equal(start, start + k, format::kChunkSync.begin())) continue;
      f.check = check_chunk(f.offset, f.header);
      if (f.check == Check::kOk) {
        f.kind = Found::kChunk;
        return f;
      }
      if (f.check == Check::kTruncatedPayload || f.check == Check::kTruncatedHeader) {
        f.kind = Found::kTruncated;
        return f;
      }
    }
    if (n <= marker - 1) break;
    pos += n - (marker - 1);
  }
  return Found{};
}

Status ChunkReader::use_chunk(const ChunkHeader& h, Chunk& chunk, bool& got) {
  pos_ = h.end();
  const bool resynced = resynced_;
  resynced_ = false;
  // #14 item 6: a repeated chunk (a copy, a replayed write) is read once.
  if (!seen_.insert(h.sequence).second) {
    ++stats_.chunks_dropped;
    damage_.corruption(h.offset, h.end() - h.offset,
                       "chunk " + std::to_string(h.sequence) + " at " + at(h.offset) +
                           " repeats a chunk already read; dropped");
    return Status::ok();
  }
  // #14 items 4 and 6: the first chunk is 0, and each one follows the previous. After a resync the
  // skipped bytes were already reported (they held the missing chunks).
  if (h.sequence != expected_sequence_ && !resynced) {
    damage_.corruption(h.offset, 0,
                       "chunk sequence: expected " + std::to_string(expected_sequence_) + ", found " +
                           std::to_string(h.sequence) +
                           (h.sequence > expected_sequence_ ? ": chunks are missing before "
                                                            : ": chunks are out of order at ") +
                           at(h.offset));
  }
  expected_sequence_ = h.sequence + 1;
  if (h.type != static_cast<std::uint8_t>(format::ChunkType::kRecords) &&
      h.type != static_cast<std::uint8_t>(format::ChunkType::kSummary)) {
    return Status::ok();  // a chunk type of a newer minor version: skipped whole
  }
  const std::uint8_t* data = stored_.data();
  std::size_t len = stored_.size();
  if (h.compression == static_cast<std::uint8_t>(format::ChunkCompression::kZstd)) {
    if (dctx_ == nullptr) dctx_ = ZSTD_createDCtx();
    payload_.resize(h.uncompressed);
    std::size_t n =
        ZSTD_decompressDCtx(dctx_, payload_.data(), payload_.size(), stored_.data(), stored_.size());
    if (ZSTD_isError(n) || n != h.uncompressed) {
      ++stats_.chunks_dropped;
      damage_.corruption(h.offset, h.end() - h.offset,
                         "chunk " + std::to_string(h.sequence) + " does not decompress" +
                             (ZSTD_isError(n) ? std::string(": ") + ZSTD_getErrorName(n) : std::string()));
      return Status::ok();
    }
    data = payload_.data();
    len = n;
  } else if (h.compression != static_cast<std::uint8_t>(format::ChunkCompression::kNone)) {
    ++stats_.chunks_dropped;
    damage_.corruption(
        h.offset, h.end() - h.offset,
        "chunk " + std::to_string(h.sequence) + ": unknown compression " + std::to_string(h.compression));
    return Status::ok();
  }
  if (h.type == static_cast<std::uint8_t>(format::ChunkType::kSummary)) return use_summary(h, data, len);
  ++stats_.chunks_read;
  stats_.bytes_uncompressed += len;
  count_records(h, data, len);
  index_.push_back(h.offset);
  chunk.header = h;
  chunk.data = data;
  chunk.size = len;
  got = true;
  return Status::ok();
}

// #14 item 4: the record count in a chunk header is checked against the payload (the records' own
// framing: type and length varints), and counted by type for the summary check.
void ChunkReader::count_records(const ChunkHeader& h, const std::uint8_t* data, std::size_t len) {
  ByteReader r(data, len);
  std::uint64_t n = 0;
  RecordFrame frame;
  while (r.remaining() > 0) {
    if (!read_record_frame(r, frame)) return;  // malformed: the record decoder reports it
    if (frame.type < type_counts_.size()) ++type_counts_[frame.type];
    ++n;
  }
  if (n != h.records) {
    damage_.corruption(h.offset, 0,
                       "chunk " + std::to_string(h.sequence) + " at " + at(h.offset) + ": its header says " +
                           std::to_string(h.records) + " records, its payload holds " + std::to_string(n));
  }
}

Status ChunkReader::use_summary(const ChunkHeader& h, const std::uint8_t* data, std::size_t len) {
  ByteReader r(data, len);
  std::vector<std::uint64_t> counts(type_counts_.size());
  std::uint64_t types = r.varint();
  for (std::uint64_t i = 0; i < types && r.ok(); ++i) {
    std::uint64_t type = r.varint();
    std::uint64_t n = r.varint();
    if (type < counts.size()) counts[type] = n;  // newer types: not checked
  }
  // The symbol and term counts are not checked: a definition interned while the log closes may be
  // counted without being written, which loses nothing.
  (void)r.varint();
  (void)r.varint();
  std::uint64_t entries = r.varint();
  std::vector<std::uint64_t> index;
  for (std::uint64_t i = 0; i < entries && r.ok(); ++i) {
    index.push_back(r.varint());
    (void)r.varint();  // records
    (void)r.svarint();
    (void)r.svarint();
  }
  if (!r.ok()) {
    damage_.corruption(h.offset, h.end() - h.offset, "malformed summary at " + at(h.offset));
    return Status::ok();
  }
  stats_.has_summary = true;
  const std::uint64_t size = source_.size();
  std::uint8_t t[format::kTrailerSize];
  auto k = static_cast<std::size_t>(std::min<std::uint64_t>(size - pos_, sizeof t));
  CRAMQ_RETURN_IF_ERROR(source_.read(pos_, t, k));
  if (k == sizeof t && std::equal(format::kTrailerMagic.begin(), format::kTrailerMagic.end(), t + 8)) {
    // #14 item 4: the trailer's offset is what a seeking reader trusts; it must name this summary.
    // (After damage that moved bytes it is stale, and the damage is already reported.)
    std::uint64_t offset = load_u64(t);
    if (offset != h.offset && stats_.integrity == Integrity::kComplete) {
      damage_.corruption(pos_, 0,
                         "the trailer at " + at(pos_) + " gives the summary offset " +
                             std::to_string(offset) + ", but the summary is at " + at(h.offset));
    }
    pos_ += sizeof t;
  } else if (k < sizeof t && (k <= 8 || std::equal(t + 8, t + k, format::kTrailerMagic.begin()))) {
    stats_.has_summary = false;
    damage_.truncated(pos_, "file ends inside the trailer");
    pos_ = size;
    return finish();
  }
  // #14 item 4: the summary describes the chunks; after damage they differ anyway (already reported).
  if (stats_.integrity != Integrity::kComplete) return Status::ok();
  std::string mismatch;
  if (index.size() != index_.size()) {
    mismatch = "its chunk index lists " + std::to_string(index.size()) + " chunks, " +
               std::to_string(index_.size()) + " were read";
  } else {
    for (std::size_t i = 0; i < index.size() && mismatch.empty(); ++i) {
      // Offsets only: a record count is checked against its chunk's payload (count_records), and
      // a newer writer may count records this reader does not know.
      if (index[i] != index_[i]) {
        mismatch = "its chunk index entry " + std::to_string(i) + " is at " + at(index[i]) +
                   ", the chunk read is at " + at(index_[i]);
      }
    }
  }
  for (std::size_t type = format::kFirstEventType; type < counts.size() && mismatch.empty(); ++type) {
    if (counts[type] != type_counts_[type]) {
      mismatch = "it counts " + std::to_string(counts[type]) + " records of type " + std::to_string(type) +
                 ", the chunks hold " + std::to_string(type_counts_[type]);
    }
  }
  if (!mismatch.empty()) {
    damage_.corruption(h.offset, 0,
                       "the summary at " + at(h.offset) + " does not match the file: " + mismatch);
  }
  return Status::ok();
}

}  // namespace cramq::log::detail
