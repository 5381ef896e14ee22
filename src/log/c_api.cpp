// The C API (include/cramq/log/cramq_log.h): a thin shell over cramq::log::Writer and Reader that
// keeps C++ exceptions and types on this side of the boundary.
#include "cramq/log/cramq_log.h"

#include <chrono>
#include <cstring>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "cramq/log/format.h"
#include "cramq/log/reader.h"
#include "cramq/log/writer.h"

struct cramq_log_writer {
  std::unique_ptr<cramq::log::Writer> writer;
};

namespace {

using cramq::Status;
using cramq::StatusCode;

thread_local std::string t_last_error;

cramq_log_status to_c(const Status& s) {
  if (s.is_ok()) return CRAMQ_LOG_OK;
  t_last_error = s.to_string();
  switch (s.code()) {
    case StatusCode::kOk:
      return CRAMQ_LOG_OK;
    case StatusCode::kInvalidArgument:
      return CRAMQ_LOG_INVALID_ARGUMENT;
    case StatusCode::kNotFound:
      return CRAMQ_LOG_NOT_FOUND;
    case StatusCode::kCorruption:
      return CRAMQ_LOG_CORRUPTION;
    case StatusCode::kIOError:
      return CRAMQ_LOG_IO_ERROR;
    case StatusCode::kNotSupported:
      return CRAMQ_LOG_NOT_SUPPORTED;
    default:
      return CRAMQ_LOG_INTERNAL;
  }
}

cramq_log_status invalid(const char* what) {
  t_last_error = std::string("InvalidArgument: ") + what;
  return CRAMQ_LOG_INVALID_ARGUMENT;
}

// Runs f, turning any exception (only std::bad_alloc is possible) into `fallback`.
template <typename F, typename R>
R guarded(F&& f, R fallback) {
  try {
    return f();
  } catch (const std::exception& e) {
    t_last_error = std::string("Internal: ") + e.what();
    return fallback;
  } catch (...) {
    t_last_error = "Internal: unknown exception";
    return fallback;
  }
}

bool valid_status(int s) {
  return s >= CRAMQ_TASK_CREATED && s <= CRAMQ_TASK_EVAPORATED;
}

}  // namespace

extern "C" {

const char* cramq_log_last_error(void) {
  return t_last_error.c_str();
}

const char* cramq_log_format_version(void) {
  static const std::string kVersion = std::to_string(cramq::log::format::kMajorVersion) + "." +
                                      std::to_string(cramq::log::format::kMinorVersion);
  return kVersion.c_str();
}

cramq_log_status cramq_log_writer_open(const char* path, const char* metadata_json, int flush_interval_ms,
                                       int compress, cramq_log_writer** out) {
  if (out == nullptr) return invalid("cramq_log_writer_open: out is NULL");
  *out = nullptr;
  if (path == nullptr) return invalid("cramq_log_writer_open: path is NULL");
  return guarded(
      [&] {
        cramq::log::WriterOptions options;
        options.path = path;
        if (flush_interval_ms > 0) options.flush_interval = std::chrono::milliseconds(flush_interval_ms);
        options.compression = compress != 0 ? cramq::log::Compression::kZstd : cramq::log::Compression::kNone;
        cramq::log::EpisodeInfo info;
        if (metadata_json != nullptr) info.metadata_json = metadata_json;
        auto w = cramq::log::Writer::open(options, info);
        if (!w.is_ok()) return to_c(w.status());
        *out = new cramq_log_writer{std::move(w).value()};
        return CRAMQ_LOG_OK;
      },
      CRAMQ_LOG_INTERNAL);
}

void cramq_log_writer_uuid(const cramq_log_writer* w, char out[37]) {
  if (w == nullptr || out == nullptr) return;
  std::string s = cramq::log::uuid_to_string(w->writer->uuid());
  std::memcpy(out, s.c_str(), 37);
}

int64_t cramq_log_now(cramq_log_writer* w) {
  return w == nullptr ? 0 : w->writer->clock().now();
}

int64_t cramq_log_time_of_monotonic_ns(cramq_log_writer* w, int64_t monotonic_ns) {
  if (w == nullptr) return 0;
  return w->writer->clock().at(std::chrono::steady_clock::time_point(std::chrono::nanoseconds(monotonic_ns)));
}

int64_t cramq_log_time_of_unix_ns(cramq_log_writer* w, int64_t unix_ns) {
  if (w == nullptr) return 0;
  return w->writer->clock().at(std::chrono::system_clock::time_point(
      std::chrono::duration_cast<std::chrono::system_clock::duration>(std::chrono::nanoseconds(unix_ns))));
}

int64_t cramq_log_time_of_stamp(cramq_log_writer* w, int64_t sec, uint32_t nanosec) {
  return w == nullptr ? 0 : w->writer->clock().at_stamp(sec, nanosec);
}

void cramq_log_set_stamp_origin(cramq_log_writer* w, int64_t sec, uint32_t nanosec) {
  if (w != nullptr) w->writer->clock().set_stamp_origin(sec, nanosec);
}

cramq_log_status cramq_log_writer_flush(cramq_log_writer* w) {
  if (w == nullptr) return invalid("cramq_log_writer_flush: writer is NULL");
  return guarded([&] { return to_c(w->writer->flush()); }, CRAMQ_LOG_INTERNAL);
}

cramq_log_status cramq_log_writer_close(cramq_log_writer* w) {
  if (w == nullptr) return invalid("cramq_log_writer_close: writer is NULL");
  return guarded([&] { return to_c(w->writer->close()); }, CRAMQ_LOG_INTERNAL);
}

void cramq_log_writer_free(cramq_log_writer* w) {
  if (w == nullptr) return;
  guarded(
      [&] {
        (void)w->writer->close();
        return 0;
      },
      0);
  delete w;
}

uint32_t cramq_log_symbol(cramq_log_writer* w, const char* text) {
  if (w == nullptr || text == nullptr) return 0;
  return guarded([&] { return w->writer->symbol(text); }, 0u);
}
uint32_t cramq_log_atom(cramq_log_writer* w, const char* name) {
  if (w == nullptr || name == nullptr) return 0;
  return guarded([&] { return w->writer->atom(name); }, 0u);
}
uint32_t cramq_log_integer(cramq_log_writer* w, int64_t value) {
  if (w == nullptr) return 0;
  return guarded([&] { return w->writer->integer(value); }, 0u);
}
uint32_t cramq_log_real(cramq_log_writer* w, double value) {
  if (w == nullptr) return 0;
  return guarded([&] { return w->writer->real(value); }, 0u);
}
uint32_t cramq_log_string(cramq_log_writer* w, const char* value) {
  if (w == nullptr || value == nullptr) return 0;
  return guarded([&] { return w->writer->string(value); }, 0u);
}
uint32_t cramq_log_compound(cramq_log_writer* w, const char* functor, const uint32_t* args, size_t n_args) {
  if (w == nullptr || functor == nullptr || (args == nullptr && n_args != 0)) return 0;
  return guarded([&] { return w->writer->compound(functor, std::span<const uint32_t>(args, n_args)); }, 0u);
}
uint32_t cramq_log_designator_ref(cramq_log_writer* w, uint64_t designator) {
  if (w == nullptr) return 0;
  return guarded([&] { return w->writer->designator_ref(designator); }, 0u);
}
uint32_t cramq_log_pose_term(cramq_log_writer* w, const double pose[7]) {
  if (w == nullptr || pose == nullptr) return 0;
  return guarded(
      [&] {
        cramq::Pose p;
        p.position = {pose[0], pose[1], pose[2]};
        p.orientation = Eigen::Quaterniond(pose[3], pose[4], pose[5], pose[6]);
        return w->writer->pose_term(p);
      },
      0u);
}

uint64_t cramq_log_new_task_id(cramq_log_writer* w) {
  return w == nullptr ? 0 : w->writer->new_task_id();
}
uint64_t cramq_log_new_designator_id(cramq_log_writer* w) {
  return w == nullptr ? 0 : w->writer->new_designator_id();
}
uint64_t cramq_log_new_failure_id(cramq_log_writer* w) {
  return w == nullptr ? 0 : w->writer->new_failure_id();
}

// The event functions cannot throw (the hot path does not allocate after a thread's first event, and
// the first event's buffer allocation failing is the only exception): guarded anyway, cheaply.
void cramq_log_task_begin(cramq_log_writer* w, uint64_t task, uint64_t parent, uint32_t name, uint32_t goal,
                          int64_t t) {
  if (w == nullptr) return;
  guarded([&] { return w->writer->task_begin(task, parent, name, goal, t), 0; }, 0);
}
void cramq_log_task_status(cramq_log_writer* w, uint64_t task, int status, int64_t t) {
  if (w == nullptr || !valid_status(status)) return;
  guarded([&] { return w->writer->task_status(task, static_cast<cramq::log::TaskStatus>(status), t), 0; }, 0);
}
void cramq_log_task_end(cramq_log_writer* w, uint64_t task, int outcome, uint32_t result, int64_t t) {
  if (w == nullptr || !valid_status(outcome)) return;
  guarded(
      [&] { return w->writer->task_end(task, static_cast<cramq::log::TaskStatus>(outcome), result, t), 0; },
      0);
}
void cramq_log_failure(cramq_log_writer* w, uint64_t failure, uint64_t task, uint32_t class_name,
                       const uint32_t* attr_names, const uint32_t* attr_values, size_t n_attrs, int64_t t) {
  if (w == nullptr || (n_attrs != 0 && (attr_names == nullptr || attr_values == nullptr))) return;
  guarded(
      [&] {
        // A small fixed buffer keeps the common case allocation-free.
        cramq::log::FailureAttribute local[16];
        std::vector<cramq::log::FailureAttribute> heap;
        cramq::log::FailureAttribute* attrs = local;
        if (n_attrs > 16) {
          heap.resize(n_attrs);
          attrs = heap.data();
        }
        for (size_t i = 0; i < n_attrs; ++i) attrs[i] = {attr_names[i], attr_values[i]};
        w->writer->failure(failure, task, class_name,
                           std::span<const cramq::log::FailureAttribute>(attrs, n_attrs), t);
        return 0;
      },
      0);
}
void cramq_log_fluent(cramq_log_writer* w, uint32_t fluent, uint32_t value, int64_t t) {
  if (w == nullptr) return;
  guarded([&] { return w->writer->fluent(fluent, value, t), 0; }, 0);
}
void cramq_log_designator_create(cramq_log_writer* w, uint64_t designator, int type,
                                 const uint32_t* properties, size_t n_properties, int64_t t) {
  if (w == nullptr || type < 1 || type > 3 || (properties == nullptr && n_properties != 0)) return;
  guarded(
      [&] {
        w->writer->designator_create(designator, static_cast<cramq::log::DesignatorType>(type),
                                     std::span<const uint32_t>(properties, n_properties), t);
        return 0;
      },
      0);
}
void cramq_log_designator_property(cramq_log_writer* w, uint64_t designator, uint32_t property, int asserted,
                                   int64_t t) {
  if (w == nullptr) return;
  guarded([&] { return w->writer->designator_property(designator, property, asserted != 0, t), 0; }, 0);
}
void cramq_log_designator_equate(cramq_log_writer* w, uint64_t designator, uint64_t previous, int64_t t) {
  if (w == nullptr) return;
  guarded([&] { return w->writer->designator_equate(designator, previous, t), 0; }, 0);
}
void cramq_log_designator_resolve(cramq_log_writer* w, uint64_t designator, uint32_t value, int64_t t) {
  if (w == nullptr) return;
  guarded([&] { return w->writer->designator_resolve(designator, value, t), 0; }, 0);
}
void cramq_log_occasion_begin(cramq_log_writer* w, uint32_t occasion, int64_t t) {
  if (w == nullptr) return;
  guarded([&] { return w->writer->occasion_begin(occasion, t), 0; }, 0);
}
void cramq_log_occasion_end(cramq_log_writer* w, uint32_t occasion, int64_t t) {
  if (w == nullptr) return;
  guarded([&] { return w->writer->occasion_end(occasion, t), 0; }, 0);
}
void cramq_log_event(cramq_log_writer* w, uint32_t event, int64_t t) {
  if (w == nullptr) return;
  guarded([&] { return w->writer->event(event, t), 0; }, 0);
}
void cramq_log_pose(cramq_log_writer* w, uint32_t frame, int64_t t, double x, double y, double z, double qw,
                    double qx, double qy, double qz) {
  if (w == nullptr) return;
  guarded([&] { return w->writer->pose(frame, t, {x, y, z}, Eigen::Quaterniond(qw, qx, qy, qz)), 0; }, 0);
}
void cramq_log_annotation(cramq_log_writer* w, uint32_t key, const char* text, int64_t t) {
  if (w == nullptr || text == nullptr) return;
  guarded([&] { return w->writer->annotation(key, text, t), 0; }, 0);
}

cramq_log_status cramq_log_verify(const char* path, cramq_log_verify_result* out) {
  if (path == nullptr || out == nullptr) return invalid("cramq_log_verify: NULL argument");
  return guarded(
      [&] {
        auto reader = cramq::log::Reader::open(path);
        if (!reader.is_ok()) return to_c(reader.status());
        cramq::log::Record record;
        for (;;) {
          auto more = (*reader)->next(record);
          if (!more.is_ok()) return to_c(more.status());
          if (!*more) break;
        }
        const cramq::log::ReadStats& s = (*reader)->stats();
        out->events = s.events;
        out->chunks = s.chunks_read;
        out->bytes_dropped = s.bytes_dropped;
        out->integrity = static_cast<int>(s.integrity);
        return CRAMQ_LOG_OK;
      },
      CRAMQ_LOG_INTERNAL);
}

}  // extern "C"
