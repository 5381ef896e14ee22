// Builds the chunks of a log (docs/log-format.md, "Chunks"): collects encoded records, closes a chunk
// when its payload reaches the configured size or on finish(), compresses with zstd when that makes it
// smaller, checksums, writes through a Sink, and keeps the chunk index for the summary.
// Internal to cramq_log; used by the writer's background thread only (not thread-safe).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "cramq/core/status.h"
#include "cramq/core/time.h"
#include "cramq/log/format.h"
#include "file_sink.h"
#include "pose_codec.h"

struct ZSTD_CCtx_s;

namespace cramq::log::detail {

struct ChunkIndexEntry {
  std::uint64_t offset = 0;
  std::uint64_t records = 0;
  TimeNs t_min = 0;
  TimeNs t_max = 0;
};

struct SummaryCounts {
  std::array<std::uint64_t, format::kLastKnownType + 1> by_type{};
  std::uint64_t symbols = 0;
  std::uint64_t terms = 0;
};

class ChunkBuilder {
 public:
  // `chunk_written` (may be empty) is called after each record chunk reached the sink, with the number
  // of record chunks written so far.
  ChunkBuilder(Sink& sink, bool zstd, int zstd_level, std::size_t chunk_bytes,
               std::function<void(std::uint64_t)> chunk_written = {});
  ~ChunkBuilder();
  ChunkBuilder(const ChunkBuilder&) = delete;
  ChunkBuilder& operator=(const ChunkBuilder&) = delete;

  // Closes the current chunk first when it is full. Call before encoding each record, because the
  // event time delta and pose prediction restart in a new chunk.
  Status make_room();
  // Scratch for one record body; cleared by body().
  std::vector<std::uint8_t>& body() {
    body_.clear();
    return body_;
  }
  // Appends the record whose body is in body(). `t` is the event time (ignored for definitions).
  void append(format::RecordType type, bool is_event, TimeNs t);
  // The delta of `t` against the previous event of this chunk; updates the chunk's time range.
  std::int64_t event_delta(TimeNs t);
  PoseHistories& poses() { return poses_; }

  // Writes the current chunk if it has records.
  Status finish();
  // Writes the summary chunk and the trailer (finish() first).
  Status write_summary(const SummaryCounts& counts);

  std::uint64_t chunks() const { return index_.size(); }
  std::uint64_t bytes_uncompressed() const { return bytes_uncompressed_; }

 private:
  Status emit(format::ChunkType type, const std::vector<std::uint8_t>& payload, std::uint32_t records,
              TimeNs t_min, TimeNs t_max, bool allow_compression);

  Sink& sink_;
  bool zstd_;
  int zstd_level_;
  std::size_t chunk_bytes_;
  std::function<void(std::uint64_t)> chunk_written_;
  ZSTD_CCtx_s* cctx_ = nullptr;
  std::vector<std::uint8_t> payload_;
  std::vector<std::uint8_t> body_;
  std::vector<std::uint8_t> compressed_;
  std::uint32_t records_ = 0;
  TimeNs prev_t_ = 0;
  TimeNs t_min_ = 0;
  TimeNs t_max_ = 0;
  bool has_events_ = false;
  PoseHistories poses_;
  std::uint64_t sequence_ = 0;
  std::uint64_t bytes_uncompressed_ = 0;
  std::vector<ChunkIndexEntry> index_;
};

}  // namespace cramq::log::detail
