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
#include <unordered_map>
#include <vector>

#include "bytes.h"
#include "chunk_builder.h"
#include "crc32c.h"
#include "file_sink.h"
#include "json_scan.h"
#include "raw_records.h"
#include "thread_buffer.h"
#include "utf8_cut.h"
#include "writer_testing.h"

namespace cramq::log {
namespace {

using detail::ByteWriter;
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
    SymbolId s = symbol_locked(name);
    key_.clear();
    ByteWriter w(key_);
    w.u8(static_cast<std::uint8_t>(TermKind::kAtom));
    w.varint(s);
    return term_locked({1, 1});
  }
  TermId integer(std::int64_t value) override {
    std::lock_guard lock(intern_mu_);
    key_.clear();
    ByteWriter w(key_);
    w.u8(static_cast<std::uint8_t>(TermKind::kInteger));
    w.svarint(value);
    return term_locked({1, 1});
  }
  TermId real(double value) override {
    std::lock_guard lock(intern_mu_);
    key_.clear();
    ByteWriter w(key_);
    w.u8(static_cast<std::uint8_t>(TermKind::kFloat));
    w.f64(value);
    return term_locked({1, 1});
  }
  TermId string(std::string_view value) override {
    std::lock_guard lock(intern_mu_);
    key_.clear();
    ByteWriter w(key_);
    w.u8(static_cast<std::uint8_t>(TermKind::kString));
    value = detail::utf8_prefix(value, format::kMaxSymbolBytes);
    w.bytes(value.data(), value.size());
    return term_locked({1, 1});
  }
  TermId compound(std::string_view functor, std::span<const TermId> args) override {
    std::lock_guard lock(intern_mu_);
    return compound_locked(functor, args);
  }
  TermId designator_ref(DesignatorId designator) override {
    std::lock_guard lock(intern_mu_);
    key_.clear();
    ByteWriter w(key_);
    w.u8(static_cast<std::uint8_t>(TermKind::kDesignator));
    w.varint(designator);
    return term_locked({1, 1});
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
    emit(RecordType::kTaskBegin, detail::RawTaskBegin{task, parent, t, name, goal});
  }
  void task_status(TaskId task, TaskStatus status, TimeNs t) override {
    emit(RecordType::kTaskStatus, detail::RawTaskStatus{task, t, static_cast<std::uint8_t>(status)});
  }
  void task_end(TaskId task, TaskStatus outcome, TermId result, TimeNs t) override {
    emit(RecordType::kTaskEnd, detail::RawTaskEnd{task, t, result, static_cast<std::uint8_t>(outcome)});
  }
  void failure(FailureId failure, TaskId task, SymbolId class_name,
               std::span<const FailureAttribute> attributes, TimeNs t) override {
    auto n = static_cast<std::uint32_t>(std::min(attributes.size(), format::kMaxListItems));
    emit(RecordType::kFailure, detail::RawFailure{failure, task, t, class_name, n}, attributes.data(),
         n * sizeof(FailureAttribute));
  }
  void fluent(SymbolId fluent, TermId value, TimeNs t) override {
    emit(RecordType::kFluentChange, detail::RawFluent{t, fluent, value});
  }
  void designator_create(DesignatorId designator, DesignatorType type, std::span<const TermId> properties,
                         TimeNs t) override {
    auto n = static_cast<std::uint32_t>(std::min(properties.size(), format::kMaxListItems));
    emit(RecordType::kDesignatorCreate,
         detail::RawDesignatorCreate{designator, t, n, static_cast<std::uint8_t>(type)}, properties.data(),
         n * sizeof(TermId));
  }
  void designator_property(DesignatorId designator, TermId property, bool asserted, TimeNs t) override {
    emit(RecordType::kDesignatorProperty,
         detail::RawDesignatorProperty{designator, t, property, static_cast<std::uint8_t>(asserted ? 1 : 0)});
  }
  void designator_equate(DesignatorId designator, DesignatorId previous, TimeNs t) override {
    emit(RecordType::kDesignatorEquate, detail::RawDesignatorEquate{designator, previous, t});
  }
  void designator_resolve(DesignatorId designator, TermId value, TimeNs t) override {
    emit(RecordType::kDesignatorResolve, detail::RawDesignatorResolve{designator, t, value});
  }
  void occasion_begin(TermId occasion, TimeNs t) override {
    emit(RecordType::kOccasionBegin, detail::RawTermEvent{t, occasion});
  }
  void occasion_end(TermId occasion, TimeNs t) override {
    emit(RecordType::kOccasionEnd, detail::RawTermEvent{t, occasion});
  }
  void event(TermId event, TimeNs t) override { emit(RecordType::kEvent, detail::RawTermEvent{t, event}); }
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
    while (defs_written_ < count && !r.at_end()) {
      auto type = static_cast<RecordType>(r.u8());
      std::uint64_t len = r.varint();
      CRAMQ_RETURN_IF_ERROR(chunks_.make_room());
      std::vector<std::uint8_t>& body = chunks_.body();
      body.insert(body.end(), r.position(), r.position() + len);
      r.skip(len);
      chunks_.append(type, false, 0);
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

  void encode_event(RecordType type, const std::uint8_t* raw) {
    ByteWriter w(chunks_.body());
    TimeNs t = 0;
    switch (type) {
      case RecordType::kTaskBegin: {
        auto r = load<detail::RawTaskBegin>(raw);
        t = r.t;
        w.svarint(chunks_.event_delta(t));
        w.varint(r.task);
        w.varint(r.parent);
        w.varint(r.name);
        w.varint(r.goal);
        break;
      }
      case RecordType::kTaskStatus: {
        auto r = load<detail::RawTaskStatus>(raw);
        t = r.t;
        w.svarint(chunks_.event_delta(t));
        w.varint(r.task);
        w.u8(r.status);
        break;
      }
      case RecordType::kTaskEnd: {
        auto r = load<detail::RawTaskEnd>(raw);
        t = r.t;
        w.svarint(chunks_.event_delta(t));
        w.varint(r.task);
        w.u8(r.outcome);
        w.varint(r.result);
        break;
      }
      case RecordType::kFailure: {
        auto r = load<detail::RawFailure>(raw);
        t = r.t;
        w.svarint(chunks_.event_delta(t));
        w.varint(r.failure);
        w.varint(r.task);
        w.varint(r.class_name);
        w.varint(r.count);
        const std::uint8_t* a = raw + sizeof r;
        for (std::uint32_t i = 0; i < r.count; ++i) {
          auto attr = load<FailureAttribute>(a + i * sizeof(FailureAttribute));
          w.varint(attr.name);
          w.varint(attr.value);
        }
        break;
      }
      case RecordType::kFluentChange: {
        auto r = load<detail::RawFluent>(raw);
        t = r.t;
        w.svarint(chunks_.event_delta(t));
        w.varint(r.fluent);
        w.varint(r.value);
        break;
      }
      case RecordType::kDesignatorCreate: {
        auto r = load<detail::RawDesignatorCreate>(raw);
        t = r.t;
        w.svarint(chunks_.event_delta(t));
        w.varint(r.designator);
        w.u8(r.type);
        w.varint(r.count);
        const std::uint8_t* a = raw + sizeof r;
        for (std::uint32_t i = 0; i < r.count; ++i) w.varint(load<TermId>(a + i * sizeof(TermId)));
        break;
      }
      case RecordType::kDesignatorProperty: {
        auto r = load<detail::RawDesignatorProperty>(raw);
        t = r.t;
        w.svarint(chunks_.event_delta(t));
        w.varint(r.designator);
        w.varint(r.property);
        w.u8(r.asserted);
        break;
      }
      case RecordType::kDesignatorEquate: {
        auto r = load<detail::RawDesignatorEquate>(raw);
        t = r.t;
        w.svarint(chunks_.event_delta(t));
        w.varint(r.designator);
        w.varint(r.previous);
        break;
      }
      case RecordType::kDesignatorResolve: {
        auto r = load<detail::RawDesignatorResolve>(raw);
        t = r.t;
        w.svarint(chunks_.event_delta(t));
        w.varint(r.designator);
        w.varint(r.value);
        break;
      }
      case RecordType::kOccasionBegin:
      case RecordType::kOccasionEnd:
      case RecordType::kEvent: {
        auto r = load<detail::RawTermEvent>(raw);
        t = r.t;
        w.svarint(chunks_.event_delta(t));
        w.varint(r.term);
        break;
      }
      case RecordType::kPoseSample: {
        auto r = load<detail::RawPose>(raw);
        t = r.t;
        w.svarint(chunks_.event_delta(t));
        w.varint(r.frame);
        detail::PoseHistory& history = chunks_.poses()[r.frame];
        std::array<std::uint64_t, format::kPoseComponents> bits;
        for (std::size_t i = 0; i < bits.size(); ++i) {
          bits[i] = detail::double_bits(r.v[i]);
          w.svarint(static_cast<std::int64_t>(bits[i] - history.predict(i)));
        }
        history.push(bits);
        break;
      }
      case RecordType::kAnnotation: {
        auto r = load<detail::RawAnnotation>(raw);
        t = r.t;
        w.svarint(chunks_.event_delta(t));
        w.varint(r.key);
        w.bytes(raw + sizeof r, r.length);
        break;
      }
      default:
        return;  // not produced by emit()
    }
    chunks_.append(type, true, t);
    ++type_counts_[static_cast<std::size_t>(type)];
    events_.fetch_add(1, std::memory_order_relaxed);
  }

  // ---------- interning (intern_mu_ held) ----------
  SymbolId symbol_locked(std::string_view text) {
    text = detail::utf8_prefix(text, format::kMaxSymbolBytes);
    auto it = symbols_.find(text);
    if (it != symbols_.end()) return it->second;
    auto id = static_cast<SymbolId>(symbols_.size() + 1);
    symbols_.emplace(std::string(text), id);
    defs_interned_.store(defs_interned_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    ByteWriter w(pending_defs_);
    w.u8(static_cast<std::uint8_t>(RecordType::kSymbolDef));
    ByteWriter idw(scratch_);
    scratch_.clear();
    idw.varint(id);
    w.varint(scratch_.size() + text.size());
    w.bytes(scratch_.data(), scratch_.size());
    w.bytes(text.data(), text.size());
    return id;
  }

  // Interns the term whose kind and fields are in key_.
  TermId term_locked(TermInfo info) {
    std::string key(reinterpret_cast<const char*>(key_.data()), key_.size());
    auto it = terms_.find(key);
    if (it != terms_.end()) return it->second;
    auto id = static_cast<TermId>(term_info_.size());
    terms_.emplace(std::move(key), id);
    term_info_.push_back(info);
    defs_interned_.store(defs_interned_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    scratch_.clear();
    ByteWriter idw(scratch_);
    idw.varint(id);
    ByteWriter w(pending_defs_);
    w.u8(static_cast<std::uint8_t>(RecordType::kTermDef));
    w.varint(scratch_.size() + key_.size());
    w.bytes(scratch_.data(), scratch_.size());
    w.bytes(key_.data(), key_.size());
    return id;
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
    key_.clear();
    ByteWriter w(key_);
    w.u8(static_cast<std::uint8_t>(TermKind::kCompound));
    w.varint(f);
    w.varint(args.size());
    for (TermId a : args) w.varint(a);
    return term_locked(info);
  }

  TermId pose_locked(const Pose& pose) {
    if (!pose.position.allFinite() || !pose.orientation.coeffs().allFinite()) {  // #14 item 3
      values_rejected_.fetch_add(1, std::memory_order_relaxed);
      return kNoTerm;
    }
    key_.clear();
    ByteWriter w(key_);
    w.u8(static_cast<std::uint8_t>(TermKind::kPose));
    const Eigen::Quaterniond& q = pose.orientation;
    for (double v : {pose.position.x(), pose.position.y(), pose.position.z(), q.w(), q.x(), q.y(), q.z()})
      w.f64(v);
    return term_locked({1, 1});
  }

  TermId term_tree_locked(const Term& t, std::uint32_t depth) {
    if (depth > format::kMaxTermDepth) return kNoTerm;
    key_.clear();
    ByteWriter w(key_);
    switch (t.kind()) {
      case TermKind::kAtom: {
        SymbolId s = symbol_locked(t.name());
        key_.clear();
        w.u8(static_cast<std::uint8_t>(TermKind::kAtom));
        w.varint(s);
        return term_locked({1, 1});
      }
      case TermKind::kInteger:
        w.u8(static_cast<std::uint8_t>(TermKind::kInteger));
        w.svarint(t.int_value());
        return term_locked({1, 1});
      case TermKind::kFloat:
        w.u8(static_cast<std::uint8_t>(TermKind::kFloat));
        w.f64(t.float_value());
        return term_locked({1, 1});
      case TermKind::kString: {
        w.u8(static_cast<std::uint8_t>(TermKind::kString));
        std::string_view text = detail::utf8_prefix(t.name(), format::kMaxSymbolBytes);
        w.bytes(text.data(), text.size());
        return term_locked({1, 1});
      }
      case TermKind::kDesignator:
        w.u8(static_cast<std::uint8_t>(TermKind::kDesignator));
        w.varint(t.designator_id());
        return term_locked({1, 1});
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
  std::vector<std::uint8_t> pending_defs_;
  std::vector<std::uint8_t> key_;
  std::vector<std::uint8_t> scratch_;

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
