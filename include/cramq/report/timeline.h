// A picture of one episode (`cramq timeline`): the task tree as nested bars over time (Gantt-style),
// coloured by outcome, failures marked with their class, occasions as lanes beneath, and the robot's
// path in the x/y plane as a second panel. The SVG is written directly as text. The HTML page is a tool
// for large episodes (folding, zoom, failure routes, findings); it needs no network (everything inline).
//
// SVG contract (tests and scripts rely on it): every task is one <rect class="task"> with attributes
// data-task (tasks.task id), data-outcome (Done, Failed, Evaporated or unknown) and a fill from
// outcome_colour(); every failure one element with class "failure"; every occasion interval one
// <rect class="occasion">; the path one <polyline class="robot-path"> (absent without poses).
// Pure functions: no I/O.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "cramq/report/episode.h"

namespace cramq::report {

struct TimelineOptions {
  int width = 1400;                     // of the whole SVG, in px (the HTML page fits its window)
  std::size_t max_occasion_lanes = 40;  // further distinct occasions are summarised in one line
};

// One finding of an error rule, as the HTML page shows it: drawn on the bars of the tasks it names or
// its proof used, and highlighted (tasks, failures, times) when clicked.
struct TimelineFinding {
  std::string text;                    // e.g. "UnachievedGoalError(ObjectInHand(Cup1)) at 20.000s"
  TimeNs t = -1;                       // when the problem shows; -1: no time
  bool accepted = false;               // accepted by the baseline
  std::vector<std::int64_t> tasks;     // tasks.task ids: in the answer, and the proof's evidence
  std::vector<std::int64_t> failures;  // failures.failure ids likewise
  std::vector<TimeNs> times;           // times the proof cites
  std::string why;                     // the proof as an indented tree; empty without --why
};

// One error rule's result for the episode. No findings: the rule passed.
struct TimelineCheck {
  std::string rule;
  std::vector<TimelineFinding> findings;
};

// "#2e8b57" for Done, "#d62728" Failed, "#9e9e9e" Evaporated, "#f0a030" anything else (unknown, never ended).
const char* outcome_colour(std::string_view outcome);

inline constexpr std::size_t kNoTask = static_cast<std::size_t>(-1);

// What became of a failure, read from the task tree: it goes up from the task that raised it through
// every ancestor that also ended Failed. It is recovered when a failed task on that way has a later
// attempt (a sibling with the same name and goal, the retry rule of `cramq diff`, docs/reports.md)
// that ended Done, or when it reaches an ancestor that did not fail (which handled it and went on);
// fatal when it reaches a top-level task that failed with no later successful attempt; unresolved when
// the way up meets a task that never ended (a truncated log).
enum class FailureFate { kRecovered, kFatal, kUnresolved };
// "recovered", "fatal" or "unresolved": the pages' CSS class and legend word for a fate.
const char* fate_name(FailureFate fate);

struct FailureRoute {
  std::size_t failure = 0;         // index into EpisodeData::failures
  std::vector<std::size_t> route;  // task indices: the raising task, then each ancestor that failed with it
  FailureFate fate = FailureFate::kUnresolved;
  std::size_t handler = kNoTask;  // recovered: the ancestor above the route (kNoTask at the top level)
  std::size_t retry = kNoTask;    // recovered by a retry: the later attempt that ended Done
};

// One route per failure, in EpisodeData::failures order (a failure whose task is not in the episode
// has an empty route and is unresolved).
std::vector<FailureRoute> failure_routes(const EpisodeData& episode);

// Per task index: whether the HTML page shows the task's children at first. Open when its subtree
// holds a task that failed or never ended, a failure, or one of `highlight` (tasks.task ids); so
// failed branches are open and successful ones folded.
std::vector<bool> initially_open(const EpisodeData& episode, const std::vector<std::int64_t>& highlight = {});

// A named place on the robot's path: where the robot was while `Loc(Robot, NAME)` held (an occasion)
// or when a task with goal `AtLocation(NAME)` ended Done; the mean of those positions.
struct PathPlace {
  std::string name;
  double x = 0.0;
  double y = 0.0;
  int visits = 0;  // the occasions and tasks that placed it
};
std::vector<PathPlace> path_places(const EpisodeData& episode);

std::string render_timeline_svg(const EpisodeData& episode, const TimelineOptions& options = {});

// The interactive page (docs/reports.md "The HTML page"): the task tree with folding, zoom and pan on a
// sticky time axis, failures with their routes, check findings with their evidence, occasions, the
// path map. `checks` may be empty (the page then says that no checks were run).
std::string render_timeline_html(const EpisodeData& episode, const std::vector<TimelineCheck>& checks,
                                 const TimelineOptions& options = {});

}  // namespace cramq::report
