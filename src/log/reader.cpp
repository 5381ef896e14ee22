// The Reader. Damage handling, as reader.h and docs/log-format.md ("Reading damaged files") state it:
//  * a chunk is used only when its header CRC and its payload CRC both verify;
//  * the end of the file inside a chunk (or a chunk header, or the trailer) is a torn tail — the
//    normal result of a crash — reported once through Reporter::truncated;
//  * anything else that is not a verifying chunk is damage: the reader does not trust any length in
//    it, scans forward byte by byte for the next sync marker that starts a verifying chunk, and
//    reports the skipped range through Reporter::corruption.
#include "cramq/log/reader.h"

#include <zstd.h>

#include <algorithm>
#include <cstring>

#include "byte_source.h"
#include "bytes.h"
#include "crc32c.h"
#include "pose_codec.h"

namespace cramq::log {
namespace {

using detail::ByteReader;
using format::RecordType;

// A definition id further than this beyond the highest id seen is rejected: writers assign ids
// densely, so only the loss of more than a million definitions in dropped chunks could produce it,
// and the bound keeps a forged id from making the tables allocate gigabytes.
constexpr std::uint32_t kMaxIdGap = 1u << 20;
constexpr std::size_t kScanBlock = 64u << 10;

struct ChunkHeader {
  std::uint64_t offset = 0;
  format::ChunkType type = format::ChunkType::kRecords;
  std::uint8_t type_byte = 0;
  std::uint8_t compression = 0;
  std::uint32_t stored = 0;
  std::uint32_t uncompressed = 0;
  std::uint32_t records = 0;
  std::uint64_t sequence = 0;
  std::uint32_t payload_crc = 0;
  std::uint64_t end() const { return offset + format::kChunkHeaderSize + stored; }
};

enum class Check {
  kOk,
  kTruncatedHeader,
  kTruncatedPayload,
  kBadSync,
  kBadHeaderCrc,
  kBadLength,
  kBadPayloadCrc
};

const char* check_reason(Check c) {
  switch (c) {
    case Check::kOk:
      return "ok";
    case Check::kTruncatedHeader:
      return "file ends inside a chunk header";
    case Check::kTruncatedPayload:
      return "file ends inside a chunk";
    case Check::kBadSync:
      return "no chunk sync marker";
    case Check::kBadHeaderCrc:
      return "chunk header CRC mismatch";
    case Check::kBadLength:
      return "chunk length out of range";
    case Check::kBadPayloadCrc:
      return "chunk payload CRC mismatch";
  }
  return "?";
}

bool valid_status(std::uint8_t s) {
  return s >= 1 && s <= 5;
}

class ReaderImpl final : public Reader {
 public:
  ReaderImpl(std::unique_ptr<detail::ByteSource> source, Reporter* reporter, std::string name)
      : source_(std::move(source)), reporter_(reporter), name_(std::move(name)) {
    stats_.file_bytes = source_->size();
    symbols_.emplace_back();
    symbol_defined_.push_back(false);
    terms_.emplace_back();
    term_shape_.push_back({0, 0});
  }
  ~ReaderImpl() override {
    if (dctx_ != nullptr) ZSTD_freeDCtx(dctx_);
  }

  Status read_header() {
    const std::uint64_t size = source_->size();
    auto not_log = [&](const std::string& why) {
      return Status::corruption(name_ + ": not a cramq log: " + why);
    };
    if (size == 0) return not_log("empty file");
    std::uint8_t fixed[format::kHeaderFixedSize];
    std::size_t have = static_cast<std::size_t>(std::min<std::uint64_t>(size, sizeof fixed));
    CRAMQ_RETURN_IF_ERROR(source_->read(0, fixed, have));
    std::size_t magic_have = std::min(have, format::kFileMagic.size());
    if (!std::equal(fixed, fixed + magic_have, format::kFileMagic.begin())) return not_log("bad magic");
    if (have < sizeof fixed)
      return not_log("file ends inside the header (" + std::to_string(size) + " bytes)");
    header_.format_major = detail::load_u16(fixed + format::kHeaderMajorOffset);
    header_.format_minor = detail::load_u16(fixed + format::kHeaderMinorOffset);
    if (header_.format_major > format::kMajorVersion) {
      return Status::not_supported(name_ + ": log format version " + std::to_string(header_.format_major) +
                                   "." + std::to_string(header_.format_minor) +
                                   " is newer than this reader (" + std::to_string(format::kMajorVersion) +
                                   "." + std::to_string(format::kMinorVersion) + "); upgrade cramq");
    }
    if (header_.format_major == 0) return not_log("format version 0");
    std::copy(fixed + format::kHeaderUuidOffset, fixed + format::kHeaderUuidOffset + 16,
              header_.uuid.begin());
    header_.wall_clock_start_ns =
        static_cast<std::int64_t>(detail::load_u64(fixed + format::kHeaderWallClockOffset));
    std::uint32_t meta_len = detail::load_u32(fixed + format::kHeaderMetadataLengthOffset);
    if (meta_len > format::kMaxMetadataBytes) {
      return Status::corruption(name_ + ": byte " + std::to_string(format::kHeaderMetadataLengthOffset) +
                                ": header metadata length " + std::to_string(meta_len) + " is out of range");
    }
    std::uint64_t header_end = format::kHeaderFixedSize + meta_len + format::kHeaderCrcSize;
    if (header_end > size) {
      return Status::corruption(name_ + ": file ends inside the header (" + std::to_string(size) + " of " +
                                std::to_string(header_end) + " bytes)");
    }
    std::vector<std::uint8_t> rest(meta_len + format::kHeaderCrcSize);
    CRAMQ_RETURN_IF_ERROR(source_->read(format::kHeaderFixedSize, rest.data(), rest.size()));
    std::uint32_t crc = detail::crc32c(fixed, sizeof fixed);
    crc = detail::crc32c_extend(crc, rest.data(), meta_len);
    if (crc != detail::load_u32(rest.data() + meta_len)) {
      return Status::corruption(name_ + ": byte " + std::to_string(format::kHeaderFixedSize + meta_len) +
                                ": header CRC mismatch");
    }
    header_.metadata_json.assign(reinterpret_cast<const char*>(rest.data()), meta_len);
    pos_ = header_end;
    return Status::ok();
  }

  const EpisodeHeader& header() const override { return header_; }

  Result<bool> next(Record& record) override {
    for (;;) {
      while (cursor_ < payload_end_) {
        bool yielded = false;
        if (!decode_record(record, yielded)) {
          // The chunk verified, so this is a writer bug or a forged file: drop the rest of the chunk.
          corruption(chunk_.offset, chunk_.end() - chunk_.offset,
                     "malformed record in chunk " + std::to_string(chunk_.sequence));
          cursor_ = payload_end_;
          break;
        }
        if (yielded) {
          ++stats_.records;
          return true;
        }
      }
      if (done_) return false;
      Status s = advance();
      if (!s.is_ok()) {
        done_ = true;
        return s;
      }
    }
  }

  std::string_view symbol(SymbolId id) const override {
    if (id >= symbols_.size() || !symbol_defined_[id]) return {};
    return symbols_[id];
  }

  const TermDef* term_def(TermId id) const override {
    if (id == kNoTerm || id >= terms_.size() || term_shape_[id].nodes == 0) return nullptr;
    return &terms_[id];
  }

  Term term(TermId id) const override {
    const TermDef* d = term_def(id);
    if (d == nullptr) return Term();
    switch (d->kind) {
      case TermKind::kAtom:
        return Term::atom(symbol(d->symbol));
      case TermKind::kInteger:
        return Term::integer(d->int_value);
      case TermKind::kFloat:
        return Term::real(d->float_value);
      case TermKind::kString:
        return Term::string(d->text);
      case TermKind::kDesignator:
        return Term::designator(static_cast<std::uint64_t>(d->int_value));
      case TermKind::kPose:
        return Term::pose(d->pose);
      case TermKind::kCompound: {
        std::vector<Term> args;
        args.reserve(d->args.size());
        for (TermId a : d->args) args.push_back(term(a));  // depth bounded by kMaxTermDepth
        return Term::compound(symbol(d->symbol), std::move(args));
      }
    }
    return Term();
  }

  const ReadStats& stats() const override { return stats_; }

 private:
  // ---------------- reports ----------------
  void corruption(std::uint64_t offset, std::uint64_t bytes, const std::string& reason) {
    stats_.integrity = Integrity::kDamaged;
    stats_.bytes_dropped += bytes;
    if (reporter_ != nullptr) reporter_->corruption(offset, bytes, reason);
  }
  void truncated(std::uint64_t offset, const std::string& reason) {
    truncated_reported_ = true;
    if (stats_.integrity == Integrity::kComplete) stats_.integrity = Integrity::kTruncated;
    if (reporter_ != nullptr) reporter_->truncated(offset, reason);
  }

  // ---------------- chunks ----------------
  // Moves to the next usable chunk (sets done_ at the end of the file).
  Status advance() {
    cursor_ = payload_end_ = 0;
    const std::uint64_t size = source_->size();
    if (pos_ >= size) return finish();
    ChunkHeader h;
    Check c = check_chunk(pos_, h);
    if (c == Check::kOk) return use_chunk(h);
    if (c == Check::kTruncatedPayload ||
        (c == Check::kTruncatedHeader && sync_prefix_matches(pos_, size - pos_))) {
      truncated(pos_, std::string(check_reason(c)) + " (chunk at byte " + std::to_string(pos_) +
                          ", file has " + std::to_string(size) + " bytes)");
      return finish_at_end();
    }
    return resync(pos_, check_reason(c));
  }

  Status finish_at_end() {
    pos_ = source_->size();
    return finish();
  }

  Status finish() {
    done_ = true;
    if (!stats_.has_summary && !truncated_reported_) {
      truncated(source_->size(), "no summary at the end of the file (the writer did not close the log)");
    }
    return Status::ok();
  }

  bool sync_prefix_matches(std::uint64_t offset, std::uint64_t n) {
    std::uint8_t buf[format::kChunkSync.size()];
    auto k = static_cast<std::size_t>(std::min<std::uint64_t>(n, sizeof buf));
    if (!source_->read(offset, buf, k).is_ok()) return false;
    return std::equal(buf, buf + k, format::kChunkSync.begin());
  }

  // Verifies the chunk at `offset`; on kOk its stored payload is in stored_.
  Check check_chunk(std::uint64_t offset, ChunkHeader& h) {
    const std::uint64_t size = source_->size();
    std::uint8_t b[format::kChunkHeaderSize];
    if (size - offset < sizeof b) return Check::kTruncatedHeader;
    if (!source_->read(offset, b, sizeof b).is_ok()) return Check::kTruncatedHeader;
    if (!std::equal(format::kChunkSync.begin(), format::kChunkSync.end(), b)) return Check::kBadSync;
    if (detail::crc32c(b, format::kChunkHeaderCrcOffset) !=
        detail::load_u32(b + format::kChunkHeaderCrcOffset)) {
      return Check::kBadHeaderCrc;
    }
    h.offset = offset;
    h.type_byte = b[format::kChunkTypeOffset];
    h.type = static_cast<format::ChunkType>(h.type_byte);
    h.compression = b[format::kChunkCompressionOffset];
    h.stored = detail::load_u32(b + format::kChunkStoredLengthOffset);
    h.uncompressed = detail::load_u32(b + format::kChunkUncompressedLengthOffset);
    h.records = detail::load_u32(b + format::kChunkRecordCountOffset);
    h.sequence = detail::load_u64(b + format::kChunkSequenceOffset);
    h.payload_crc = detail::load_u32(b + format::kChunkPayloadCrcOffset);
    if (h.stored > format::kMaxChunkPayload || h.uncompressed > format::kMaxChunkPayload)
      return Check::kBadLength;
    if (size - offset - sizeof b < h.stored) return Check::kTruncatedPayload;
    stored_.resize(h.stored);
    if (!source_->read(offset + sizeof b, stored_.data(), h.stored).is_ok()) return Check::kTruncatedPayload;
    if (detail::crc32c(stored_.data(), stored_.size()) != h.payload_crc) return Check::kBadPayloadCrc;
    return Check::kOk;
  }

  // Damage at `from`: find the next sync marker that starts a verifying chunk.
  Status resync(std::uint64_t from, const std::string& reason) {
    const std::uint64_t size = source_->size();
    const std::size_t sync_len = format::kChunkSync.size();
    std::vector<std::uint8_t> block;
    std::uint64_t scan = from + 1;
    while (scan < size) {
      auto n = static_cast<std::size_t>(std::min<std::uint64_t>(kScanBlock + sync_len - 1, size - scan));
      block.resize(n);
      CRAMQ_RETURN_IF_ERROR(source_->read(scan, block.data(), n));
      for (std::size_t i = 0; i < n; ++i) {
        if (block[i] != format::kChunkSync[0]) continue;
        std::size_t k = std::min(sync_len, n - i);
        if (!std::equal(block.begin() + static_cast<std::ptrdiff_t>(i),
                        block.begin() + static_cast<std::ptrdiff_t>(i + k), format::kChunkSync.begin())) {
          continue;
        }
        std::uint64_t candidate = scan + i;
        ChunkHeader h;
        Check c = check_chunk(candidate, h);
        if (c == Check::kOk) {
          corruption(from, candidate - from, reason + " at byte " + std::to_string(from));
          resynced_ = true;
          return use_chunk(h);
        }
        if (c == Check::kTruncatedPayload || c == Check::kTruncatedHeader) {
          corruption(from, candidate - from, reason + " at byte " + std::to_string(from));
          truncated(candidate,
                    std::string(check_reason(c)) + " (chunk at byte " + std::to_string(candidate) + ")");
          return finish_at_end();
        }
      }
      if (n <= sync_len - 1) break;
      scan += n - (sync_len - 1);
    }
    corruption(from, size - from, reason + " at byte " + std::to_string(from) + "; no intact chunk after it");
    return finish_at_end();
  }

  Status use_chunk(const ChunkHeader& h) {
    pos_ = h.end();
    chunk_ = h;
    if (h.type != format::ChunkType::kRecords && h.type != format::ChunkType::kSummary) {
      return Status::ok();  // a chunk type of a newer minor version: skipped whole
    }
    if (h.sequence != expected_sequence_ && !resynced_ && stats_.chunks_read + stats_.chunks_dropped > 0) {
      corruption(h.offset, 0,
                 "chunk sequence jumps from " + std::to_string(expected_sequence_) + " to " +
                     std::to_string(h.sequence) + ": chunks are missing before byte " +
                     std::to_string(h.offset));
    }
    resynced_ = false;
    expected_sequence_ = h.sequence + 1;
    const std::uint8_t* data = stored_.data();
    std::size_t len = stored_.size();
    if (h.compression == static_cast<std::uint8_t>(format::ChunkCompression::kZstd)) {
      if (dctx_ == nullptr) dctx_ = ZSTD_createDCtx();
      payload_.resize(h.uncompressed);
      std::size_t n =
          ZSTD_decompressDCtx(dctx_, payload_.data(), payload_.size(), stored_.data(), stored_.size());
      if (ZSTD_isError(n) || n != h.uncompressed) {
        ++stats_.chunks_dropped;
        corruption(h.offset, h.end() - h.offset,
                   "chunk " + std::to_string(h.sequence) + " does not decompress" +
                       (ZSTD_isError(n) ? std::string(": ") + ZSTD_getErrorName(n) : std::string()));
        return Status::ok();
      }
      data = payload_.data();
      len = n;
    } else if (h.compression != static_cast<std::uint8_t>(format::ChunkCompression::kNone)) {
      ++stats_.chunks_dropped;
      corruption(
          h.offset, h.end() - h.offset,
          "chunk " + std::to_string(h.sequence) + ": unknown compression " + std::to_string(h.compression));
      return Status::ok();
    } else {
      payload_.assign(stored_.begin(), stored_.end());
      data = payload_.data();
    }
    if (h.type == format::ChunkType::kSummary) return use_summary(h, data, len);
    ++stats_.chunks_read;
    stats_.bytes_uncompressed += len;
    cursor_ = 0;
    payload_end_ = len;
    prev_t_ = 0;
    poses_.clear();
    return Status::ok();
  }

  Status use_summary(const ChunkHeader& h, const std::uint8_t* data, std::size_t len) {
    ByteReader r(data, len);
    std::uint64_t types = r.varint();
    for (std::uint64_t i = 0; i < types && r.ok(); ++i) {
      (void)r.varint();
      (void)r.varint();
    }
    if (!r.ok()) {
      corruption(h.offset, h.end() - h.offset, "malformed summary");
      return Status::ok();
    }
    stats_.has_summary = true;
    const std::uint64_t size = source_->size();
    std::uint64_t remaining = size - pos_;
    std::uint8_t t[format::kTrailerSize];
    auto k = static_cast<std::size_t>(std::min<std::uint64_t>(remaining, sizeof t));
    CRAMQ_RETURN_IF_ERROR(source_->read(pos_, t, k));
    // The trailer's offset is for readers that seek to the summary; reading sequentially the magic is
    // enough (after damage that moved bytes the offset is stale, but the chunks are still good).
    if (k == sizeof t && std::equal(format::kTrailerMagic.begin(), format::kTrailerMagic.end(), t + 8)) {
      pos_ += sizeof t;
      return Status::ok();
    }
    if (k < sizeof t && (k <= 8 || std::equal(t + 8, t + k, format::kTrailerMagic.begin()))) {
      stats_.has_summary = false;
      truncated(pos_, "file ends inside the trailer");
      return finish_at_end();
    }
    return Status::ok();  // not a trailer: the next advance() decides what these bytes are
  }

  // ---------------- records ----------------
  bool define_symbol(SymbolId id, std::string_view text) {
    if (id == kNoSymbol || id > symbols_.size() + kMaxIdGap) return false;
    if (id >= symbols_.size()) {
      symbols_.resize(id + 1);
      symbol_defined_.resize(id + 1, false);
    }
    if (symbol_defined_[id]) return true;  // a repeated definition: the first one stands
    symbols_[id].assign(text);
    symbol_defined_[id] = true;
    return true;
  }
  bool symbol_ok(SymbolId id) const { return id < symbol_defined_.size() && symbol_defined_[id]; }
  bool term_ok(TermId id) const { return id < term_shape_.size() && term_shape_[id].nodes != 0; }
  bool term_or_none(TermId id) const { return id == kNoTerm || term_ok(id); }

  TimeNs take_time(ByteReader& r) {
    auto t =
        static_cast<TimeNs>(static_cast<std::uint64_t>(prev_t_) + static_cast<std::uint64_t>(r.svarint()));
    prev_t_ = t;
    return t;
  }

  // Decodes the record at cursor_. Returns false when it is malformed; `yielded` says whether
  // `record` was filled (false for unknown types and for events dropped for lost definitions).
  bool decode_record(Record& record, bool& yielded) {
    ByteReader outer(payload_.data() + cursor_, payload_end_ - cursor_);
    std::uint64_t type = outer.varint();
    std::uint64_t len = outer.varint();
    if (!outer.ok() || len > outer.remaining() || len > format::kMaxRecordBody || type == 0) return false;
    const std::uint8_t* body = outer.position();
    cursor_ = static_cast<std::size_t>(body - payload_.data()) + len;
    if (type > format::kLastKnownType) {
      ++stats_.unknown_records;
      return true;
    }
    ByteReader r(body, len);
    const auto rt = static_cast<RecordType>(type);
    if (rt == RecordType::kSymbolDef) {
      SymbolId id = r.varint32();
      std::string_view text = r.rest();
      if (!r.ok()) return false;
      if (!define_symbol(id, text)) return true;
      record = SymbolDef{id, std::string(text)};
      yielded = true;
      return true;
    }
    if (rt == RecordType::kTermDef) return decode_term_def(r, record, yielded);

    TimeNs t = take_time(r);
    bool ids_ok = true;
    switch (rt) {
      case RecordType::kTaskBegin: {
        TaskBegin e{};
        e.t = t;
        e.task = r.varint();
        e.parent = r.varint();
        e.name = r.varint32();
        e.goal = r.varint32();
        ids_ok = symbol_ok(e.name) && term_or_none(e.goal);
        record = e;
        break;
      }
      case RecordType::kTaskStatus: {
        TaskStatusChange e{};
        e.t = t;
        e.task = r.varint();
        std::uint8_t s = r.u8();
        if (r.ok() && !valid_status(s)) return false;
        e.status = static_cast<TaskStatus>(s);
        record = e;
        break;
      }
      case RecordType::kTaskEnd: {
        TaskEnd e{};
        e.t = t;
        e.task = r.varint();
        std::uint8_t s = r.u8();
        if (r.ok() && !valid_status(s)) return false;
        e.outcome = static_cast<TaskStatus>(s);
        e.result = r.varint32();
        ids_ok = term_or_none(e.result);
        record = e;
        break;
      }
      case RecordType::kFailure: {
        Failure e{};
        e.t = t;
        e.failure = r.varint();
        e.task = r.varint();
        e.class_name = r.varint32();
        std::uint64_t n = r.varint();
        if (n > format::kMaxListItems) return false;
        ids_ok = symbol_ok(e.class_name);
        e.attributes.reserve(static_cast<std::size_t>(n));
        for (std::uint64_t i = 0; i < n && r.ok(); ++i) {
          FailureAttribute a{r.varint32(), r.varint32()};
          ids_ok = ids_ok && symbol_ok(a.name) && term_ok(a.value);
          e.attributes.push_back(a);
        }
        record = std::move(e);
        break;
      }
      case RecordType::kFluentChange: {
        FluentChange e{};
        e.t = t;
        e.fluent = r.varint32();
        e.value = r.varint32();
        ids_ok = symbol_ok(e.fluent) && term_ok(e.value);
        record = e;
        break;
      }
      case RecordType::kDesignatorCreate: {
        DesignatorCreate e{};
        e.t = t;
        e.designator = r.varint();
        std::uint8_t type_byte = r.u8();
        if (r.ok() && (type_byte < 1 || type_byte > 3)) return false;
        e.type = static_cast<DesignatorType>(type_byte);
        std::uint64_t n = r.varint();
        if (n > format::kMaxListItems) return false;
        e.properties.reserve(static_cast<std::size_t>(n));
        for (std::uint64_t i = 0; i < n && r.ok(); ++i) {
          TermId p = r.varint32();
          ids_ok = ids_ok && term_ok(p);
          e.properties.push_back(p);
        }
        record = std::move(e);
        break;
      }
      case RecordType::kDesignatorProperty: {
        DesignatorProperty e{};
        e.t = t;
        e.designator = r.varint();
        e.property = r.varint32();
        std::uint8_t a = r.u8();
        if (r.ok() && a > 1) return false;
        e.asserted = a == 1;
        ids_ok = term_ok(e.property);
        record = e;
        break;
      }
      case RecordType::kDesignatorEquate: {
        DesignatorEquate e{};
        e.t = t;
        e.designator = r.varint();
        e.previous = r.varint();
        record = e;
        break;
      }
      case RecordType::kDesignatorResolve: {
        DesignatorResolve e{};
        e.t = t;
        e.designator = r.varint();
        e.value = r.varint32();
        ids_ok = term_ok(e.value);
        record = e;
        break;
      }
      case RecordType::kOccasionBegin: {
        OccasionBegin e{r.varint32(), t};
        ids_ok = term_ok(e.occasion);
        record = e;
        break;
      }
      case RecordType::kOccasionEnd: {
        OccasionEnd e{r.varint32(), t};
        ids_ok = term_ok(e.occasion);
        record = e;
        break;
      }
      case RecordType::kEvent: {
        EventOccurred e{r.varint32(), t};
        ids_ok = term_ok(e.event);
        record = e;
        break;
      }
      case RecordType::kPoseSample: {
        PoseSample e{};
        e.t = t;
        e.frame = r.varint32();
        // The prediction state advances even when the sample is dropped, or the next ones would
        // decode wrong.
        detail::PoseHistory& history = poses_[e.frame];
        std::array<std::uint64_t, format::kPoseComponents> bits;
        for (std::size_t i = 0; i < bits.size(); ++i) {
          bits[i] = history.predict(i) + static_cast<std::uint64_t>(r.svarint());
        }
        if (!r.ok()) return false;
        history.push(bits);
        e.pose.position = {detail::bits_double(bits[0]), detail::bits_double(bits[1]),
                           detail::bits_double(bits[2])};
        e.pose.orientation = Eigen::Quaterniond(detail::bits_double(bits[3]), detail::bits_double(bits[4]),
                                                detail::bits_double(bits[5]), detail::bits_double(bits[6]));
        ids_ok = symbol_ok(e.frame);
        record = e;
        break;
      }
      case RecordType::kAnnotation: {
        Annotation e{};
        e.t = t;
        e.key = r.varint32();
        std::string_view text = r.rest();
        e.text.assign(text);
        ids_ok = symbol_ok(e.key);
        record = std::move(e);
        break;
      }
      default:
        return false;
    }
    if (!r.ok()) return false;
    if (!ids_ok) {
      ++stats_.events_dropped;
      return true;
    }
    if (stats_.events == 0) {
      stats_.first_time = stats_.last_time = t;
    } else {
      stats_.first_time = std::min(stats_.first_time, t);
      stats_.last_time = std::max(stats_.last_time, t);
    }
    ++stats_.events;
    yielded = true;
    return true;
  }

  bool decode_term_def(ByteReader& r, Record& record, bool& yielded) {
    TermDef d{};
    d.id = r.varint32();
    std::uint8_t kind = r.u8();
    if (!r.ok()) return false;
    Shape shape{1, 1};
    bool ids_ok = true;
    switch (static_cast<TermKind>(kind)) {
      case TermKind::kAtom:
        d.symbol = r.varint32();
        ids_ok = symbol_ok(d.symbol);
        break;
      case TermKind::kInteger:
        d.int_value = r.svarint();
        break;
      case TermKind::kFloat:
        d.float_value = r.f64();
        break;
      case TermKind::kString:
        d.text.assign(r.rest());
        break;
      case TermKind::kDesignator:
        d.int_value = static_cast<std::int64_t>(r.varint());
        break;
      case TermKind::kPose: {
        double v[format::kPoseComponents];
        for (double& x : v) x = r.f64();
        d.pose.position = {v[0], v[1], v[2]};
        d.pose.orientation = Eigen::Quaterniond(v[3], v[4], v[5], v[6]);
        break;
      }
      case TermKind::kCompound: {
        d.symbol = r.varint32();
        std::uint64_t n = r.varint();
        if (n > format::kMaxListItems) return false;
        ids_ok = symbol_ok(d.symbol);
        d.args.reserve(static_cast<std::size_t>(n));
        for (std::uint64_t i = 0; i < n && r.ok(); ++i) {
          TermId a = r.varint32();
          d.args.push_back(a);
          if (!term_ok(a)) {
            ids_ok = false;
            continue;
          }
          shape.depth = std::max(shape.depth, term_shape_[a].depth + 1);
          shape.nodes += term_shape_[a].nodes;
        }
        if (shape.depth > format::kMaxTermDepth || shape.nodes > format::kMaxTermNodes) ids_ok = false;
        break;
      }
      default:
        return false;
    }
    if (!r.ok()) return false;
    d.kind = static_cast<TermKind>(kind);
    if (!ids_ok || d.id == kNoTerm || d.id > terms_.size() + kMaxIdGap) return true;  // unusable: dropped
    if (d.id >= terms_.size()) {
      terms_.resize(d.id + 1);
      term_shape_.resize(d.id + 1, {0, 0});
    }
    if (term_shape_[d.id].nodes != 0) return true;  // a repeated definition: the first one stands
    terms_[d.id] = d;
    term_shape_[d.id] = shape;
    record = std::move(d);
    yielded = true;
    return true;
  }

  struct Shape {
    std::uint32_t depth;
    std::uint64_t nodes;  // 0: not defined
  };

  std::unique_ptr<detail::ByteSource> source_;
  Reporter* reporter_;
  std::string name_;
  EpisodeHeader header_;
  ReadStats stats_;

  std::uint64_t pos_ = 0;  // file offset of the next chunk
  bool done_ = false;
  bool truncated_reported_ = false;
  bool resynced_ = false;
  std::uint64_t expected_sequence_ = 0;
  ChunkHeader chunk_;
  std::vector<std::uint8_t> stored_;
  std::vector<std::uint8_t> payload_;
  std::size_t cursor_ = 0;
  std::size_t payload_end_ = 0;
  ZSTD_DCtx* dctx_ = nullptr;
  TimeNs prev_t_ = 0;
  detail::PoseHistories poses_;

  std::vector<std::string> symbols_;
  std::vector<bool> symbol_defined_;
  std::vector<TermDef> terms_;
  std::vector<Shape> term_shape_;
};

Result<std::unique_ptr<Reader>> open_source(std::unique_ptr<detail::ByteSource> source, Reporter* reporter,
                                            const std::string& name) {
  auto reader = std::make_unique<ReaderImpl>(std::move(source), reporter, name);
  CRAMQ_RETURN_IF_ERROR(reader->read_header());
  return std::unique_ptr<Reader>(std::move(reader));
}

}  // namespace

Result<std::unique_ptr<Reader>> Reader::open(const std::string& path, Reporter* reporter) {
  auto source = detail::open_file_source(path);
  if (!source) return source.status();
  return open_source(std::move(source).value(), reporter, path);
}

Result<std::unique_ptr<Reader>> Reader::open_bytes(std::vector<std::uint8_t> bytes, Reporter* reporter,
                                                   const std::string& name) {
  return open_source(detail::memory_source(std::move(bytes)), reporter, name);
}

}  // namespace cramq::log
