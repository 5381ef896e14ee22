/* cramq_log.h — the C API of the cramq episode log writer, for executors in C, Common Lisp (CFFI),
 * Python (ctypes) and anything else with a C FFI. Link libcramq_log_c (a shared library).
 *
 * Contracts:
 *  - Handles are opaque. A writer handle is safe to use from many threads at once, exactly like
 *    cramq::log::Writer (include/cramq/log/writer.h): the event functions are the hot path (no lock,
 *    no allocation once a thread has written one event); the interning functions take a lock.
 *  - No C++ exception crosses this API. Functions that can fail return a cramq_log_status; the message
 *    of the calling thread's last failure is cramq_log_last_error() (valid until that thread's next
 *    failing call).
 *  - Interning functions return 0 (no id) on failure: a NULL argument, an argument id that was never
 *    returned by this writer, or a term deeper/larger than the format allows.
 *  - Times are int64 nanoseconds since the episode start. Ids are as in records.h.
 */
#ifndef CRAMQ_LOG_CRAMQ_LOG_H_
#define CRAMQ_LOG_CRAMQ_LOG_H_

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The library is built with hidden visibility; everything declared here is exported. */
#if defined(__GNUC__)
#pragma GCC visibility push(default)
#endif

typedef enum cramq_log_status {
  CRAMQ_LOG_OK = 0,
  CRAMQ_LOG_INVALID_ARGUMENT = 1,
  CRAMQ_LOG_NOT_FOUND = 2,
  CRAMQ_LOG_CORRUPTION = 3,
  CRAMQ_LOG_IO_ERROR = 4,
  CRAMQ_LOG_NOT_SUPPORTED = 5,
  CRAMQ_LOG_INTERNAL = 6
} cramq_log_status;

/* Task statuses and designator types: the numbers of records.h. */
enum {
  CRAMQ_TASK_CREATED = 1,
  CRAMQ_TASK_ACTIVE = 2,
  CRAMQ_TASK_DONE = 3,
  CRAMQ_TASK_FAILED = 4,
  CRAMQ_TASK_EVAPORATED = 5
};
enum { CRAMQ_DESIGNATOR_OBJECT = 1, CRAMQ_DESIGNATOR_LOCATION = 2, CRAMQ_DESIGNATOR_ACTION = 3 };

typedef struct cramq_log_writer cramq_log_writer;

const char* cramq_log_last_error(void);
/* The library's version, e.g. "1.0" (log format major.minor). */
const char* cramq_log_format_version(void);

/* Creates the log at `path` (truncating it). metadata_json: a JSON object or NULL for "{}".
 * flush_interval_ms <= 0 means the default (50 ms). compress: 1 zstd, 0 none. */
cramq_log_status cramq_log_writer_open(const char* path, const char* metadata_json, int flush_interval_ms,
                                       int compress, cramq_log_writer** out);
/* The episode UUID as 36 characters plus NUL into out[37]. */
void cramq_log_writer_uuid(const cramq_log_writer* w, char out[37]);
/* Blocks until every event submitted before is written. */
cramq_log_status cramq_log_writer_flush(cramq_log_writer* w);
/* Flushes, writes the summary and closes the file; idempotent. */
cramq_log_status cramq_log_writer_close(cramq_log_writer* w);
/* Closes (if not yet closed) and frees the handle. NULL is allowed. */
void cramq_log_writer_free(cramq_log_writer* w);

/* --- episode time from the executor's clocks (cramq/log/episode_clock.h) ---
 * Every event's t is ns since the episode start. Time 0 is when cramq_log_writer_open returned on the
 * monotonic clock (CLOCK_MONOTONIC, std::chrono::steady_clock), and the episode's wall-clock start on
 * the system clock (CLOCK_REALTIME) and for ROS-style stamps. Results saturate; earlier is negative.
 * A NULL writer gives 0. */
int64_t cramq_log_now(cramq_log_writer* w);
int64_t cramq_log_time_of_monotonic_ns(cramq_log_writer* w, int64_t monotonic_ns);
int64_t cramq_log_time_of_unix_ns(cramq_log_writer* w, int64_t unix_ns);
/* A stamp {sec, nanosec} (builtin_interfaces/msg/Time); nanosec below 1,000,000,000. */
int64_t cramq_log_time_of_stamp(cramq_log_writer* w, int64_t sec, uint32_t nanosec);
/* Makes the stamp {sec, nanosec} episode time 0 for cramq_log_time_of_stamp (simulated time). */
void cramq_log_set_stamp_origin(cramq_log_writer* w, int64_t sec, uint32_t nanosec);

/* --- interning (cold path) --- */
uint32_t cramq_log_symbol(cramq_log_writer* w, const char* text);
uint32_t cramq_log_atom(cramq_log_writer* w, const char* name);
uint32_t cramq_log_integer(cramq_log_writer* w, int64_t value);
uint32_t cramq_log_real(cramq_log_writer* w, double value);
uint32_t cramq_log_string(cramq_log_writer* w, const char* value);
uint32_t cramq_log_compound(cramq_log_writer* w, const char* functor, const uint32_t* args, size_t n_args);
uint32_t cramq_log_designator_ref(cramq_log_writer* w, uint64_t designator);
/* pose: x y z qw qx qy qz */
uint32_t cramq_log_pose_term(cramq_log_writer* w, const double pose[7]);

/* --- entity ids, unique within the log, from 1 --- */
uint64_t cramq_log_new_task_id(cramq_log_writer* w);
uint64_t cramq_log_new_designator_id(cramq_log_writer* w);
uint64_t cramq_log_new_failure_id(cramq_log_writer* w);

/* --- events (hot path) --- */
void cramq_log_task_begin(cramq_log_writer* w, uint64_t task, uint64_t parent, uint32_t name, uint32_t goal,
                          int64_t t);
void cramq_log_task_status(cramq_log_writer* w, uint64_t task, int status, int64_t t);
void cramq_log_task_end(cramq_log_writer* w, uint64_t task, int outcome, uint32_t result, int64_t t);
/* attribute i is (attr_names[i], attr_values[i]); both arrays have n_attrs entries (may be NULL if 0). */
void cramq_log_failure(cramq_log_writer* w, uint64_t failure, uint64_t task, uint32_t class_name,
                       const uint32_t* attr_names, const uint32_t* attr_values, size_t n_attrs, int64_t t);
void cramq_log_fluent(cramq_log_writer* w, uint32_t fluent, uint32_t value, int64_t t);
void cramq_log_designator_create(cramq_log_writer* w, uint64_t designator, int type,
                                 const uint32_t* properties, size_t n_properties, int64_t t);
void cramq_log_designator_property(cramq_log_writer* w, uint64_t designator, uint32_t property, int asserted,
                                   int64_t t);
void cramq_log_designator_equate(cramq_log_writer* w, uint64_t designator, uint64_t previous, int64_t t);
void cramq_log_designator_resolve(cramq_log_writer* w, uint64_t designator, uint32_t value, int64_t t);
void cramq_log_occasion_begin(cramq_log_writer* w, uint32_t occasion, int64_t t);
void cramq_log_occasion_end(cramq_log_writer* w, uint32_t occasion, int64_t t);
void cramq_log_event(cramq_log_writer* w, uint32_t event, int64_t t);
void cramq_log_pose(cramq_log_writer* w, uint32_t frame, int64_t t, double x, double y, double z, double qw,
                    double qx, double qy, double qz);
void cramq_log_annotation(cramq_log_writer* w, uint32_t key, const char* text, int64_t t);

/* --- reading back: a whole-file check, for tests and tools in other languages --- */
typedef struct cramq_log_verify_result {
  uint64_t events;        /* event records read */
  uint64_t chunks;        /* chunks read */
  uint64_t bytes_dropped; /* bytes skipped as damaged */
  int integrity;          /* 0 complete, 1 truncated, 2 damaged */
} cramq_log_verify_result;
/* Reads the whole log. Returns CRAMQ_LOG_OK when it could be read (damaged or not: see integrity). */
cramq_log_status cramq_log_verify(const char* path, cramq_log_verify_result* out);

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif

#ifdef __cplusplus
}
#endif

#endif /* CRAMQ_LOG_CRAMQ_LOG_H_ */
