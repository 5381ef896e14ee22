// The Reader: the records of the chunks that the ChunkReader (chunk_reader.h: framing, CRCs, sequence,
// resync, summary) yields, decoded with the interning tables. Damage handling is stated in reader.h
// and docs/log-format.md ("Reading damaged files").
#include "cramq/log/reader.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>

#include "byte_source.h"
#include "bytes.h"
#include "chunk_reader.h"
#include "pose_codec.h"
#include "term_tree.h"
#include "threaded_reader.h"

namespace cramq::log {
namespace {

using detail::ByteReader;
using format::RecordType;

// A definition id further than this beyond the highest id seen is rejected: writers assign ids
// densely, so only the loss of more than a million definitions in dropped chunks could produce it,
// and the bound keeps a forged id from making the tables allocate gigabytes.
constexpr std::uint32_t kMaxIdGap = 1u << 20;

bool valid_status(std::uint8_t s) {
  return s >= 1 && s <= 5;
}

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
    ByteReader outer(chunk_.data + cursor_, payload_end_ - cursor_);
    std::uint64_t type = outer.varint();
    std::uint64_t len = outer.varint();
    if (!outer.ok() || len > outer.remaining() || len > format::kMaxRecordBody || type == 0) return false;
    const std::uint8_t* body = outer.position();
    cursor_ = static_cast<std::size_t>(body - chunk_.data) + len;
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
        // #14 item 3: a NaN or infinite component (a damaged residual, or a writer that did not check)
        // cannot be stored or compared; the sample is dropped, counted and reported, never the episode.
        if (!std::all_of(bits.begin(), bits.end(),
                         [](std::uint64_t b) { return std::isfinite(detail::bits_double(b)); })) {
          reject_value("pose sample of frame " + std::to_string(e.frame) + " at t=" + std::to_string(t) +
                       " has a NaN or infinite component");
          return true;
        }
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
        if (r.ok() && !std::all_of(std::begin(v), std::end(v), [](double x) { return std::isfinite(x); })) {
          reject_value("pose term " + std::to_string(d.id) + " has a NaN or infinite component");
          return true;  // undefined: the events that use it are dropped and counted
        }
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
