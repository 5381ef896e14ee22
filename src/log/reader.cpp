// The Reader: the records of the chunks that the ChunkReader (chunk_reader.h: framing, CRCs, sequence,
// resync, summary) yields, decoded with the interning tables. Damage handling is stated in reader.h
// and docs/log-format.md ("Reading damaged files").
#include "cramq/log/reader.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <type_traits>
#include <utility>
#include <variant>

#include "byte_source.h"
#include "bytes.h"
#include "chunk_reader.h"
#include "pose_codec.h"
#include "record_codec.h"
#include "term_tree.h"
#include "threaded_reader.h"

namespace cramq::log {
namespace {

using detail::ByteReader;
using detail::kIsEvent;
using format::RecordType;

// A definition id further than this beyond the highest id seen is rejected: writers assign ids
// densely, so only the loss of more than a million definitions in dropped chunks could produce it,
// and the bound keeps a forged id from making the tables allocate gigabytes.
constexpr std::uint32_t kMaxIdGap = 1u << 20;

class ReaderImpl final : public Reader {
 public:
  ReaderImpl(std::unique_ptr<detail::ByteSource> source, Reporter* reporter, std::string name)
      : source_(std::move(source)), name_(std::move(name)), damage_(stats_, reporter) {
    stats_.file_bytes = source_->size();
    symbols_.emplace_back();
    symbol_defined_.push_back(false);
    terms_.emplace_back();
    term_shape_.push_back({0, 0});
  }

  Status read_header() {
    std::uint64_t end = 0;
    CRAMQ_RETURN_IF_ERROR(detail::read_file_header(*source_, name_, header_, end));
    chunks_ = std::make_unique<detail::ChunkReader>(*source_, end, stats_, damage_);
    return Status::ok();
  }

  const EpisodeHeader& header() const override { return header_; }

  Result<bool> next(Record& record) override {
    for (;;) {
      while (cursor_ < payload_end_) {
        bool yielded = false;
        if (!decode_record(record, yielded)) {
          // The chunk verified, so this is a writer bug or a forged file: drop the rest of the chunk.
          const detail::ChunkHeader& h = chunk_.header;
          damage_.corruption(h.offset, h.end() - h.offset,
                             "malformed record in chunk " + std::to_string(h.sequence) + " at byte " +
                                 std::to_string(h.offset));
          cursor_ = payload_end_;
          break;
        }
        if (yielded) {
          ++stats_.records;
          return true;
        }
      }
      auto more = chunks_->next(chunk_);
      if (!more.is_ok()) return more.status();
      if (!*more) return false;
      cursor_ = 0;
      payload_end_ = chunk_.size;
      prev_t_ = 0;
      poses_.clear();
      nan_reported_ = false;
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

  Term term(TermId id) const override { return detail::term_tree(*this, id); }

  const ReadStats& stats() const override { return stats_; }

  // The tables record_codec.h's decoder checks ids against.
  bool symbol_ok(SymbolId id) const { return id < symbol_defined_.size() && symbol_defined_[id]; }
  bool term_ok(TermId id) const { return id < term_shape_.size() && term_shape_[id].nodes != 0; }

 private:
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
  // A value no writer may produce, dropped: counted in stats, reported once per chunk.
  void reject_value(const std::string& what) {
    ++stats_.values_rejected;
    if (nan_reported_) return;
    nan_reported_ = true;
    const detail::ChunkHeader& h = chunk_.header;
    damage_.corruption(h.offset, 0,
                       "chunk " + std::to_string(h.sequence) + " at byte " + std::to_string(h.offset) + ": " +
                           what + "; dropped (later ones in this chunk are only counted)");
  }

  // One decoder per Record alternative, in record type order.
  using DecodeFn = bool (ReaderImpl::*)(ByteReader&, Record&, bool&);
  template <std::size_t... I>
  static constexpr std::array<DecodeFn, sizeof...(I)> decoders(std::index_sequence<I...>) {
    return {&ReaderImpl::decode_as<std::variant_alternative_t<I, Record>>...};
  }

  // Decodes the record at cursor_. Returns false when it is malformed; `yielded` says whether
  // `record` was filled (false for unknown types and for events dropped for lost definitions).
  bool decode_record(Record& record, bool& yielded) {
    ByteReader outer(chunk_.data + cursor_, payload_end_ - cursor_);
    detail::RecordFrame frame;
    if (!detail::read_record_frame(outer, frame) || frame.size > format::kMaxRecordBody || frame.type == 0) {
      return false;
    }
    cursor_ = static_cast<std::size_t>(frame.body - chunk_.data) + frame.size;
    if (frame.type > format::kLastKnownType) {
      ++stats_.unknown_records;
      return true;
    }
    static constexpr auto kDecoders = decoders(std::make_index_sequence<std::variant_size_v<Record>>{});
    ByteReader r(frame.body, frame.size);
    const DecodeFn decode = kDecoders[frame.type - format::kRecordTypeOfVariantIndexOffset];
    return (this->*decode)(r, record, yielded);
  }

  // One record of type T (record_codec.h has its layout); what to do with it is this reader's.
  template <typename T>
  bool decode_as(ByteReader& r, Record& record, bool& yielded) {
    // An event's decoding sets every field, so the record the caller passed in is reused when it
    // already holds one of the type (the common case: a pose stream); a definition starts afresh,
    // because its kind decides which fields are set.
    T& e = kIsEvent<T> && std::holds_alternative<T>(record) ? std::get<T>(record) : record.emplace<T>();
    const detail::Decoded decoded = detail::decode_record(r, *this, poses_, prev_t_, e);
    if (decoded == detail::Decoded::kMalformed) return false;
    if constexpr (std::is_same_v<T, SymbolDef>) {
      if (decoded != detail::Decoded::kOk || !define_symbol(e.id, e.text)) return true;
    } else if constexpr (std::is_same_v<T, TermDef>) {
      if (!define_term(e, decoded == detail::Decoded::kOk)) return true;
    } else {
      if constexpr (std::is_same_v<T, PoseSample>) {
        // #14 item 3: a NaN or infinite component (a damaged residual, or a writer that did not
        // check) cannot be stored or compared; the sample is dropped, counted and reported, never the
        // episode.
        if (!detail::pose_is_finite(e.pose)) {
          reject_value("pose sample of frame " + std::to_string(e.frame) + " at t=" + std::to_string(e.t) +
                       " has a NaN or infinite component");
          return true;
        }
      }
      if (decoded != detail::Decoded::kOk) {
        ++stats_.events_dropped;
        return true;
      }
      if (stats_.events == 0) {
        stats_.first_time = stats_.last_time = e.t;
      } else {
        stats_.first_time = std::min(stats_.first_time, e.t);
        stats_.last_time = std::max(stats_.last_time, e.t);
      }
      ++stats_.events;
    }
    yielded = true;
    return true;
  }

  // Enters a decoded term definition into the table; false when it is unusable (an id it uses is
  // unknown, a non-finite pose, too deep or too large, an id out of range) or repeats an id.
  bool define_term(const TermDef& d, bool ids_ok) {
    if (d.kind == TermKind::kPose && !detail::pose_is_finite(d.pose)) {
      reject_value("pose term " + std::to_string(d.id) + " has a NaN or infinite component");
      return false;  // undefined: the events that use it are dropped and counted
    }
    Shape shape{1, 1};
    if (ids_ok && d.kind == TermKind::kCompound) {
      for (TermId a : d.args) {
        shape.depth = std::max(shape.depth, term_shape_[a].depth + 1);
        shape.nodes += term_shape_[a].nodes;
      }
      if (shape.depth > format::kMaxTermDepth || shape.nodes > format::kMaxTermNodes) ids_ok = false;
    }
    if (!ids_ok || d.id == kNoTerm || d.id > terms_.size() + kMaxIdGap) return false;
    if (d.id >= terms_.size()) {
      terms_.resize(d.id + 1);
      term_shape_.resize(d.id + 1, {0, 0});
    }
    if (term_shape_[d.id].nodes != 0) return false;  // a repeated definition: the first one stands
    terms_[d.id] = d;
    term_shape_[d.id] = shape;
    return true;
  }

  struct Shape {
    std::uint32_t depth;
    std::uint64_t nodes;  // 0: not defined
  };

  std::unique_ptr<detail::ByteSource> source_;
  std::string name_;
  EpisodeHeader header_;
  ReadStats stats_;
  detail::DamageLog damage_;
  std::unique_ptr<detail::ChunkReader> chunks_;

  detail::Chunk chunk_;
  std::size_t cursor_ = 0;
  std::size_t payload_end_ = 0;
  TimeNs prev_t_ = 0;
  detail::PoseHistories poses_;
  bool nan_reported_ = false;  // in this chunk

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

Result<std::unique_ptr<Reader>> Reader::open(const std::string& path, Reporter* reporter,
                                             const ReaderOptions& options) {
  if (!options.decode_thread) return open(path, reporter);
  return detail::decode_on_thread([&path](Reporter* queue) { return open(path, queue); }, reporter);
}

Result<std::unique_ptr<Reader>> Reader::open_bytes(std::vector<std::uint8_t> bytes, Reporter* reporter,
                                                   const std::string& name) {
  return open_source(detail::memory_source(std::move(bytes)), reporter, name);
}

}  // namespace cramq::log
