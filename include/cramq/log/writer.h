// cramq::log::Writer — how an executor records an episode.
//
// Threading: every method is safe to call from any number of threads at once.
// Hot path: the event methods (task_begin ... annotation) copy a compact record into a buffer owned by
// the calling thread; once that thread has written one event ("warm"), they take no lock and allocate
// nothing. A background thread drains the buffers every flush_interval, builds chunks, compresses,
// checksums and writes them. When a thread's buffer is full the producer waits for the background
// thread (back-pressure), it never drops an event.
// Interning (symbol(), atom(), compound(), term(), ...) is the cold path: it takes a lock and may
// allocate; call it once per distinct value and keep the id.
// Errors: an I/O error in the background thread is kept; flush() and close() return it, status()
// shows it at any time. Events submitted after an error are discarded (the file is already damaged).
// Crash safety: with ChunkBoundaries::kEveryFlush, what was handed to the writer more than
// flush_interval ago is on disk (written with write(2); `sync_to_disk` adds fdatasync); with kContent,
// all of it but the chunk still open (at most chunk_bytes of records). A killed process leaves a file
// the Reader salvages.
// Determinism: with kContent, one producer thread and fixed EpisodeInfo (uuid, wall clock), the same
// calls give the same bytes, whatever the timing of the background thread.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include <Eigen/Geometry>

#include "cramq/core/status.h"
#include "cramq/core/term.h"
#include "cramq/log/episode_clock.h"
#include "cramq/log/records.h"

namespace cramq::log {

enum class Compression : std::uint8_t { kNone = 0, kZstd = 1 };

// Where a chunk ends (docs/log-format.md, "Chunk boundaries").
enum class ChunkBoundaries : std::uint8_t {
  // At chunk_bytes and at every background cycle (each flush_interval, a producer buffer half full,
  // flush()): the least loss on a crash, boundaries depend on timing.
  kEveryFlush = 0,
  // Only where the encoded records reach chunk_bytes, and at flush() and close(): a cycle writes the
  // chunks completed so far and keeps the open one, so the boundaries depend on content alone.
  kContent = 1,
};

struct WriterOptions {
  // Where the log goes. Ignored when null_sink is set.
  std::string path;
  // Do everything except write bytes: for measuring the cost of logging itself.
  bool null_sink = false;
  std::chrono::milliseconds flush_interval{50};
  Compression compression = Compression::kZstd;
  int zstd_level = 3;
  // A chunk is closed when its uncompressed payload reaches this size (clamped to 4 KiB .. 32 MiB),
  // and as chunk_boundaries says.
  std::size_t chunk_bytes = 1 << 20;
  ChunkBoundaries chunk_boundaries = ChunkBoundaries::kEveryFlush;
  // Called on the writer's background thread after each record chunk was written, with the number of
  // record chunks written so far; must not call back into the writer. May be empty.
  std::function<void(std::uint64_t chunks)> chunk_written;
  // Size of each producer thread's buffer.
  std::size_t thread_buffer_bytes = 1 << 20;
  bool sync_to_disk = false;
};

struct EpisodeInfo {
  Uuid uuid{};                           // all zero: the writer makes a random (v4) UUID
  std::int64_t wall_clock_start_ns = 0;  // 0: now
  std::string metadata_json = "{}";      // a JSON object; "name" and "scenario" are shown by tools
};

struct WriterStats {
  std::uint64_t events = 0;  // event records accepted (not counting symbol/term definitions)
  std::uint64_t chunks = 0;
  std::uint64_t bytes_uncompressed = 0;
  std::uint64_t bytes_written = 0;
  // Pose samples not logged and pose terms not interned (kNoTerm) because a component was NaN or
  // infinite: such a value cannot be stored or compared downstream, and one of them must not cost the
  // episode (readers drop any that reach a file, docs/log-format.md).
  std::uint64_t values_rejected = 0;
};

class Writer {
 public:
  // Creates the file (truncating an existing one) and writes the header. Refused (InvalidArgument):
  // metadata that is not a JSON object, larger than 1 MiB or nested deeper than 64 levels.
  static Result<std::unique_ptr<Writer>> open(const WriterOptions& options, const EpisodeInfo& episode);
  virtual ~Writer() = default;  // closes (errors are then only visible through status() before)

  virtual const Uuid& uuid() const = 0;
  // Episode time from the executor's clocks (episode_clock.h): time 0 is when open() returned on the
  // steady clock, and EpisodeInfo's wall-clock start on the system clock and for stamps.
  // `writer.task_end(task, TaskStatus::kDone, kNoTerm, writer.clock().now())`.
  virtual EpisodeClock& clock() = 0;

  // --- interning: cold path, thread-safe, each distinct value gets one id for the whole log ---
  virtual SymbolId symbol(std::string_view text) = 0;
  virtual TermId atom(std::string_view name) = 0;
  virtual TermId integer(std::int64_t value) = 0;
  virtual TermId real(double value) = 0;
  virtual TermId string(std::string_view value) = 0;
  virtual TermId compound(std::string_view functor, std::span<const TermId> args) = 0;
  virtual TermId designator_ref(DesignatorId designator) = 0;
  virtual TermId pose_term(const Pose& pose) = 0;
  // Interns a whole term tree.
  virtual TermId term(const Term& term) = 0;

  // --- ids for entities, unique within this log, starting at 1 ---
  virtual TaskId new_task_id() = 0;
  virtual DesignatorId new_designator_id() = 0;
  virtual FailureId new_failure_id() = 0;

  // --- hot path: the events ---
  virtual void task_begin(TaskId task, TaskId parent, SymbolId name, TermId goal, TimeNs t) = 0;
  virtual void task_status(TaskId task, TaskStatus status, TimeNs t) = 0;
  virtual void task_end(TaskId task, TaskStatus outcome, TermId result, TimeNs t) = 0;
  virtual void failure(FailureId failure, TaskId task, SymbolId class_name,
                       std::span<const FailureAttribute> attributes, TimeNs t) = 0;
  virtual void fluent(SymbolId fluent, TermId value, TimeNs t) = 0;
  virtual void designator_create(DesignatorId designator, DesignatorType type,
                                 std::span<const TermId> properties, TimeNs t) = 0;
  virtual void designator_property(DesignatorId designator, TermId property, bool asserted, TimeNs t) = 0;
  virtual void designator_equate(DesignatorId designator, DesignatorId previous, TimeNs t) = 0;
  virtual void designator_resolve(DesignatorId designator, TermId value, TimeNs t) = 0;
  virtual void occasion_begin(TermId occasion, TimeNs t) = 0;
  virtual void occasion_end(TermId occasion, TimeNs t) = 0;
  virtual void event(TermId event, TimeNs t) = 0;
  virtual void pose(SymbolId frame, TimeNs t, const Eigen::Vector3d& position,
                    const Eigen::Quaterniond& orientation) = 0;
  // Text longer than kMaxAnnotationBytes (format.h) is cut there, on a UTF-8 character boundary (so
  // are symbols and strings at kMaxSymbolBytes). A pose with a NaN or infinite component is not
  // logged; it is counted in WriterStats::values_rejected.
  virtual void annotation(SymbolId key, std::string_view text, TimeNs t) = 0;

  // Blocks until every event submitted before the call is written; returns the first error seen.
  virtual Status flush() = 0;
  // flush(), then the summary (counts, chunk index); the file is complete. Idempotent.
  virtual Status close() = 0;
  virtual Status status() const = 0;
  virtual WriterStats stats() const = 0;
};

}  // namespace cramq::log
