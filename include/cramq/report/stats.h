// `cramq stats`: how long each task takes across episodes, and which failures each episode had.
//
// Reads cramq databases, SQLite or PostgreSQL, through their SQL tables only (src/store/schema.sql);
// the databases are the caller's, only read, and must stay open during the call. Never throws, never prints.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "cramq/core/status.h"
#include "cramq/core/time.h"

namespace cramq::store {
class Database;
}

namespace cramq::report {

// The durations (t_end - t_start) of every ended task with one name, over all episodes.
struct DurationStats {
  std::string name;             // the task's name as the log wrote it (`navigate`)
  std::size_t count = 0;        // ended tasks with this name
  std::size_t episodes = 0;     // episodes with at least one of them
  std::size_t failed = 0;       // of them, ended Failed
  std::size_t never_ended = 0;  // started but never ended (truncated logs); not in the durations
  // Quartiles by linear interpolation between the sorted durations (q(p) = d[p * (n - 1)]).
  TimeNs min = 0, q1 = 0, median = 0, q3 = 0, max = 0;
  double mean = 0.0;  // ns
};

struct EpisodeFailures {
  std::string episode;  // name
  std::string uuid;
  std::string source;               // the input it came from
  std::vector<std::size_t> counts;  // per StatsReport::classes, same order
  std::size_t tasks = 0;
  std::string outcome;  // of the first top-level task: Done, Failed, ...; empty when unknown
};

struct StatsReport {
  std::vector<DurationStats> durations;   // by name
  std::vector<std::string> classes;       // failure classes seen, sorted
  std::vector<EpisodeFailures> episodes;  // in input order, then episode id
  std::vector<std::size_t> class_totals;  // per class
};

// Collects the tasks and failures of every episode of each database given to add() (reported under
// `source`), then finish() computes the quartiles. Memory: one duration per ended task.
class StatsBuilder {
 public:
  Status add(store::Database& db, const std::string& source);
  StatsReport finish();

 private:
  struct Name {
    std::vector<TimeNs> durations;
    std::vector<std::string> episodes;  // uuids, one per task (deduplicated in finish)
    std::size_t failed = 0, never_ended = 0;
  };
  std::vector<std::pair<std::string, Name>> names_;  // insertion order; sorted in finish
  std::vector<std::pair<EpisodeFailures, std::vector<std::pair<std::string, std::size_t>>>> episodes_;
};

// A plain table for a terminal: one line per task name (n, episodes, min, q1, median, q3, max, failed),
// then failures per class and episode.
std::string format_stats_text(const StatsReport& report);
// JSON: {"durations": [{"name", "count", "episodes", "failed", "never_ended", "min_ns", "q1_ns",
// "median_ns", "q3_ns", "max_ns", "mean_ns"}], "classes": [...], "episodes": [{"name", "uuid",
// "source", "tasks", "outcome", "failures": {class: n}}]}.
std::string format_stats_json(const StatsReport& report);
// One offline page: a box plot per task name on a logarithmic time axis, and the failures as a table
// of episodes by class, shaded by count, with totals.
std::string render_stats_html(const StatsReport& report);

}  // namespace cramq::report
