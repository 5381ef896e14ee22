// Test helper: reads an episode log with cramq::log::Reader into plain tables (tasks, failures,
// occasion intervals, designators) so tests can ask what the plan did.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "cramq/core/term.h"
#include "cramq/log/reader.h"

namespace cramq::exec::testing {

struct DecodedTask {
  log::TaskId id = 0;
  log::TaskId parent = 0;
  std::string name;
  std::string goal;  // Term::to_string, empty for a routine
  TimeNs begin = 0;
  TimeNs end = kOpenEnd;
  log::TaskStatus outcome = log::TaskStatus::kCreated;
  std::vector<log::TaskId> children;  // in start order
};

struct DecodedFailure {
  log::FailureId id = 0;
  log::TaskId task = 0;
  std::string class_name;
  std::map<std::string, std::string> attributes;
  TimeNs t = 0;
};

struct Interval {
  TimeNs begin = 0;
  TimeNs end = kOpenEnd;
};

struct DecodedLog {
  log::EpisodeHeader header;
  log::ReadStats stats;
  std::map<log::TaskId, DecodedTask> tasks;
  std::vector<DecodedFailure> failures;
  std::map<std::string, std::vector<Interval>> occasions;  // by Term::to_string
  std::vector<std::pair<std::string, TimeNs>> events;
  std::map<std::string, std::vector<std::pair<TimeNs, std::string>>> fluents;
  std::map<log::DesignatorId, std::vector<std::string>> designator_properties;  // at creation
  std::map<log::DesignatorId, log::DesignatorId> equated_with;
  std::map<log::DesignatorId, std::string> resolved_to;
  std::map<std::string, std::size_t> poses_per_frame;
  std::vector<std::pair<TimeNs, Pose>> robot_poses;
  std::map<log::DesignatorId, TimeNs> designator_created;
  std::map<log::DesignatorId, TimeNs> resolved_at;
  std::vector<std::string> record_lines;  // one line per decoded record (for stream comparison)

  std::vector<const DecodedTask*> top_level() const;
  bool holds(const std::string& occasion, TimeNs t) const;
  // The paper's UnachievedGoalError over this episode: goals of direct subtasks of a top-level task
  // whose state (the goal with Achieve(...) stripped) does not hold at the top-level task's end.
  // A top-level task that never ended contributes nothing, as TaskEnd(tt, t) has no answer.
  std::vector<std::string> unachieved_goals() const;

  // The paper's four queries evaluated directly on the decoded records (the reference answers of
  // sample_logs/README.md), one string per answer row, sorted.
  // Q1 "obj at loc" per navigation task; Q2 obj; Q3 goal; Q4 "cls by <routine> at (x, y)".
  std::vector<std::string> q1_navigated_to_grasp() const;
  std::vector<std::string> q2_grasped_green() const;
  std::vector<std::string> q4_robot_at_failure() const;
  bool descends_from(log::TaskId task, log::TaskId ancestor) const;
};

// Reads the whole file; fails the calling test (ADD_FAILURE) on a Reader error.
DecodedLog decode_log(const std::string& path);

}  // namespace cramq::exec::testing
