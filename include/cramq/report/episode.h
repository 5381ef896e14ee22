// An episode read back from a cramq database, in the shape the reports need: the task tree with
// goals, outcomes and failures, the occasion intervals, and the robot's path.
//
// Everything here reads a caller-owned cramq database, SQLite or PostgreSQL (store::Database), which
// must stay open for the duration of each call and is only read.
// Terms come back rendered in the paper's notation (the `terms.text` column). Functions never throw
// and never print; errors are a Status naming the episode or the selector.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "cramq/core/status.h"
#include "cramq/core/time.h"

namespace cramq::store {
class Database;
}

namespace cramq::report {

// One row of `episodes`.
struct EpisodeSummary {
  std::int64_t id = 0;  // episodes.episode, unique within one database only
  std::string uuid;
  std::string name;
  std::string scenario;   // empty when the log named none
  TimeNs duration = 0;    // time of the last event
  std::string integrity;  // complete | truncated | damaged
  std::int64_t wall_start_ns = 0;
  std::string source_file;
  // What the reader could not use (damage mid-file; a torn tail drops nothing counted here).
  std::int64_t chunks_dropped = 0;
  std::int64_t bytes_dropped = 0;
  std::int64_t events_dropped = 0;
  std::string damage;  // the reader's first report on a truncated or damaged log ("byte 4096: ..."), or ""
  std::int64_t events = 0;  // events imported (those salvaged, for a damaged log)
};

struct FailureRow {
  std::int64_t id = 0;
  std::int64_t task = 0;  // tasks.task that raised it
  std::string failure_class;
  TimeNs t = 0;
};

struct TaskRow {
  std::int64_t id = 0;
  std::int64_t parent = 0;  // 0: top level
  std::string name;
  std::string goal;  // empty: a plain routine without a goal
  TimeNs t_start = 0;
  TimeNs t_end = kOpenEnd;            // kOpenEnd: never ended (truncated log)
  std::string outcome;                // Done | Failed | Evaporated; empty when unknown
  std::vector<std::size_t> children;  // indices into EpisodeData::tasks, in start order
  std::vector<std::size_t> failures;  // indices into EpisodeData::failures raised by this task
  int depth = 0;                      // 0 for a top-level task
  std::string path;                   // the task's stable name (tasks.path, `set-table/transport#2/grasp`)
};

struct OccasionInterval {
  std::string term;  // Loc(Cup1, Table), ObjectInHand(Cup1), ...
  TimeNs t_begin = 0;
  TimeNs t_end = kOpenEnd;
};

struct PathPoint {
  TimeNs t = 0;
  double x = 0.0;
  double y = 0.0;
};

struct EpisodeData {
  EpisodeSummary info;
  std::vector<TaskRow> tasks;               // ordered by (t_start, log id)
  std::vector<std::size_t> roots;           // top-level tasks, in start order
  std::vector<FailureRow> failures;         // ordered by time
  std::vector<OccasionInterval> occasions;  // ordered by (t_begin, term)
  std::vector<PathPoint> robot_path;        // frame Robot, downsampled; empty unless asked for

  // The occasions whose interval contains the end of the episode (info.duration), or that never ended.
  std::vector<std::string> occasions_at_end() const;
};

struct LoadOptions {
  bool robot_path = false;
  // The path keeps at most this many samples (evenly spaced by index, always the first and the last).
  std::size_t max_path_points = 1000;
};

// Every episode of the database, in id order.
Result<std::vector<EpisodeSummary>> list_episodes(store::Database& db);

// Finds one episode by UUID, unique UUID prefix (at least 4 characters) or name. A name that several
// episodes share is ambiguous: the error (InvalidArgument) lists their UUIDs. NotFound when nothing
// matches.
Result<EpisodeSummary> find_episode(store::Database& db, std::string_view selector);

Result<EpisodeData> load_episode(store::Database& db, std::int64_t episode, const LoadOptions& options = {});

}  // namespace cramq::report
