/* Drives the C API from C: logs a small episode with every event type, checks the error paths, and
 * reads the log back with cramq_log_verify. Exit status 0 when everything held. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cramq/log/cramq_log.h"

static int failures = 0;
#define CHECK(cond)                                                            \
  do {                                                                         \
    if (!(cond)) {                                                             \
      fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                              \
    }                                                                          \
  } while (0)

int main(int argc, char** argv) {
  char path[512];
  snprintf(path, sizeof path, "%s/c_api_test_%ld.cramlog", argc > 1 ? argv[1] : "/tmp", (long)getpid());

  cramq_log_writer* w = NULL;
  /* Error paths: bad metadata, unwritable path, NULL out. */
  CHECK(cramq_log_writer_open(path, "not json", 0, 1, &w) == CRAMQ_LOG_INVALID_ARGUMENT);
  CHECK(w == NULL);
  CHECK(strstr(cramq_log_last_error(), "metadata") != NULL);
  CHECK(cramq_log_writer_open("/nonexistent-dir/x.cramlog", NULL, 0, 1, &w) == CRAMQ_LOG_IO_ERROR);
  CHECK(cramq_log_writer_open(path, NULL, 0, 1, NULL) == CRAMQ_LOG_INVALID_ARGUMENT);

  CHECK(cramq_log_writer_open(path, "{\"name\":\"c-api\",\"scenario\":\"test\"}", 10, 1, &w) == CRAMQ_LOG_OK);
  if (w == NULL) return 1;
  char uuid[37];
  cramq_log_writer_uuid(w, uuid);
  CHECK(strlen(uuid) == 36 && uuid[8] == '-');

  /* The clock helpers (#16 item 7): monotonic time counts from the open, stamps from the wall-clock
   * start unless an origin stamp is set, and the results saturate instead of overflowing. */
  {
    struct timespec mono, wall;
    clock_gettime(CLOCK_MONOTONIC, &mono);
    clock_gettime(CLOCK_REALTIME, &wall);
    int64_t now = cramq_log_now(w);
    CHECK(now >= 0 && now < 60LL * 1000000000LL);
    int64_t mono_ns = (int64_t)mono.tv_sec * 1000000000LL + mono.tv_nsec;
    int64_t at_mono = cramq_log_time_of_monotonic_ns(w, mono_ns);
    CHECK(at_mono >= 0 && at_mono <= cramq_log_now(w));
    CHECK(cramq_log_time_of_monotonic_ns(w, mono_ns + 5000) == at_mono + 5000);
    int64_t wall_ns = (int64_t)wall.tv_sec * 1000000000LL + wall.tv_nsec;
    int64_t at_wall = cramq_log_time_of_unix_ns(w, wall_ns);
    CHECK(at_wall > -1000000000LL && at_wall < 60LL * 1000000000LL);
    CHECK(cramq_log_time_of_stamp(w, (int64_t)wall.tv_sec, (uint32_t)wall.tv_nsec) == at_wall);
    cramq_log_set_stamp_origin(w, 100, 500);
    CHECK(cramq_log_time_of_stamp(w, 100, 500) == 0);
    CHECK(cramq_log_time_of_stamp(w, 101, 0) == 999999500LL);
    CHECK(cramq_log_time_of_stamp(w, 99, 0) == -1000000500LL);
    CHECK(cramq_log_time_of_stamp(w, INT64_MAX, 0) == INT64_MAX - 1);
    CHECK(cramq_log_time_of_stamp(w, INT64_MIN, 0) == INT64_MIN);
    CHECK(cramq_log_now(NULL) == 0);
  }

  uint32_t robot = cramq_log_atom(w, "Robot");
  uint32_t table = cramq_log_atom(w, "Table");
  uint32_t cup = cramq_log_atom(w, "Cup1");
  uint32_t loc_args[2] = {robot, table};
  uint32_t loc = cramq_log_compound(w, "Loc", loc_args, 2);
  uint32_t achieve = cramq_log_compound(w, "Achieve", &loc, 1);
  uint32_t green_arg = cramq_log_atom(w, "Green");
  uint32_t green = cramq_log_compound(w, "Color", &green_arg, 1);
  uint32_t bogus = 999999;
  CHECK(cramq_log_compound(w, "F", &bogus, 1) == 0); /* undefined argument id */
  CHECK(cramq_log_atom(w, NULL) == 0);
  CHECK(robot != 0 && loc != 0 && achieve != 0 && cramq_log_atom(w, "Robot") == robot);
  double pose[7] = {1.0, 2.0, 0.0, 1.0, 0.0, 0.0, 0.0};
  uint32_t pose_term = cramq_log_pose_term(w, pose);
  uint32_t n42 = cramq_log_integer(w, 42);
  uint32_t half = cramq_log_real(w, 0.5);
  uint32_t text = cramq_log_string(w, "hello");
  CHECK(pose_term && n42 && half && text);

  uint32_t navigate = cramq_log_symbol(w, "navigate");
  uint32_t cls = cramq_log_symbol(w, "NavigationFailed");
  uint32_t attr = cramq_log_symbol(w, "target");
  uint32_t frame = cramq_log_symbol(w, "Robot");
  uint32_t note = cramq_log_symbol(w, "note");
  uint32_t fluent = cramq_log_symbol(w, "robot-busy");

  uint64_t task = cramq_log_new_task_id(w);
  uint64_t d = cramq_log_new_designator_id(w);
  uint64_t f = cramq_log_new_failure_id(w);
  CHECK(task == 1 && d == 1 && f == 1);
  uint32_t dref = cramq_log_designator_ref(w, d);
  CHECK(dref != 0);

  int64_t t = 0;
  cramq_log_task_begin(w, task, 0, navigate, achieve, t += 1000);
  cramq_log_task_status(w, task, CRAMQ_TASK_ACTIVE, t += 1000);
  cramq_log_designator_create(w, d, CRAMQ_DESIGNATOR_OBJECT, &green, 1, t += 1000);
  cramq_log_designator_property(w, d, green, 1, t += 1000);
  cramq_log_designator_resolve(w, d, cup, t += 1000);
  cramq_log_designator_equate(w, cramq_log_new_designator_id(w), d, t += 1000);
  cramq_log_fluent(w, fluent, n42, t += 1000);
  cramq_log_occasion_begin(w, loc, t += 1000);
  for (int i = 0; i < 100; ++i)
    cramq_log_pose(w, frame, t += 10000000, 1.0 + i * 0.01, 2.0, 0.0, 1.0, 0.0, 0.0, 0.0);
  cramq_log_event(w, cup, t += 1000);
  cramq_log_annotation(w, note, "from C", t += 1000);
  cramq_log_failure(w, f, task, cls, &attr, &table, 1, t += 1000);
  cramq_log_occasion_end(w, loc, t += 1000);
  cramq_log_task_end(w, task, CRAMQ_TASK_FAILED, 0, t += 1000);
  cramq_log_task_status(w, task, 99, t); /* invalid status: ignored */
  CHECK(cramq_log_writer_flush(w) == CRAMQ_LOG_OK);
  CHECK(cramq_log_writer_close(w) == CRAMQ_LOG_OK);
  CHECK(cramq_log_writer_close(w) == CRAMQ_LOG_OK);
  cramq_log_writer_free(w);

  cramq_log_verify_result r;
  CHECK(cramq_log_verify(path, &r) == CRAMQ_LOG_OK);
  CHECK(r.integrity == 0);
  CHECK(r.events == 113);
  CHECK(r.bytes_dropped == 0);
  CHECK(cramq_log_verify("/nonexistent/x.cramlog", &r) == CRAMQ_LOG_NOT_FOUND);
  CHECK(strcmp(cramq_log_format_version(), "1.0") == 0);
  remove(path);
  if (failures == 0) printf("c_api_test: ok (%llu events)\n", (unsigned long long)r.events);
  return failures == 0 ? 0 : 1;
}
