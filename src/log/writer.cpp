// The Writer: producers append raw records to their own ThreadBuffer (hot path: no lock, no
// allocation once the thread is registered); one background thread drains all buffers every
// flush_interval (or when a buffer passes half full, or on flush()), then takes the pending symbol and
// term definitions, and encodes them into chunks: before each event, the definitions that had been
// interned when that event was handed over (RawHeader::defs). Taking the definitions after draining is
// what guarantees that every definition an event uses is in the file before it: the producer interned
// it before enqueueing the event, so it is pending by the time the event is drained. Placing them by
// that count, not by the cycle they were taken in, is what makes the record sequence independent of
// the background thread's timing (ChunkBoundaries::kContent).
#include "cramq/log/writer.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <tuple>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include "bytes.h"
#include "chunk_builder.h"
#include "crc32c.h"
#include "file_sink.h"
#include "json_scan.h"
#include "raw_records.h"
#include "record_codec.h"
#include "thread_buffer.h"
#include "utf8_cut.h"
#include "writer_testing.h"

namespace cramq::log {
namespace {

using detail::RawHeader;
using format::RecordType;

constexpr std::size_t kMinThreadBuffer = 256u << 10;

std::atomic<std::uint64_t> g_writer_serial{0};

// Single-entry per-thread cache of the calling thread's buffer in the writer it used last. Keyed by a
// serial number, never by address, so a new writer at a freed writer's address cannot hit a stale
// entry.
struct LocalCache {
  std::uint64_t serial = 0;
  detail::ThreadBuffer* buffer = nullptr;
};
thread_local LocalCache t_cache;

std::size_t round_up_pow2(std::size_t n) {
  std::size_t p = 1;
  while (p < n) p <<= 1;
  return p;
}

Uuid random_uuid() {
  std::random_device rd;
  Uuid u;
  for (std::size_t i = 0; i < u.size(); i += 4) {
    std::uint32_t r = rd();
    for (std::size_t k = 0; k < 4; ++k) u[i + k] = static_cast<std::uint8_t>(r >> (8 * k));
  }
  u[6] = static_cast<std::uint8_t>((u[6] & 0x0f) | 0x40);  // version 4
  u[8] = static_cast<std::uint8_t>((u[8] & 0x3f) | 0x80);  // RFC 4122 variant
  return u;
}

struct TermInfo {
  std::uint32_t depth = 0;
  std::uint64_t nodes = 0;
};

enum class State : int { kRunning = 0, kFailed = 1, kClosed = 2 };

class WriterImpl final : public Writer {
 public:
  WriterImpl(const WriterOptions& options, const Uuid& uuid, std::unique_ptr<detail::Sink> sink)
      : options_(options),
        uuid_(uuid),
        serial_(++g_writer_serial),
        buffer_bytes_(round_up_pow2(std::max(options.thread_buffer_bytes, kMinThreadBuffer))),
        sink_(std::move(sink)),
        chunks_(*sink_, options.compression == Compression::kZstd, options.zstd_level,
                std::clamp<std::size_t>(options.chunk_bytes, format::kMinChunkBytes,
                                        format::kMaxChunkPayload / 2),
                options.chunk_written) {
    term_info_.push_back({});  // id 0: none
  }

  ~WriterImpl() override { (void)close(); }

  Status start(const EpisodeInfo& episode) {
    std::int64_t wall = episode.wall_clock_start_ns;
    if (wall == 0) {
      wall = std::chrono::duration_cast<std::chrono::nanoseconds>(
                 std::chrono::system_clock::now().time_since_epoch())
                 .count();
    }
    clock_ = EpisodeClock(std::chrono::steady_clock::now(), wall);
    const std::string& meta = episode.metadata_json;
    std::vector<std::uint8_t> h(format::kHeaderFixedSize);
    std::copy(format::kFileMagic.begin(), format::kFileMagic.end(), h.begin());
    detail::store_u16(&h[format::kHeaderMajorOffset], format::kMajorVersion);
    detail::store_u16(&h[format::kHeaderMinorOffset], format::kMinorVersion);
    detail::store_u32(&h[format::kHeaderFlagsOffset], 0);
    std::copy(uuid_.begin(), uuid_.end(), h.begin() + format::kHeaderUuidOffset);
    detail::store_u64(&h[format::kHeaderWallClockOffset], static_cast<std::uint64_t>(wall));
    detail::store_u32(&h[format::kHeaderMetadataLengthOffset], static_cast<std::uint32_t>(meta.size()));
    h.insert(h.end(), meta.begin(), meta.end());
    std::uint8_t crc[4];
    detail::store_u32(crc, detail::crc32c(h.data(), h.size()));
    h.insert(h.end(), crc, crc + 4);
    CRAMQ_RETURN_IF_ERROR(sink_->write(h.data(), h.size()));
    if (options_.sync_to_disk) CRAMQ_RETURN_IF_ERROR(sink_->sync());
    bytes_written_.store(sink_->offset());
    thread_ = std::thread([this] { background(); });
    std::lock_guard lock(mu_);
    started_ = true;
    return Status::ok();
  }

  const Uuid& uuid() const override { return uuid_; }
  EpisodeClock& clock() override { return clock_; }

  // ---------------- interning ----------------
  SymbolId symbol(std::string_view text) override {
    std::lock_guard lock(intern_mu_);
    return symbol_locked(text);
  }
  TermId atom(std::string_view name) override {
    std::lock_guard lock(intern_mu_);
    return atom_locked(name);
  }
  TermId integer(std::int64_t value) override {
    std::lock_guard lock(intern_mu_);
    return integer_locked(value);
  }
  TermId real(double value) override {
    std::lock_guard lock(intern_mu_);
    return real_locked(value);
  }
  TermId string(std::string_view value) override {
    std::lock_guard lock(intern_mu_);
    return string_locked(value);
  }
  TermId compound(std::string_view functor, std::span<const TermId> args) override {
    std::lock_guard lock(intern_mu_);
    return compound_locked(functor, args);
  }
  TermId designator_ref(DesignatorId designator) override {
    std::lock_guard lock(intern_mu_);
    return designator_locked(designator);
  }
  TermId pose_term(const Pose& pose) override {
    std::lock_guard lock(intern_mu_);
    return pose_locked(pose);
  }
  TermId term(const Term& t) override {
    std::lock_guard lock(intern_mu_);
    return term_tree_locked(t, 0);
  }

  // ---------------- ids ----------------
  TaskId new_task_id() override { return ++next_task_; }
  DesignatorId new_designator_id() override { return ++next_designator_; }
  FailureId new_failure_id() override { return ++next_failure_; }

  // ---------------- hot path ----------------
  void task_begin(TaskId task, TaskId parent, SymbolId name, TermId goal, TimeNs t) override {
    emit(TaskBegin{task, parent, name, goal, t});
  }
  void task_status(TaskId task, TaskStatus status, TimeNs t) override {
    emit(TaskStatusChange{task, status, t});
  }
  void task_end(TaskId task, TaskStatus outcome, TermId result, TimeNs t) override {
    emit(TaskEnd{task, outcome, result, t});
  }
  void failure(FailureId failure, TaskId task, SymbolId class_name,
               std::span<const FailureAttribute> attributes, TimeNs t) override {
    auto n = static_cast<std::uint32_t>(std::min(attributes.size(), format::kMaxListItems));
    emit(RecordType::kFailure, detail::RawFailure{failure, task, t, class_name, n}, attributes.data(),
         n * sizeof(FailureAttribute));
  }
  void fluent(SymbolId fluent, TermId value, TimeNs t) override { emit(FluentChange{fluent, value, t}); }
  void designator_create(DesignatorId designator, DesignatorType type, std::span<const TermId> properties,
                         TimeNs t) override {
    auto n = static_cast<std::uint32_t>(std::min(properties.size(), format::kMaxListItems));
    emit(RecordType::kDesignatorCreate,
         detail::RawDesignatorCreate{designator, t, n, static_cast<std::uint8_t>(type)}, properties.data(),
         n * sizeof(TermId));
  }
  void designator_property(DesignatorId designator, TermId property, bool asserted, TimeNs t) override {
    emit(DesignatorProperty{designator, property, asserted, t});
  }
  void designator_equate(DesignatorId designator, DesignatorId previous, TimeNs t) override {
    emit(DesignatorEquate{designator, previous, t});
  }
  void designator_resolve(DesignatorId designator, TermId value, TimeNs t) override {
    emit(DesignatorResolve{designator, value, t});
  }
  void occasion_begin(TermId occasion, TimeNs t) override { emit(OccasionBegin{occasion, t}); }
  void occasion_end(TermId occasion, TimeNs t) override { emit(OccasionEnd{occasion, t}); }
  void event(TermId event, TimeNs t) override { emit(EventOccurred{event, t}); }
  void pose(SymbolId frame, TimeNs t, const Eigen::Vector3d& p, const Eigen::Quaterniond& q) override {
    // #14 item 3: a NaN or infinite component cannot be stored or compared downstream; the sample is
    // not logged and is counted (WriterStats::values_rejected), the log goes on.
    if (!p.allFinite() || !q.coeffs().allFinite()) {
      values_rejected_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    emit(RecordType::kPoseSample,
         detail::RawPose{t, {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()}, frame});
  }
  void annotation(SymbolId key, std::string_view text, TimeNs t) override {
    auto n = static_cast<std::uint32_t>(detail::utf8_prefix(text, format::kMaxAnnotationBytes).size());
    emit(RecordType::kAnnotation, detail::RawAnnotation{t, key, n}, text.data(), n);
  }

  // ---------------- control ----------------
  Status flush() override {
    std::unique_lock lock(mu_);
    if (stopped_) return status_;
    std::uint64_t ticket = ++flush_requested_;
    cv_.notify_all();
    done_cv_.wait(lock, [&] { return flush_completed_ >= ticket || stopped_; });
    return status_;
  }

  Status close() override {
    std::unique_lock lock(mu_);
    if (stopped_ || closing_) {
      done_cv_.wait(lock, [&] { return stopped_; });
      return status_;
    }
    closing_ = true;
    if (!started_) {
      stopped_ = true;
      done_cv_.notify_all();
      return status_;
    }
    lock.unlock();
    // Events handed over before close() are drained by the background thread's final cycle; later
    // ones are discarded (the contract says so).
    int expected = static_cast<int>(State::kRunning);
    state_.compare_exchange_strong(expected, static_cast<int>(State::kClosed));
    lock.lock();
    stop_ = true;
    cv_.notify_all();
    lock.unlock();
    if (thread_.joinable()) thread_.join();
    Status s;
    bool healthy;
    {
      std::lock_guard sl(mu_);
      healthy = status_.is_ok();
    }
    if (healthy) {
      detail::SummaryCounts counts;
      counts.by_type = type_counts_;
      {
        std::lock_guard il(intern_mu_);
        counts.symbols = symbols_.size();
        counts.terms = term_info_.size() - 1;
      }
      s = chunks_.write_summary(counts);
      if (s.is_ok() && options_.sync_to_disk) s = sink_->sync();
      if (s.is_ok()) s = sink_->close();
      bytes_written_.store(sink_->offset());
      chunks_written_.store(chunks_.chunks());
    } else {
      (void)sink_->close();
    }
    lock.lock();
    if (status_.is_ok() && !s.is_ok()) status_ = s;
    stopped_ = true;
    done_cv_.notify_all();
    return status_;
  }

  Status status() const override {
    std::lock_guard lock(mu_);
    return status_;
  }

  WriterStats stats() const override {
    WriterStats s;
    s.events = events_.load();
    s.chunks = chunks_written_.load();
    s.bytes_uncompressed = bytes_uncompressed_.load();
    s.bytes_written = bytes_written_.load();
    s.values_rejected = values_rejected_.load();
    return s;
  }

 private:
  // ---------- hot path ----------
  // A record that is trivially copyable is its own raw form (the others have one in raw_records.h).
  template <typename T>
  void emit(const T& record) {
    static_assert(std::is_trivially_copyable_v<T> && detail::kIsEvent<T>);
    emit(detail::kRecordType<T>, record);
  }

  template <typename Raw>
  void emit(RecordType type, const Raw& raw, const void* extra = nullptr, std::size_t extra_bytes = 0) {
    if (state_.load(std::memory_order_relaxed) != static_cast<int>(State::kRunning)) return;
    detail::ThreadBuffer* buffer = local_buffer();
    if (buffer == nullptr) return;
    const std::size_t size = sizeof(RawHeader) + sizeof(Raw) + extra_bytes;
    if (!buffer->has_room(size) && !wait_for_room(*buffer, size)) return;
    RawHeader header{static_cast<std::uint32_t>(type), static_cast<std::uint32_t>(size),
                     defs_interned_.load(std::memory_order_relaxed)};
    buffer->put(&header, sizeof header);
    buffer->put(&raw, sizeof raw);
    if (extra_bytes != 0) buffer->put(extra, extra_bytes);
    if (buffer->publish() > buffer->capacity() / 2 && buffer->used_refreshed() > buffer->capacity() / 2) {
      wake_background();
    }
  }

  detail::ThreadBuffer* local_buffer() {
    if (t_cache.serial == serial_) return t_cache.buffer;
    return register_thread();
  }

  // Cold: the first event of a thread (or after the thread used another writer).
  detail::ThreadBuffer* register_thread() {
    std::lock_guard lock(registry_mu_);
    auto id = std::this_thread::get_id();
    auto it = by_thread_.find(id);
    detail::ThreadBuffer* buffer;
    if (it != by_thread_.end()) {
      buffer = it->second;
    } else {
      buffers_.push_back(std::make_unique<detail::ThreadBuffer>(buffer_bytes_));
      buffer = buffers_.back().get();
      by_thread_.emplace(id, buffer);
    }
    t_cache = {serial_, buffer};
    return buffer;
  }

  // Back-pressure: the producer waits for the background thread, never drops (unless the writer
  // failed or closed meanwhile).
  bool wait_for_room(detail::ThreadBuffer& buffer, std::size_t size) {
    for (int spins = 0;; ++spins) {
      if (state_.load(std::memory_order_acquire) != static_cast<int>(State::kRunning)) return false;
      wake_background();
      if (buffer.has_room(size)) return true;
      if (spins < 64) {
        std::this_thread::yield();
      } else {
        std::this_thread::sleep_for(std::chrono::microseconds(50));
      }
    }
  }

  void wake_background() {
    if (wake_.exchange(true, std::memory_order_acq_rel)) return;
    std::lock_guard lock(mu_);
    cv_.notify_all();
  }

  // ---------- background ----------
  void background() {
    std::unique_lock lock(mu_);
    for (;;) {
      cv_.wait_for(lock, options_.flush_interval, [&] {
        return stop_ || wake_.load(std::memory_order_acquire) || flush_requested_ > flush_completed_;
      });
      bool stopping = stop_;
      std::uint64_t ticket = flush_requested_;
      // kContent: only flush() and close() end a chunk early; a timer or a full buffer must not, or
      // the boundaries would depend on timing.
      const bool end_chunk =
          stopping || ticket > flush_completed_ || options_.chunk_boundaries == ChunkBoundaries::kEveryFlush;
      lock.unlock();
      wake_.store(false, std::memory_order_release);
      Status s = cycle(end_chunk);
      lock.lock();
      if (!s.is_ok() && status_.is_ok()) {
        status_ = s;
        state_.store(static_cast<int>(State::kFailed), std::memory_order_release);
      }
      flush_completed_ = std::max(flush_completed_, ticket);
      done_cv_.notify_all();
      if (stopping) return;
    }
  }

  Status cycle(bool end_chunk) {
    staging_.clear();
    {
      std::lock_guard lock(registry_mu_);
      snapshot_.assign(buffers_.size(), nullptr);
      for (std::size_t i = 0; i < buffers_.size(); ++i) snapshot_[i] = buffers_[i].get();
    }
    for (detail::ThreadBuffer* b : snapshot_) b->drain(staging_);
    // Definitions not yet needed by an event stay in defs_ for a later cycle.
    defs_.erase(defs_.begin(), defs_.begin() + static_cast<std::ptrdiff_t>(defs_cursor_));
    defs_cursor_ = 0;
    {
      std::lock_guard lock(intern_mu_);
      defs_.insert(defs_.end(), pending_defs_.begin(), pending_defs_.end());
      pending_defs_.clear();
    }
    if (!status_ok_cached_) return Status::ok();  // after an error: drain and discard
    Status s = encode_events();
    // Ending the chunk (a flush, close, or every cycle of kEveryFlush) writes every definition taken.
    if (s.is_ok() && end_chunk) s = encode_definitions(~std::uint64_t{0});
    if (s.is_ok() && end_chunk) s = chunks_.finish();
    if (s.is_ok() && options_.sync_to_disk) s = sink_->sync();
    bytes_written_.store(sink_->offset());
    bytes_uncompressed_.store(chunks_.bytes_uncompressed());
    chunks_written_.store(chunks_.chunks());
    if (!s.is_ok()) status_ok_cached_ = false;
    return s;
  }

  // Encodes the taken definitions until `count` have been written in all. defs_ holds complete
  // records (type, length, body) in interning order, from defs_cursor_ on.
  Status encode_definitions(std::uint64_t count) {
    detail::ByteReader r(defs_.data() + defs_cursor_, defs_.size() - defs_cursor_);
    detail::RecordFrame frame;
    while (defs_written_ < count && !r.at_end() && detail::read_record_frame(r, frame)) {
      CRAMQ_RETURN_IF_ERROR(chunks_.make_room());
      std::vector<std::uint8_t>& body = chunks_.body();
      body.insert(body.end(), frame.body, frame.body + frame.size);
      chunks_.append(static_cast<RecordType>(frame.type), false, 0);
      ++defs_written_;
    }
    defs_cursor_ = static_cast<std::size_t>(r.position() - defs_.data());
    return Status::ok();
  }

  Status encode_events() {
    const std::uint8_t* p = staging_.data();
    const std::uint8_t* end = p + staging_.size();
    while (p < end) {
      RawHeader h;
      std::memcpy(&h, p, sizeof h);
      const std::uint8_t* body = p + sizeof h;
      if (h.defs > defs_written_) CRAMQ_RETURN_IF_ERROR(encode_definitions(h.defs));
      CRAMQ_RETURN_IF_ERROR(chunks_.make_room());
      encode_event(static_cast<RecordType>(h.type), body);
      p += h.size;
    }
    return Status::ok();
  }

  template <typename Raw>
  static Raw load(const std::uint8_t* p) {
    Raw r;
    std::memcpy(&r, p, sizeof r);
    return r;
  }

  // The records with a raw form of their own (raw_records.h), rebuilt in reused scratch records so
  // that encoding does not allocate once warm.
  const Failure& from_raw(const std::uint8_t* raw, Failure& e) {
    auto r = load<detail::RawFailure>(raw);
    e.failure = r.failure;
    e.task = r.task;
    e.class_name = r.class_name;
    e.t = r.t;
    e.attributes.resize(r.count);
    // Not for an empty list: its data() may be null, which memcpy must not be given even for 0 bytes.
    if (r.count != 0) std::memcpy(e.attributes.data(), raw + sizeof r, r.count * sizeof(FailureAttribute));
    return e;
  }
  const DesignatorCreate& from_raw(const std::uint8_t* raw, DesignatorCreate& e) {
    auto r = load<detail::RawDesignatorCreate>(raw);
    e.designator = r.designator;
    e.type = static_cast<DesignatorType>(r.type);
    e.t = r.t;
    e.properties.resize(r.count);
    if (r.count != 0) std::memcpy(e.properties.data(), raw + sizeof r, r.count * sizeof(TermId));
    return e;
  }
  const Annotation& from_raw(const std::uint8_t* raw, Annotation& e) {
    auto r = load<detail::RawAnnotation>(raw);
    e.key = r.key;
    e.t = r.t;
    e.text.assign(reinterpret_cast<const char*>(raw + sizeof r), r.length);
    return e;
  }

  template <typename T>
  void encode_as(const std::uint8_t* raw) {
    if constexpr (detail::kIsEvent<T>) {
      if constexpr (std::is_trivially_copyable_v<T>) {
        encode<T>(load<T>(raw));
      } else if constexpr (std::is_same_v<T, PoseSample>) {
        encode<T>(load<detail::RawPose>(raw));  // the bulk of a log: no conversion
      } else {
        encode<T>(from_raw(raw, std::get<T>(scratch_)));
      }
    }
  }

  template <typename T, typename R>
  void encode(const R& e) {
    detail::encode_event<T>(chunks_.body(), chunks_.event_delta(e.t), chunks_.poses(), e);
    chunks_.append(detail::kRecordType<T>, true, e.t);
    ++type_counts_[static_cast<std::size_t>(detail::kRecordType<T>)];
    events_.fetch_add(1, std::memory_order_relaxed);
  }

  using EncodeFn = void (WriterImpl::*)(const std::uint8_t*);
  template <std::size_t... I>
  static constexpr std::array<EncodeFn, sizeof...(I)> encoders(std::index_sequence<I...>) {
    return {&WriterImpl::encode_as<std::variant_alternative_t<I, Record>>...};
  }

  void encode_event(RecordType type, const std::uint8_t* raw) {
    static constexpr auto kEncoders = encoders(std::make_index_sequence<std::variant_size_v<Record>>{});
    const std::size_t index = static_cast<std::size_t>(type) - format::kRecordTypeOfVariantIndexOffset;
    if (index < kEncoders.size()) (this->*kEncoders[index])(raw);
  }

  // ---------- interning (intern_mu_ held) ----------
  SymbolId symbol_locked(std::string_view text) {
    text = detail::utf8_prefix(text, format::kMaxSymbolBytes);
    auto it = symbols_.find(text);
    if (it != symbols_.end()) return it->second;
    auto id = static_cast<SymbolId>(symbols_.size() + 1);
    symbols_.emplace(std::string(text), id);
    defs_interned_.store(defs_interned_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    detail::append_symbol_def(pending_defs_, id, text);
    return id;
  }

  // Interns the term whose kind and fields are in key_def_ (the fields its kind uses).
  TermId term_locked(TermInfo info) {
    key_.clear();
    detail::encode_term_key(key_, key_def_);
    std::string key(reinterpret_cast<const char*>(key_.data()), key_.size());
    auto it = terms_.find(key);
    if (it != terms_.end()) return it->second;
    auto id = static_cast<TermId>(term_info_.size());
    terms_.emplace(std::move(key), id);
    term_info_.push_back(info);
    defs_interned_.store(defs_interned_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    detail::append_term_def(pending_defs_, id, key_);
    return id;
  }

  TermId atom_locked(std::string_view name) {
    SymbolId s = symbol_locked(name);
    key_def_.kind = TermKind::kAtom;
    key_def_.symbol = s;
    return term_locked({1, 1});
  }
  TermId integer_locked(std::int64_t value) {
    key_def_.kind = TermKind::kInteger;
    key_def_.int_value = value;
    return term_locked({1, 1});
  }
  TermId real_locked(double value) {
    key_def_.kind = TermKind::kFloat;
    key_def_.float_value = value;
    return term_locked({1, 1});
  }
  TermId string_locked(std::string_view value) {
    key_def_.kind = TermKind::kString;
    key_def_.text.assign(detail::utf8_prefix(value, format::kMaxSymbolBytes));
    return term_locked({1, 1});
  }
  TermId designator_locked(DesignatorId designator) {
    key_def_.kind = TermKind::kDesignator;
    key_def_.int_value = static_cast<std::int64_t>(designator);
    return term_locked({1, 1});
  }

  TermId compound_locked(std::string_view functor, std::span<const TermId> args) {
    if (args.size() > format::kMaxListItems) return kNoTerm;
    TermInfo info{1, 1};
    for (TermId a : args) {
      if (a == kNoTerm || a >= term_info_.size()) return kNoTerm;
      info.depth = std::max(info.depth, term_info_[a].depth + 1);
      info.nodes += term_info_[a].nodes;
    }
    if (info.depth > format::kMaxTermDepth || info.nodes > format::kMaxTermNodes) return kNoTerm;
    SymbolId f = symbol_locked(functor);
    key_def_.kind = TermKind::kCompound;
    key_def_.symbol = f;
    key_def_.args.assign(args.begin(), args.end());
    return term_locked(info);
  }

  TermId pose_locked(const Pose& pose) {
    if (!pose.position.allFinite() || !pose.orientation.coeffs().allFinite()) {  // #14 item 3
      values_rejected_.fetch_add(1, std::memory_order_relaxed);
      return kNoTerm;
    }
    key_def_.kind = TermKind::kPose;
    key_def_.pose = pose;
    return term_locked({1, 1});
  }

  TermId term_tree_locked(const Term& t, std::uint32_t depth) {
    if (depth > format::kMaxTermDepth) return kNoTerm;
    switch (t.kind()) {
      case TermKind::kAtom:
        return atom_locked(t.name());
      case TermKind::kInteger:
        return integer_locked(t.int_value());
      case TermKind::kFloat:
        return real_locked(t.float_value());
      case TermKind::kString:
        return string_locked(t.name());
      case TermKind::kDesignator:
        return designator_locked(t.designator_id());
      case TermKind::kPose:
        return pose_locked(t.pose_value());
      case TermKind::kCompound: {
        std::vector<TermId> args;
        args.reserve(t.arity());
        for (const Term& a : t.args()) {
          TermId id = term_tree_locked(a, depth + 1);
          if (id == kNoTerm) return kNoTerm;
          args.push_back(id);
        }
        return compound_locked(t.name(), args);
      }
    }
    return kNoTerm;
  }

  struct StringHash {
    using is_transparent = void;
    std::size_t operator()(std::string_view s) const { return std::hash<std::string_view>{}(s); }
  };

  const WriterOptions options_;
  const Uuid uuid_;
  EpisodeClock clock_;  // set by start(), before the writer is handed out
  const std::uint64_t serial_;
  const std::size_t buffer_bytes_;

  std::unique_ptr<detail::Sink> sink_;
  detail::ChunkBuilder chunks_;

  std::atomic<int> state_{static_cast<int>(State::kRunning)};
  std::atomic<bool> wake_{false};
  // Written under intern_mu_; read on the hot path (a producer sees its own definitions, and other
  // threads' through whatever handed it their ids).
  std::atomic<std::uint64_t> defs_interned_{0};
  std::atomic<TaskId> next_task_{0};
  std::atomic<DesignatorId> next_designator_{0};
  std::atomic<FailureId> next_failure_{0};

  std::mutex registry_mu_;
  std::vector<std::unique_ptr<detail::ThreadBuffer>> buffers_;
  std::unordered_map<std::thread::id, detail::ThreadBuffer*> by_thread_;

  std::mutex intern_mu_;
  std::unordered_map<std::string, SymbolId, StringHash, std::equal_to<>> symbols_;
  std::unordered_map<std::string, TermId> terms_;
  std::vector<TermInfo> term_info_;
  std::vector<std::uint8_t> pending_defs_;  // framed definition records, in interning order
  TermDef key_def_{};                       // the term being interned
  std::vector<std::uint8_t> key_;           // key_def_'s key (encode_term_key)

  mutable std::mutex mu_;  // guards the fields below, and the condition variables
  std::condition_variable cv_;
  std::condition_variable done_cv_;
  bool stop_ = false;
  bool closing_ = false;
  bool stopped_ = false;
  bool started_ = false;
  std::uint64_t flush_requested_ = 0;
  std::uint64_t flush_completed_ = 0;
  Status status_;

  // Background thread only.
  std::thread thread_;
  std::vector<detail::ThreadBuffer*> snapshot_;
  std::vector<std::uint8_t> staging_;
  std::vector<std::uint8_t> defs_;
  std::size_t defs_cursor_ = 0;     // defs_ before this is written
  std::uint64_t defs_written_ = 0;  // definitions encoded so far
  std::array<std::uint64_t, format::kLastKnownType + 1> type_counts_{};
  // The records rebuilt from their raw forms (from_raw), reused.
  std::tuple<Failure, DesignatorCreate, Annotation> scratch_{};
  bool status_ok_cached_ = true;

  std::atomic<std::uint64_t> events_{0};
  std::atomic<std::uint64_t> values_rejected_{0};
  std::atomic<std::uint64_t> chunks_written_{0};
  std::atomic<std::uint64_t> bytes_uncompressed_{0};
  std::atomic<std::uint64_t> bytes_written_{0};
};

// What Writer::open refuses before it creates anything.
Status check_writer_arguments(const WriterOptions& options, const EpisodeInfo& episode) {
  if (episode.metadata_json.size() > format::kMaxMetadataBytes) {
    return Status::invalid_argument("log writer: episode metadata is larger than 1 MiB");
  }
  // #14 item 1: readers refuse deeper metadata (every tool walks it recursively).
  if (detail::json_depth(episode.metadata_json, detail::kMaxMetadataDepth) > detail::kMaxMetadataDepth) {
    return Status::invalid_argument("log writer: episode metadata nested too deeply (more than " +
                                    std::to_string(detail::kMaxMetadataDepth) + " levels)");
  }
  auto meta = nlohmann::json::parse(episode.metadata_json, nullptr, /*allow_exceptions=*/false);
  if (meta.is_discarded() || !meta.is_object()) {
    return Status::invalid_argument("log writer: episode metadata is not a JSON object");
  }
  if (options.flush_interval.count() <= 0) {
    return Status::invalid_argument("log writer: flush interval must be positive");
  }
  return Status::ok();
}

}  // namespace

namespace detail {

Result<std::unique_ptr<Writer>> open_writer_with_sink(const WriterOptions& options,
                                                      const EpisodeInfo& episode,
                                                      std::unique_ptr<Sink> sink) {
  CRAMQ_RETURN_IF_ERROR(check_writer_arguments(options, episode));
  Uuid uuid = episode.uuid;
  if (std::all_of(uuid.begin(), uuid.end(), [](std::uint8_t b) { return b == 0; })) uuid = random_uuid();
  auto writer = std::make_unique<WriterImpl>(options, uuid, std::move(sink));
  CRAMQ_RETURN_IF_ERROR(writer->start(episode));
  return std::unique_ptr<Writer>(std::move(writer));
}

}  // namespace detail

Result<std::unique_ptr<Writer>> Writer::open(const WriterOptions& options, const EpisodeInfo& episode) {
  if (!options.null_sink && options.path.empty())
    return Status::invalid_argument("log writer: no path given");
  CRAMQ_RETURN_IF_ERROR(check_writer_arguments(options, episode));
  auto sink = detail::open_file_sink(options.path, options.null_sink);
  if (!sink.is_ok()) return sink.status();
  return detail::open_writer_with_sink(options, episode, std::move(sink).value());
}

}  // namespace cramq::log
