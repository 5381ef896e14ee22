// The byte layout of every record type (docs/log-format.md, "Records"), each written once. For a
// record struct T of records.h, Layout<T>::fields lists its fields in file order, each with its kind
// (an id, a symbol, a term, a status byte, a list, ...); the same list drives the BodyEncoder (the
// writer's background thread) and the BodyDecoder (the Reader), so the two cannot drift apart. The
// names given to the fields are the JSON Lines names (docs/log-format.md, "JSON Lines"), which list
// the fields in the same order.
//
// Also here: the framing of a record in a chunk payload (type and length varints) and the event time
// delta, both common to every type. What a reader does with a record that decodes (the ids checked
// against its interning tables, non-finite poses, repeated definitions, statistics) stays in the
// reader; what the writer does before encoding (limits, interning) stays in the writer.
// Internal to cramq_log. Not thread-safe: an encoder or decoder belongs to one thread.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "bytes.h"
#include "cramq/log/format.h"
#include "cramq/log/records.h"
#include "pose_codec.h"

namespace cramq::log::detail {

// ---- framing -------------------------------------------------------------------------------------

// One record of a chunk payload: varint type, varint body length, body.
struct RecordFrame {
  std::uint64_t type = 0;
  const std::uint8_t* body = nullptr;
  std::size_t size = 0;
};

inline void append_record(std::vector<std::uint8_t>& payload, format::RecordType type,
                          const std::uint8_t* body, std::size_t size) {
  ByteWriter w(payload);
  w.varint(static_cast<std::uint8_t>(type));
  w.varint(size);
  w.bytes(body, size);
}
// Reads the frame at `r`'s position and moves past it. False when a varint is malformed or the body
// runs past the end (`r` is then spent); the limits on type and length are the caller's to check.
inline bool read_record_frame(ByteReader& r, RecordFrame& frame) {
  frame.type = r.varint();
  std::uint64_t size = r.varint();
  if (!r.ok() || size > r.remaining()) {
    r.invalidate();
    return false;
  }
  frame.body = r.position();
  frame.size = static_cast<std::size_t>(size);
  r.skip(frame.size);
  return true;
}

// ---- field kinds ---------------------------------------------------------------------------------
// An Io has one member per field kind; a layout calls them in file order:
//   id(name, v)             varint: the task, designator or failure the record is about (JSON: not 0)
//   id_or_none(name, v)     varint: a task id or 0 (a parent, the task that raised a failure)
//   symbol(name, v)         varint symbol id, defined earlier
//   term(name, v)           varint term id, defined earlier
//   term_or_none(name, v)   varint term id or 0
//   status(name, v)         u8 TaskStatus 1..5; outcome(name, v) the same byte, for a final status
//   designator_type(name,v) u8 1..3
//   flag(name, v)           u8 0 or 1
//   list(name, items, f)    varint n (at most kMaxListItems), then f(io, item) for each item
//   pose_residuals(name, frame, pose)  7 zigzag varints, predicted per frame (pose_codec.h)
//   text(name, v)           the rest of the body, UTF-8
// and, for definitions:
//   def_id(name, v)         varint symbol or term id (not 0)
//   kind(v)                 u8 TermKind
//   integer(name, v)        zigzag varint
//   real(name, v)           8 bytes, the IEEE-754 bit pattern, little-endian
//   designator(name, v)     varint (a DesignatorId kept in TermDef::int_value)
//   pose_bits(name, pose)   7 × 8-byte doubles: x y z qw qx qy qz

template <typename T>
struct Layout;

template <>
struct Layout<SymbolDef> {
  template <typename Io, typename R>
  static void fields(Io& io, R& r) {
    io.def_id("id", r.id);
    io.text("text", r.text);
  }
};

// The key of a term: everything of its definition but the id. The writer interns on these bytes.
template <typename Io, typename D>
void term_key_fields(Io& io, D& d) {
  io.kind(d.kind);
  switch (d.kind) {
    case TermKind::kAtom:
      io.symbol("name", d.symbol);
      return;
    case TermKind::kInteger:
      io.integer("value", d.int_value);
      return;
    case TermKind::kFloat:
      io.real("value", d.float_value);
      return;
    case TermKind::kString:
      io.text("text", d.text);
      return;
    case TermKind::kCompound:
      io.symbol("functor", d.symbol);
      io.list("args", d.args, [](auto& item_io, auto& arg) { item_io.term(nullptr, arg); });
      return;
    case TermKind::kDesignator:
      io.designator("designator", d.int_value);
      return;
    case TermKind::kPose:
      io.pose_bits("pose", d.pose);
      return;
  }
  io.malformed();  // a kind byte no writer produces
}

template <>
struct Layout<TermDef> {
  template <typename Io, typename R>
  static void fields(Io& io, R& r) {
    io.def_id("id", r.id);
    term_key_fields(io, r);
  }
};

// Event records: after the time delta, which every event body starts with.
template <>
struct Layout<TaskBegin> {
  template <typename Io, typename R>
  static void fields(Io& io, R& r) {
    io.id("task", r.task);
    io.id_or_none("parent", r.parent);
    io.symbol("name", r.name);
    io.term_or_none("goal", r.goal);
  }
};
template <>
struct Layout<TaskStatusChange> {
  template <typename Io, typename R>
  static void fields(Io& io, R& r) {
    io.id("task", r.task);
    io.status("status", r.status);
  }
};
template <>
struct Layout<TaskEnd> {
  template <typename Io, typename R>
  static void fields(Io& io, R& r) {
    io.id("task", r.task);
    io.outcome("outcome", r.outcome);
    io.term_or_none("result", r.result);
  }
};
template <>
struct Layout<Failure> {
  template <typename Io, typename R>
  static void fields(Io& io, R& r) {
    io.id("failure", r.failure);
    io.id_or_none("task", r.task);
    io.symbol("class", r.class_name);
    io.list("attributes", r.attributes, [](auto& item_io, auto& a) {
      item_io.symbol("name", a.name);
      item_io.term("value", a.value);
    });
  }
};
template <>
struct Layout<FluentChange> {
  template <typename Io, typename R>
  static void fields(Io& io, R& r) {
    io.symbol("fluent", r.fluent);
    io.term("value", r.value);
  }
};
template <>
struct Layout<DesignatorCreate> {
  template <typename Io, typename R>
  static void fields(Io& io, R& r) {
    io.id("designator", r.designator);
    io.designator_type("designator_type", r.type);
    io.list("properties", r.properties, [](auto& item_io, auto& p) { item_io.term(nullptr, p); });
  }
};
template <>
struct Layout<DesignatorProperty> {
  template <typename Io, typename R>
  static void fields(Io& io, R& r) {
    io.id("designator", r.designator);
    io.term("property", r.property);
    io.flag("asserted", r.asserted);
  }
};
template <>
struct Layout<DesignatorEquate> {
  template <typename Io, typename R>
  static void fields(Io& io, R& r) {
    io.id("designator", r.designator);
    io.id("previous", r.previous);
  }
};
template <>
struct Layout<DesignatorResolve> {
  template <typename Io, typename R>
  static void fields(Io& io, R& r) {
    io.id("designator", r.designator);
    io.term("value", r.value);
  }
};
template <>
struct Layout<OccasionBegin> {
  template <typename Io, typename R>
  static void fields(Io& io, R& r) {
    io.term("occasion", r.occasion);
  }
};
template <>
struct Layout<OccasionEnd> {
  template <typename Io, typename R>
  static void fields(Io& io, R& r) {
    io.term("occasion", r.occasion);
  }
};
template <>
struct Layout<EventOccurred> {
  template <typename Io, typename R>
  static void fields(Io& io, R& r) {
    io.term("event", r.event);
  }
};
template <>
struct Layout<PoseSample> {
  template <typename Io, typename R>
  static void fields(Io& io, R& r) {
    io.symbol("frame", r.frame);
    io.pose_residuals("pose", r.frame, r.pose);
  }
};
template <>
struct Layout<Annotation> {
  template <typename Io, typename R>
  static void fields(Io& io, R& r) {
    io.symbol("key", r.key);
    io.text("text", r.text);
  }
};

// The record type of struct T: its alternative index in Record, plus one (format.h).
template <typename T, std::size_t I = 0>
constexpr std::size_t record_index() {
  if constexpr (I == std::variant_size_v<Record>) {
    static_assert(I != std::variant_size_v<Record>, "not a Record alternative");
    return I;
  } else if constexpr (std::is_same_v<T, std::variant_alternative_t<I, Record>>) {
    return I;
  } else {
    return record_index<T, I + 1>();
  }
}
template <typename T>
constexpr std::size_t kRecordIndex = record_index<T>();
template <typename T>
constexpr format::RecordType kRecordType =
    static_cast<format::RecordType>(kRecordIndex<T> + format::kRecordTypeOfVariantIndexOffset);
template <typename T>
constexpr bool kIsEvent = static_cast<std::uint8_t>(kRecordType<T>) >= format::kFirstEventType;

static_assert(kRecordType<SymbolDef> == format::RecordType::kSymbolDef);
static_assert(kRecordType<TermDef> == format::RecordType::kTermDef);
static_assert(kRecordType<TaskBegin> == format::RecordType::kTaskBegin);
static_assert(kRecordType<PoseSample> == format::RecordType::kPoseSample);
static_assert(kRecordType<Annotation> == format::RecordType::kAnnotation);

// ---- encoding ------------------------------------------------------------------------------------

// Appends the fields of one record body to `out`. `poses` (may be null when no pose sample is
// encoded) is the prediction state of the chunk the record goes into.
class BodyEncoder {
 public:
  BodyEncoder(std::vector<std::uint8_t>& out, PoseHistories* poses) : w_(out), poses_(poses) {}

  void id(const char*, std::uint64_t v) { w_.varint(v); }
  void id_or_none(const char*, std::uint64_t v) { w_.varint(v); }
  void def_id(const char*, std::uint32_t v) { w_.varint(v); }
  void symbol(const char*, SymbolId v) { w_.varint(v); }
  void term(const char*, TermId v) { w_.varint(v); }
  void term_or_none(const char*, TermId v) { w_.varint(v); }
  void status(const char*, TaskStatus v) { w_.u8(static_cast<std::uint8_t>(v)); }
  void outcome(const char*, TaskStatus v) { w_.u8(static_cast<std::uint8_t>(v)); }
  void designator_type(const char*, DesignatorType v) { w_.u8(static_cast<std::uint8_t>(v)); }
  void flag(const char*, bool v) { w_.u8(v ? 1 : 0); }
  template <typename Items, typename F>
  void list(const char*, const Items& items, F item) {
    w_.varint(items.size());
    for (const auto& x : items) item(*this, x);
  }
  void pose_residuals(const char* name, SymbolId frame, const Pose& pose) {
    const Eigen::Quaterniond& q = pose.orientation;
    const double v[format::kPoseComponents] = {
        pose.position.x(), pose.position.y(), pose.position.z(), q.w(), q.x(), q.y(), q.z()};
    pose_residuals(name, frame, v);
  }
  // The same from the components in file order (the writer's raw pose, raw_records.h).
  void pose_residuals(const char*, SymbolId frame, const double (&v)[format::kPoseComponents]) {
    PoseHistory& history = (*poses_)[frame];
    std::array<std::uint64_t, format::kPoseComponents> bits;
    for (std::size_t i = 0; i < bits.size(); ++i) {
      bits[i] = double_bits(v[i]);
      w_.svarint(static_cast<std::int64_t>(bits[i] - history.predict(i)));
    }
    history.push(bits);
  }
  void text(const char*, std::string_view v) { w_.bytes(v.data(), v.size()); }
  void kind(TermKind v) { w_.u8(static_cast<std::uint8_t>(v)); }
  void integer(const char*, std::int64_t v) { w_.svarint(v); }
  void real(const char*, double v) { w_.f64(v); }
  void designator(const char*, std::int64_t v) { w_.varint(static_cast<std::uint64_t>(v)); }
  void pose_bits(const char*, const Pose& pose);
  void malformed() {}

 private:
  ByteWriter w_;
  PoseHistories* poses_;
};

// The body of event record `r` of type T (its time delta first: `time_delta`, from
// ChunkBuilder::event_delta). `r` is a T, or any struct with the fields of T under the same names.
template <typename T, typename R>
void encode_event(std::vector<std::uint8_t>& out, std::int64_t time_delta, PoseHistories& poses, const R& r) {
  static_assert(kIsEvent<T>);
  ByteWriter(out).svarint(time_delta);
  BodyEncoder io(out, &poses);
  Layout<T>::fields(io, r);
}
// A term's key: its kind byte and fields (term_key_fields).
void encode_term_key(std::vector<std::uint8_t>& out, const TermDef& def);
// A whole definition record, framed: the symbol's id and text; the term's id and key.
void append_symbol_def(std::vector<std::uint8_t>& payload, SymbolId id, std::string_view text);
void append_term_def(std::vector<std::uint8_t>& payload, TermId id, const std::vector<std::uint8_t>& key);

// ---- decoding ------------------------------------------------------------------------------------

enum class Decoded : std::uint8_t {
  kOk,
  kMalformed,   // the body does not hold the record: too short, a value out of range, a list too long
  kUnknownIds,  // it does, but names a symbol or term that `tables` does not know (lost in damage)
};

// Reads the fields of one record body. `Tables` answers symbol_ok(SymbolId) and term_ok(TermId) (is it
// defined?); `poses` (may be null when no pose sample is decoded) is the chunk's prediction state,
// which advances with every pose sample that decodes, whatever its ids, or the next ones would decode
// wrong. Bytes after the known fields are ignored (a newer minor version may append fields).
template <typename Tables>
class BodyDecoder {
 public:
  BodyDecoder(ByteReader& r, const Tables& tables, PoseHistories* poses)
      : r_(r), tables_(tables), poses_(poses) {}

  Decoded result() const {
    if (malformed_ || !r_.ok()) return Decoded::kMalformed;
    return ids_ok_ ? Decoded::kOk : Decoded::kUnknownIds;
  }

  void id(const char*, std::uint64_t& v) { v = r_.varint(); }
  void id_or_none(const char*, std::uint64_t& v) { v = r_.varint(); }
  void def_id(const char*, std::uint32_t& v) { v = r_.varint32(); }
  void symbol(const char*, SymbolId& v) {
    v = r_.varint32();
    ids_ok_ = ids_ok_ && tables_.symbol_ok(v);
  }
  void term(const char*, TermId& v) {
    v = r_.varint32();
    ids_ok_ = ids_ok_ && tables_.term_ok(v);
  }
  void term_or_none(const char*, TermId& v) {
    v = r_.varint32();
    ids_ok_ = ids_ok_ && (v == kNoTerm || tables_.term_ok(v));
  }
  void status(const char*, TaskStatus& v) { v = static_cast<TaskStatus>(byte_in(1, 5)); }
  void outcome(const char*, TaskStatus& v) { v = static_cast<TaskStatus>(byte_in(1, 5)); }
  void designator_type(const char*, DesignatorType& v) { v = static_cast<DesignatorType>(byte_in(1, 3)); }
  void flag(const char*, bool& v) { v = byte_in(0, 1) == 1; }
  template <typename Item, typename F>
  void list(const char*, std::vector<Item>& items, F item) {
    std::uint64_t n = r_.varint();
    if (n > format::kMaxListItems) {
      malformed_ = true;
      return;
    }
    items.clear();
    items.reserve(static_cast<std::size_t>(n));
    for (std::uint64_t i = 0; i < n && r_.ok(); ++i) item(*this, items.emplace_back());
  }
  void pose_residuals(const char*, SymbolId frame, Pose& pose) {
    PoseHistory& history = (*poses_)[frame];
    std::array<std::uint64_t, format::kPoseComponents> bits;
    for (std::size_t i = 0; i < bits.size(); ++i) {
      bits[i] = history.predict(i) + static_cast<std::uint64_t>(r_.svarint());
    }
    if (!r_.ok()) return;
    history.push(bits);
    pose.position = {bits_double(bits[0]), bits_double(bits[1]), bits_double(bits[2])};
    pose.orientation = Eigen::Quaterniond(bits_double(bits[3]), bits_double(bits[4]), bits_double(bits[5]),
                                          bits_double(bits[6]));
  }
  void text(const char*, std::string& v) { v.assign(r_.rest()); }
  void kind(TermKind& v) { v = static_cast<TermKind>(r_.u8()); }
  void integer(const char*, std::int64_t& v) { v = r_.svarint(); }
  void real(const char*, double& v) { v = r_.f64(); }
  void designator(const char*, std::int64_t& v) { v = static_cast<std::int64_t>(r_.varint()); }
  void pose_bits(const char*, Pose& pose) {
    double v[format::kPoseComponents];
    for (double& x : v) x = r_.f64();
    pose.position = {v[0], v[1], v[2]};
    pose.orientation = Eigen::Quaterniond(v[3], v[4], v[5], v[6]);
  }
  void malformed() { malformed_ = true; }

 private:
  std::uint8_t byte_in(std::uint8_t lo, std::uint8_t hi) {
    std::uint8_t b = r_.u8();
    if (r_.ok() && (b < lo || b > hi)) malformed_ = true;
    return b;
  }

  ByteReader& r_;
  const Tables& tables_;
  PoseHistories* poses_;
  bool malformed_ = false;
  bool ids_ok_ = true;
};

// Decodes the body in `r` into `out`. An event's time is `prev_t` plus its delta; `prev_t` advances
// to it (the caller resets it to 0 at each chunk start).
template <typename T, typename Tables>
Decoded decode_record(ByteReader& r, const Tables& tables, PoseHistories& poses, TimeNs& prev_t, T& out) {
  if constexpr (kIsEvent<T>) {
    out.t = static_cast<TimeNs>(static_cast<std::uint64_t>(prev_t) + static_cast<std::uint64_t>(r.svarint()));
    prev_t = out.t;
  }
  BodyDecoder<Tables> io(r, tables, &poses);
  Layout<T>::fields(io, out);
  return io.result();
}

inline bool pose_is_finite(const Pose& pose) {
  return pose.position.allFinite() && pose.orientation.coeffs().allFinite();
}

}  // namespace cramq::log::detail
