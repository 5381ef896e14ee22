#include "chunk_builder.h"

#include <zstd.h>

#include <algorithm>
#include <utility>

#include "bytes.h"
#include "crc32c.h"
#include "record_codec.h"

namespace cramq::log::detail {

using format::ChunkType;

ChunkBuilder::ChunkBuilder(Sink& sink, bool zstd, int zstd_level, std::size_t chunk_bytes,
                           std::function<void(std::uint64_t)> chunk_written)
    : sink_(sink),
      zstd_(zstd),
      zstd_level_(zstd_level),
      chunk_bytes_(chunk_bytes),
      chunk_written_(std::move(chunk_written)) {
  if (zstd_) cctx_ = ZSTD_createCCtx();
  payload_.reserve(chunk_bytes_ + format::kMaxRecordBody);
}

ChunkBuilder::~ChunkBuilder() {
  if (cctx_ != nullptr) ZSTD_freeCCtx(cctx_);
}

Status ChunkBuilder::make_room() {
  if (payload_.size() >= chunk_bytes_) return finish();
  return Status::ok();
}

void ChunkBuilder::append(format::RecordType type, bool is_event, TimeNs t) {
  append_record(payload_, type, body_.data(), body_.size());
  ++records_;
  (void)is_event;
  (void)t;
}

std::int64_t ChunkBuilder::event_delta(TimeNs t) {
  // Wrapping subtraction: times are arbitrary int64 and the reader adds the delta back modulo 2^64.
  auto delta = static_cast<std::int64_t>(static_cast<std::uint64_t>(t) - static_cast<std::uint64_t>(prev_t_));
  prev_t_ = t;
  if (!has_events_) {
    t_min_ = t_max_ = t;
    has_events_ = true;
  } else {
    t_min_ = std::min(t_min_, t);
    t_max_ = std::max(t_max_, t);
  }
  return delta;
}

Status ChunkBuilder::finish() {
  if (records_ == 0) return Status::ok();
  Status s = emit(ChunkType::kRecords, payload_, records_, has_events_ ? t_min_ : 0, has_events_ ? t_max_ : 0,
                  zstd_);
  payload_.clear();
  records_ = 0;
  prev_t_ = 0;
  has_events_ = false;
  poses_.clear();
  return s;
}

Status ChunkBuilder::emit(ChunkType type, const std::vector<std::uint8_t>& payload, std::uint32_t records,
                          TimeNs t_min, TimeNs t_max, bool allow_compression) {
  const std::uint8_t* stored = payload.data();
  std::size_t stored_size = payload.size();
  auto compression = format::ChunkCompression::kNone;
  if (allow_compression && cctx_ != nullptr && !payload.empty()) {
    compressed_.resize(ZSTD_compressBound(payload.size()));
    std::size_t n = ZSTD_compressCCtx(cctx_, compressed_.data(), compressed_.size(), payload.data(),
                                      payload.size(), zstd_level_);
    // Stored raw when zstd does not help (tiny chunks): the reader then skips decompression.
    if (!ZSTD_isError(n) && n < payload.size()) {
      stored = compressed_.data();
      stored_size = n;
      compression = format::ChunkCompression::kZstd;
    }
  }
  std::uint8_t header[format::kChunkHeaderSize] = {};
  std::copy(format::kChunkSync.begin(), format::kChunkSync.end(), header);
  header[format::kChunkTypeOffset] = static_cast<std::uint8_t>(type);
  header[format::kChunkCompressionOffset] = static_cast<std::uint8_t>(compression);
  store_u16(header + format::kChunkFlagsOffset, 0);
  store_u32(header + format::kChunkStoredLengthOffset, static_cast<std::uint32_t>(stored_size));
  store_u32(header + format::kChunkUncompressedLengthOffset, static_cast<std::uint32_t>(payload.size()));
  store_u32(header + format::kChunkRecordCountOffset, records);
  store_u64(header + format::kChunkSequenceOffset, sequence_);
  store_u64(header + format::kChunkTimeMinOffset, static_cast<std::uint64_t>(t_min));
  store_u64(header + format::kChunkTimeMaxOffset, static_cast<std::uint64_t>(t_max));
  store_u32(header + format::kChunkPayloadCrcOffset, crc32c(stored, stored_size));
  store_u32(header + format::kChunkHeaderCrcOffset, crc32c(header, format::kChunkHeaderCrcOffset));
  std::uint64_t offset = sink_.offset();
  CRAMQ_RETURN_IF_ERROR(sink_.write(header, sizeof header));
  CRAMQ_RETURN_IF_ERROR(sink_.write(stored, stored_size));
  ++sequence_;
  if (type == ChunkType::kRecords) {
    bytes_uncompressed_ += payload.size();
    index_.push_back({offset, records, t_min, t_max});
    if (chunk_written_) chunk_written_(index_.size());
  }
  return Status::ok();
}

Status ChunkBuilder::write_summary(const SummaryCounts& counts) {
  CRAMQ_RETURN_IF_ERROR(finish());
  std::vector<std::uint8_t> payload;
  ByteWriter w(payload);
  // Layout: docs/log-format.md, "Summary and trailer".
  std::uint64_t types = 0;
  for (std::uint64_t c : counts.by_type) types += c != 0 ? 1 : 0;
  w.varint(types);
  for (std::size_t i = 0; i < counts.by_type.size(); ++i) {
    if (counts.by_type[i] == 0) continue;
    w.varint(i);
    w.varint(counts.by_type[i]);
  }
  w.varint(counts.symbols);
  w.varint(counts.terms);
  w.varint(index_.size());
  for (const ChunkIndexEntry& e : index_) {
    w.varint(e.offset);
    w.varint(e.records);
    w.svarint(e.t_min);
    w.svarint(e.t_max);
  }
  std::uint64_t summary_offset = sink_.offset();
  CRAMQ_RETURN_IF_ERROR(emit(ChunkType::kSummary, payload, 0, 0, 0, false));
  std::uint8_t trailer[format::kTrailerSize];
  store_u64(trailer, summary_offset);
  std::copy(format::kTrailerMagic.begin(), format::kTrailerMagic.end(), trailer + 8);
  return sink_.write(trailer, sizeof trailer);
}

}  // namespace cramq::log::detail
