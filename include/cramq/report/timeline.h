// A picture of one episode (`cramq timeline`): the task tree as nested bars over time (Gantt-style),
// coloured by outcome, failures marked with their class, occasions as lanes beneath, and the robot's
// path in the x/y plane as a second panel. The SVG is written directly as text; the HTML page wraps
// it with hover details and check results and needs no network (everything inline).
//
// SVG contract (tests and scripts rely on it): every task is one <rect class="task"> with attributes
// data-task (tasks.task id), data-outcome (Done, Failed, Evaporated or unknown) and a fill from
// outcome_colour(); every failure one element with class "failure"; every occasion interval one
// <rect class="occasion">; the path one <polyline class="robot-path"> (absent without poses).
// Pure functions: no I/O.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "cramq/report/episode.h"

namespace cramq::report {

struct TimelineOptions {
  int width = 1400;                     // of the whole SVG, in px
  std::size_t max_occasion_lanes = 40;  // further distinct occasions are summarised in one line
};

// One error rule's result for the episode, shown in the HTML page. No findings: the rule passed.
struct TimelineCheck {
  std::string rule;
  std::vector<std::string>
      findings;  // each a rendered answer, e.g. "UnachievedGoalError(ObjectInHand(Cup1)) at 20.000s"
};

// "#2e8b57" for Done, "#d62728" Failed, "#9e9e9e" Evaporated, "#f0a030" anything else (unknown, never ended).
const char* outcome_colour(std::string_view outcome);

std::string render_timeline_svg(const EpisodeData& episode, const TimelineOptions& options = {});

// `checks` may be empty (the page then says that no checks were run).
std::string render_timeline_html(const EpisodeData& episode, const std::vector<TimelineCheck>& checks,
                                 const TimelineOptions& options = {});

}  // namespace cramq::report
