// The framing of a log, below the records: the file header, chunks verified by their two CRCs and
// decompressed, the sequence numbers (the first chunk is 0; a gap is reported, a repeated chunk is
// dropped), resynchronisation after damage, a torn tail, the summary and trailer cross-checked against
// the chunks actually read, and a second file header (two logs concatenated, or a restarted writer
// appending to the same path), which ends the episode: the second log is reported and skipped.
// docs/log-format.md ("Reading damaged files") lists each case. Internal to cramq_log: the Reader
// decodes the records of the chunks this yields.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_set>
#include <vector>

#include "byte_source.h"
#include "cramq/core/status.h"
#include "cramq/log/format.h"
#include "cramq/log/reader.h"
#include "cramq/log/records.h"

struct ZSTD_DCtx_s;

namespace cramq::log::detail {

// Where damage goes: counted in ReadStats and told to the caller's Reporter (which may be null).
class DamageLog {
 public:
  DamageLog(ReadStats& stats, Reporter* reporter) : stats_(stats), reporter_(reporter) {}
  void corruption(std::uint64_t offset, std::uint64_t bytes, const std::string& reason);
  void truncated(std::uint64_t offset, const std::string& reason);
  bool truncation_reported() const { return truncated_; }

 private:
  ReadStats& stats_;
  Reporter* reporter_;
  bool truncated_ = false;
};

// Reads and verifies the file header at offset 0. `name` is the path (or a name) used in messages.
// On success `end` is the offset of the first chunk.
Status read_file_header(ByteSource& source, const std::string& name, EpisodeHeader& header,
                        std::uint64_t& end);

struct ChunkHeader {
  std::uint64_t offset = 0;
  std::uint8_t type = 0;
  std::uint8_t compression = 0;
  std::uint32_t stored = 0;
  std::uint32_t uncompressed = 0;
  std::uint32_t records = 0;
  std::uint64_t sequence = 0;
  std::uint32_t payload_crc = 0;
  std::uint64_t end() const { return offset + format::kChunkHeaderSize + stored; }
};

// A verified record chunk; `data` stays valid until the next call of ChunkReader::next.
struct Chunk {
  ChunkHeader header;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

class ChunkReader {
 public:
  // `first_chunk`: the offset after the file header.
  ChunkReader(ByteSource& source, std::uint64_t first_chunk, ReadStats& stats, DamageLog& damage);
  ~ChunkReader();
  ChunkReader(const ChunkReader&) = delete;
  ChunkReader& operator=(const ChunkReader&) = delete;

  // The next record chunk, in file order; false at the end of the episode. Summary chunks and chunk
  // types of newer minor versions are handled here and never returned. Errors: IOError only.
  Result<bool> next(Chunk& chunk);

 private:
  enum class Check;
  struct Found;
  Status advance(Chunk& chunk, bool& got);
  Check check_chunk(std::uint64_t offset, ChunkHeader& h);
  bool header_at(std::uint64_t offset);
  Result<Found> scan(std::uint64_t from);
  Status use_chunk(const ChunkHeader& h, Chunk& chunk, bool& got);
  Status use_summary(const ChunkHeader& h, const std::uint8_t* data, std::size_t len);
  void count_records(const ChunkHeader& h, const std::uint8_t* data, std::size_t len);
  void second_log(std::uint64_t offset);
  Status finish();

  ByteSource& source_;
  ReadStats& stats_;
  DamageLog& damage_;
  std::uint64_t pos_;
  bool done_ = false;
  bool resynced_ = false;
  std::uint64_t expected_sequence_ = 0;
  std::unordered_set<std::uint64_t> seen_;  // sequence numbers read
  std::vector<std::uint8_t> stored_;
  std::vector<std::uint8_t> payload_;
  ZSTD_DCtx_s* dctx_ = nullptr;
  // For the summary cross-check: what the chunks read so far hold.
  std::vector<std::uint64_t> index_;  // offsets of the record chunks read
  std::vector<std::uint64_t> type_counts_;
};

}  // namespace cramq::log::detail
